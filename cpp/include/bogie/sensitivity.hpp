// Sensitivities of the least-damped modes: exact first derivatives of eigenvalues (and of their
// damping ratios zeta = Re / |lambda|) with respect to the feedback gains, the named parameters of
// the spec table and the delay, for the undelayed closed loop and for the delayed one.
//
// Both loops are x' = A0 x(t) + A1 x(t - tau), with A0 = A (open loop) and A1 = -B K_c D T_1 (the
// feedback); undelayed, tau = 0. A simple root lambda of det M(lambda) = 0,
// M(lambda) = lambda I - A0 - A1 exp(-lambda tau), with right and left null vectors v, w moves by
//   d lambda = w^H (dA0 + exp(-lambda tau) dA1 - lambda exp(-lambda tau) A1 dtau) v
//              / w^H (I + tau exp(-lambda tau) A1) v,
// which is w^H dA v / w^H v without delay. The delayed roots are the exact ones: the CTA's roots
// refined by Newton's method on M(lambda) v = 0.
//
// The gains enter A1 linearly, so their derivatives are exact. The parameters enter A0 and A1
// through the model's assembly: dA/dp is a fourth-order difference of the assembled matrices
// (central, or one-sided at a range's end); measured against differences of zeta_max itself:
// median 3e-11, largest 8e-9 relative (docs/optimization.md).
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "bogie/case_batch.hpp"
#include "bogie/checks.hpp"
#include "bogie/delay.hpp"
#include "bogie/stability.hpp"

namespace bogie {

// The variables theta of the derivatives, in this order: the gains k1, k2, k3, k4 (N/m, N s/m,
// N/m, N s/m; zero columns for the passive bogie, which has no feedback), then the parameters named
// by their index in parameter_specs() (SI), then, for the delayed loop only, the delay [s].
struct SensitivityOptions {
    int modes = 4;                                        // least-damped modes reported per case
    std::vector<int> parameters;                          // indices into parameter_specs()
    double neutral_tolerance = kDefaultNeutralTolerance;  // |lambda| at or below: left out [rad/s]
    double band = kInf;                                   // undelayed: |Im lambda| above is left out [rad/s]
};

// One mode (the member of its pair with Im >= 0) and its derivatives.
struct ModeSensitivity {
    std::complex<double> eigenvalue;  // [rad/s]
    double zeta = 0.0;                // Re / |lambda|
    Eigen::VectorXcd d_eigenvalue;    // d lambda / d theta
    Eigen::VectorXd d_zeta;           // d zeta / d theta
    // |M(lambda) v| / |M(lambda)|_F with v the unit right null vector: near machine precision at a
    // root; large when it is not one (a delayed root that Newton did not converge to).
    double residual = 0.0;
};

// The modes of one case by zeta, decreasing (the first is zeta_max's mode); fewer than
// options.modes when the case has fewer modes in the band.
using CaseSensitivity = std::vector<ModeSensitivity>;

// Undelayed: every case's closed loop (the open loop without gains, the passive bogie by its config).
std::vector<CaseSensitivity> mode_sensitivities_batch(const CaseBatch& cases, const SensitivityOptions& options,
                                                      int threads = 0);

// Delayed: every case's exact roots (delays: 1 or n entries [s]; cases need gains), found from
// the CTA of delay options' nodes and refined, within delay.band (options.band: undelayed only).
std::vector<CaseSensitivity> delayed_mode_sensitivities_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                                              const DelayOptions& delay,
                                                              const SensitivityOptions& options, int threads = 0);

// A root of det(lambda I - A0 - A1 exp(-lambda tau)) = 0 refined by Newton's method on
// M(lambda) v = 0, c^H v = 1 from `guess`, with its right and left null vectors (unit 2-norm).
struct RefinedRoot {
    std::complex<double> value;
    Eigen::VectorXcd right, left;
    double residual = 0.0;  // |M v| / |M|_F
    int iterations = 0;
    bool converged = false;
};
RefinedRoot refine_delayed_root(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, double tau,
                                std::complex<double> guess, double tolerance = 1e-13, int max_iterations = 30);

}  // namespace bogie
