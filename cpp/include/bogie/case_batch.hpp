// A batch of cases for the entry points that take many at once (eigen-analysis, delayed index,
// nonlinear runs): the inputs and their broadcasting.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "bogie/model.hpp"
#include "bogie/parameters.hpp"

namespace bogie {

// A batch of cases i = 0..n-1, each (params[i], speeds[i], gains.row(i)); any of the three may have
// a single entry that is used for every case (broadcast). gains has 4 columns, or 0 rows for the
// open loop (and must have 0 rows for the passive configuration).
struct CaseBatch {
    std::vector<BogieParameters> params;
    Eigen::VectorXd speeds;  // [m/s]
    Eigen::MatrixXd gains;   // n x 4, 1 x 4 or 0 x 4
    Configuration config = Configuration::with_oscillators;

    long long size() const;  // validates the shapes; throws std::invalid_argument naming the input
};

// The case count after broadcasting an input of n entries against `current` cases (1 broadcasts);
// throws std::invalid_argument naming the input otherwise.
long long broadcast_size(long long current, long long n, const char* name);
// The entry of an input of `count` entries that case i uses (a single entry serves every case).
inline long long broadcast_index(long long count, long long i) { return count == 1 ? 0 : i; }

// "case i (speed ... km/h, gains [...], parameter set i)": what a failure in a batch names.
std::string describe_case(const CaseBatch& cases, long long i);

// Runs f() for case i; a failure is re-thrown naming the case, so a batch of thousands says which.
template <class F>
auto for_case(const CaseBatch& cases, long long i, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::invalid_argument& error) {
        throw std::invalid_argument(describe_case(cases, i) + ": " + error.what());
    } catch (const std::runtime_error& error) {
        throw std::runtime_error(describe_case(cases, i) + ": " + error.what());
    }
}

}  // namespace bogie
