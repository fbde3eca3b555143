#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "bogie/checks.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"

using namespace bogie;

namespace {
template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& error) {
        return error.what();
    }
    return "";
}
}  // namespace

TEST_CASE("a refusal names the value, the allowed range and its unit, in one format") {
    CHECK(message_of([] { check_in_range("step", -1.0, greater_than(0.0), "s", ": why"); }) ==
          "step = -1 is outside the allowed range (0, inf) s: why");
    CHECK(message_of([] { check_in_range("band", 0.0, {0.0, kInf, false, true}, "rad/s"); }) ==
          "band = 0 is outside the allowed range (0, inf] rad/s");
    CHECK(message_of([] { check_finite("x", -kInf); }) == "x = -inf is outside the allowed range (-inf, inf)");
    CHECK(message_of([] { check_finite_entries("history", Eigen::Matrix2d{{1.0, 2.0}, {3.0, std::nan("")}}); }) ==
          "history[1, 1] = nan is outside the allowed range (-inf, inf)");
}

TEST_CASE("a range's ends are allowed as written, and NaN never is") {
    CHECK(closed(1.0, 2.0).contains(1.0));
    CHECK(closed(1.0, 2.0).contains(2.0));
    CHECK_FALSE(greater_than(1.0).contains(1.0));
    CHECK_FALSE(at_least(0.0).contains(kInf));
    CHECK(Range{0.0, kInf, false, true}.contains(kInf));
    CHECK_FALSE(finite().contains(std::nan("")));
    CHECK_FALSE(Range{-kInf, kInf, true, true}.contains(std::nan("")));
}

TEST_CASE("the speed and gain ranges are written from their constants") {
    const std::string speed = message_of([] { validate_speed(2000.0 / 3.6); });
    CHECK(speed.find("speed = 2000 is outside the allowed range [" + format_number(kMinSpeedKmh) + ", " +
                     format_number(kMaxSpeedKmh) + "] km/h") == 0);
    const std::string gain = message_of([] { validate_gains(Eigen::Vector4d(0.0, 2 * kMaxGain, 0.0, 0.0)); });
    CHECK(gain == "gains[1] = " + format_number(2 * kMaxGain) + " is outside the allowed range [" +
                      format_number(-kMaxGain) + ", " + format_number(kMaxGain) + "] N s/m");
}
