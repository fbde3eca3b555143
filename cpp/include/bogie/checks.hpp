// One way to refuse a value: std::invalid_argument naming it, its value and the allowed range, so
// every entry point (C++, Python's ValueError, the CLI's one-line error) says the same thing.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace bogie {

// "<name> = <value> is outside the allowed range <range><why>"; range carries its unit
// ("(0, inf) s"), why starts with its own separator (": too many steps").
[[noreturn]] inline void out_of_range(const std::string& name, double value, const std::string& range,
                                      const std::string& why = "") {
    std::ostringstream msg;
    msg << name << " = " << value << " is outside the allowed range " << range << why;
    throw std::invalid_argument(msg.str());
}

}  // namespace bogie
