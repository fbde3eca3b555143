// Time delay in the control, u(t) = -K_c z(t - tau): the continuous time approximation (CTA) of
// the delay system x'(t) = A0 x(t) + A1 x(t - tau) by Chebyshev collocation of its infinitesimal
// generator (the Chebyshev form of J.-Q. Sun's CTA; Breda, Maset & Vermiglio), and the stability
// index restricted to a physical frequency band.
#pragma once

#include <Eigen/Dense>

#include "bogie/parameters.hpp"
#include "bogie/stability.hpp"

namespace bogie {

// The delayed closed loop u(t) = -K_c z(t - tau): x' = A x(t) - B G x(t - tau), G = K_c D T_1, and
// how its CTA is built and its index read.
enum class CtaForm { reduced, full };
struct DelayOptions {
    int nodes = 20;                  // Chebyshev nodes N (the paper: 20 points)
    double band = 2.0 * kPi * 60.0;  // |Im lambda| limit of the index [rad/s]
    CtaForm form = CtaForm::reduced;
    double neutral_tolerance = kDefaultNeutralTolerance;
    // > 0: the index is also computed with this many nodes, and the difference of the two reported
    // (the CTA's convergence, checked wherever a delayed result is reported); 0: not checked.
    int check_nodes = 0;
};

// Chebyshev differentiation matrix on the N + 1 nodes x_j = cos(j pi / N), j = 0..N (Trefethen).
Eigen::MatrixXd chebyshev_differentiation(int N);

// The paper's form: the whole state on the N + 1 nodes theta_j = (tau / 2)(cos(j pi / N) - 1).
// Size n (N + 1). Block row 0: [A0, 0, ..., 0, A1]; rows 1..N: (2 / tau) D_N[1:, :] (x) I_n.
Eigen::MatrixXd cta_full(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, double tau, int N);

// The reduced form for A1 = Bd Cd of rank r: only the delayed signal s = Cd x is meshed, on the
// nodes 1..N (node 0 is s(t) = Cd x(t) itself). Size n + r N; the same rightmost roots.
//   x'   = A0 x + Bd s_N
//   s_j' = (2 / tau) (D_j0 Cd x + sum_k>=1 D_jk s_k),  j = 1..N
Eigen::MatrixXd cta_reduced(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Cd,
                            double tau, int N);

// The CTA of x' = A0 x(t) + Bd Cd x(t - tau) in the form and with the nodes of `options`.
Eigen::MatrixXd cta_matrix(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Cd,
                           double tau, const DelayOptions& options);

// Delays below this [s] are treated as no delay by the delayed index: the CTA's differentiation
// block scales as N^2 / tau, and below about 1e-6 s it outgrows the bogie's own spectrum by more
// than double precision resolves (at 1e-12 s the index read 1.0 against -0.158 undelayed). The
// phase lag of 1 us at the 60 Hz band edge is 4e-4 rad, below every effect the index shows.
inline constexpr double kMinResolvedDelay = 1e-6;

// The Chebyshev node counts N the CTA accepts.
inline constexpr int kMinNodes = 2;
inline constexpr int kMaxNodes = 400;

void validate_delay(double tau);
void validate_nodes(int N);
void validate_band(double band);

// Stability index of a delay system from the roots of a discretisation: zeta_max over the roots
// with |Im| <= band [rad/s] (neutral roots left out, as without delay), and the spectral abscissa
// (largest real part) over the same roots.
struct DelayIndex {
    double zeta_max;
    double spectral_abscissa;
    int roots_in_band;
};
DelayIndex band_limited_index(const Eigen::Ref<const Eigen::VectorXcd>& values, double band, double neutral_tolerance);

}  // namespace bogie
