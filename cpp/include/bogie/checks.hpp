// One way to refuse a value: std::invalid_argument naming it, its value, the allowed range and its
// unit, so every entry point (C++, Python's ValueError, the CLI's one-line error) says the same thing.
// Text arguments are views: a check that passes builds no string (several run once per case).
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Dense>

namespace bogie {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// An interval of allowed values; an end at +-inf may be inclusive ("(0, inf]": inf allowed).
struct Range {
    double low, high;
    bool low_inclusive, high_inclusive;

    bool contains(double x) const {  // false for NaN
        return (low_inclusive ? x >= low : x > low) && (high_inclusive ? x <= high : x < high);
    }
};
inline Range closed(double low, double high) { return {low, high, true, true}; }
inline Range at_least(double low) { return {low, kInf, true, false}; }       // [low, inf)
inline Range greater_than(double low) { return {low, kInf, false, false}; }  // (low, inf)
inline Range finite() { return {-kInf, kInf, false, false}; }                // (-inf, inf)

// x as the messages print it: the stream's shortest form, "inf" on every platform.
inline std::string format_number(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out << x;
    return out.str();
}

// "[low, high)" and the like.
inline std::string describe_range(const Range& r) {
    return std::string(r.low_inclusive ? "[" : "(") + format_number(r.low) + ", " + format_number(r.high) +
           (r.high_inclusive ? "]" : ")");
}

// "<name> = <value> is outside the allowed range <range> <unit><why>": the value is in the range's
// unit; why starts with its own separator (": too many steps"). range is text so that the few with
// a symbolic end ("(0, duration]") say it; the others come from describe_range.
[[noreturn]] inline void out_of_range(std::string_view name, double value, std::string_view range,
                                      std::string_view unit = "", std::string_view why = "") {
    std::ostringstream msg;
    msg << name << " = " << format_number(value) << " is outside the allowed range " << range;
    if (!unit.empty()) msg << " " << unit;
    msg << why;
    throw std::invalid_argument(msg.str());
}

inline void check_in_range(std::string_view name, double value, const Range& range, std::string_view unit = "",
                           std::string_view why = "") {
    if (!range.contains(value)) out_of_range(name, value, describe_range(range), unit, why);
}
inline void check_positive(std::string_view name, double value, std::string_view unit = "",
                           std::string_view why = "") {
    check_in_range(name, value, greater_than(0.0), unit, why);
}
inline void check_finite(std::string_view name, double value, std::string_view unit = "") {
    check_in_range(name, value, finite(), unit);
}
// Every entry finite; the first that is not is named "<name>[i]" (a column) or "<name>[i, j]".
inline void check_finite_entries(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& values,
                                 std::string_view unit = "") {
    for (Eigen::Index j = 0; j < values.cols(); ++j)
        for (Eigen::Index i = 0; i < values.rows(); ++i)
            if (!std::isfinite(values(i, j))) {
                std::ostringstream entry;
                entry << name << "[" << i;
                if (values.cols() > 1) entry << ", " << j;
                entry << "]";
                out_of_range(entry.str(), values(i, j), describe_range(finite()), unit);
            }
}

}  // namespace bogie
