#include "bogie/case_batch.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace bogie {

long long broadcast_size(long long current, long long n, const char* name) {
    if (n == 0) throw std::invalid_argument(std::string(name) + " must hold at least one entry");
    if (n == 1 || n == current) return current;
    if (current == 1) return n;
    std::ostringstream msg;
    msg << name << " has " << n << " entries, which does not broadcast against " << current
        << " cases (give 1 or " << current << ")";
    throw std::invalid_argument(msg.str());
}

std::string describe_case(const CaseBatch& cases, long long i) {
    std::ostringstream text;
    text << "case " << i << " (speed " << cases.speeds(broadcast_index(cases.speeds.size(), i)) * 3.6 << " km/h";
    if (cases.gains.rows() > 0) text << ", gains [" << cases.gains.row(broadcast_index(cases.gains.rows(), i)) << "]";
    if (cases.params.size() > 1) text << ", parameter set " << i;
    text << ")";
    return text.str();
}

long long CaseBatch::size() const {
    if (params.empty()) throw std::invalid_argument("params must hold at least one parameter set");
    if (gains.rows() > 0 && gains.cols() != 4) {
        std::ostringstream msg;
        msg << "gains must have shape (n, 4), got (" << gains.rows() << ", " << gains.cols() << ")";
        throw std::invalid_argument(msg.str());
    }
    if (gains.rows() > 0 && config == Configuration::passive)
        throw std::invalid_argument("gains were given, but configuration = passive has no oscillators to feed back");
    long long n = static_cast<long long>(params.size());
    n = broadcast_size(n, speeds.size(), "speeds");
    if (gains.rows() > 0) n = broadcast_size(n, gains.rows(), "gains");
    for (const auto& p : params) validate(p);
    for (Eigen::Index i = 0; i < speeds.size(); ++i) validate_speed(speeds(i), "speeds");
    for (Eigen::Index i = 0; i < gains.rows(); ++i) validate_gains(gains.row(i).transpose());
    return n;
}

}  // namespace bogie
