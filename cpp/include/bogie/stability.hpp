// Eigen-analysis and the stability index zeta = Re(lambda) / |lambda| (Eq. 12).
#pragma once

#include <complex>

#include <Eigen/Dense>

namespace bogie {

// Eigenvalues of |lambda| at or below this [rad/s] are neutral (rigid-body) modes, such as the free
// oscillator of f_o = 0: their ratio Re/|lambda| is not defined, so they are counted apart and left
// out of zeta_max. 1e-3 rad/s lies far below every bogie mode (the slowest, kinematic hunting at
// 20 km/h, is near 3.7 rad/s) and far above the eigen-solver's error on a defective zero pair
// (about sqrt(machine eps) * |A|, 1e-5 rad/s here).
constexpr double kDefaultNeutralTolerance = 1e-3;

void validate_neutral_tolerance(double tolerance);

struct Modes {
    Eigen::VectorXcd values;   // eigenvalues [rad/s]
    Eigen::MatrixXcd vectors;  // column j: right eigenvector of values(j), unit 2-norm
};

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A);
Modes modes(const Eigen::MatrixXd& A);

// Re(lambda) / |lambda|; 0 for lambda == 0 (never a division by zero).
double damping_ratio(std::complex<double> lambda);

// Largest damping ratio over the non-neutral eigenvalues; throws if the tolerance leaves none.
double zeta_max(const Eigen::Ref<const Eigen::VectorXcd>& values,
                double neutral_tolerance = kDefaultNeutralTolerance);

}  // namespace bogie
