#include "bogie/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bogie/batch.hpp"
#include "bogie/checks.hpp"
#include "bogie/eigenvalues.hpp"
#include "bogie/model.hpp"
#include "bogie/parallel.hpp"
#include "bogie/parameters.hpp"

namespace bogie {
namespace {

using Complex = std::complex<double>;

// x' = A0 x(t) + Bd G x(t - tau): A0 the open loop, Bd = -B, G = K_c D T_1 (no rows: no feedback).
struct Loop {
    Eigen::MatrixXd A0, Bd, G;
    Eigen::MatrixXd A1() const {
        return G.rows() > 0 ? Eigen::MatrixXd(Bd * G) : Eigen::MatrixXd::Zero(A0.rows(), A0.cols());
    }
};

Loop loop_of(const BogieParameters& p, double speed, Configuration config, const Eigen::VectorXd& gains) {
    StateSpace ss = state_space(p, speed, config);
    Loop loop{std::move(ss.A), -ss.B, Eigen::MatrixXd(0, ss.B.rows())};
    if (gains.size() == 4) loop.G = gain_matrix(gains) * output_matrix_full_state(p);
    return loop;
}

// dA0 / d theta and dA1 / d theta of one variable.
struct LoopDerivative {
    Eigen::MatrixXd dA0, dA1;
};

// d(A0, A1) / dp for one parameter, by a fourth-order difference of the assembled matrices: central
// with steps h and 2h, or one-sided (five points) where the range's end is closer than 2h. The step
// h = 1e-3 of the value (at 0: 1e-6 of the range's width) balances truncation, about (h / x)^4,
// against rounding, about eps x / h: both near 1e-12 of the derivative.
LoopDerivative parameter_derivative(const BogieParameters& p, const ParameterSpec& spec, double speed,
                                    Configuration config, const Eigen::VectorXd& gains, const Loop& at_p) {
    const double x = p.*(spec.field);
    const Eigen::MatrixXd A1 = at_p.A1();
    LoopDerivative d{Eigen::MatrixXd::Zero(A1.rows(), A1.cols()), Eigen::MatrixXd::Zero(A1.rows(), A1.cols())};
    if (std::isinf(x)) return d;  // an actuator limit not set: the linear model has none at any value
    const Range range{spec.lower, spec.upper, spec.lower_inclusive, spec.upper_inclusive};
    const double h = x != 0.0 ? 1e-3 * std::abs(x) : 1e-6 * (spec.upper - spec.lower);
    std::vector<std::pair<double, double>> stencil;  // (offset, weight)
    if (range.contains(x - 2 * h) && range.contains(x + 2 * h)) {
        stencil = {{-2 * h, 1.0}, {-h, -8.0}, {h, 8.0}, {2 * h, -1.0}};
        for (auto& point : stencil) point.second /= 12.0 * h;
    } else {
        const double s = range.contains(x + 4 * h) ? h : -h;
        stencil = {{0.0, -25.0}, {s, 48.0}, {2 * s, -36.0}, {3 * s, 16.0}, {4 * s, -3.0}};
        for (auto& point : stencil) point.second /= 12.0 * s;
    }
    // The weights sum to 0, so differences to the matrices at p add up to the same derivative, and to
    // exactly 0 for a parameter the linear model does not use (those of the nonlinear model only).
    for (const auto& [offset, weight] : stencil) {
        BogieParameters q = p;
        q.*(spec.field) = x + offset;
        const Loop loop = loop_of(q, speed, config, gains);
        d.dA0 += weight * (loop.A0 - at_p.A0);
        d.dA1 += weight * (loop.A1() - A1);
    }
    return d;
}

Eigen::MatrixXcd characteristic_matrix(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, double tau, Complex lambda) {
    Eigen::MatrixXcd M = -A0.cast<Complex>() - std::exp(-lambda * tau) * A1.cast<Complex>();
    M.diagonal().array() += lambda;
    return M;
}

// The LU of M + delta I, delta = 1e-12 |M|_F: each step of inverse iteration on it shrinks the
// other directions by delta over M's next smallest singular value (three steps: below rounding).
Eigen::PartialPivLU<Eigen::MatrixXcd> shifted_lu(const Eigen::MatrixXcd& M) {
    Eigen::MatrixXcd shifted = M;
    shifted.diagonal().array() += 1e-12 * std::max(M.norm(), 1e-300);
    return Eigen::PartialPivLU<Eigen::MatrixXcd>(shifted);
}

// Three steps of inverse iteration by `solver` (an LU or its adjoint) from the ones vector; unit 2-norm.
template <class Solver>
Eigen::VectorXcd inverse_iteration(const Solver& solver, Eigen::Index n) {
    Eigen::VectorXcd x = Eigen::VectorXcd::Ones(n) / std::sqrt(static_cast<double>(n));
    for (int step = 0; step < 3; ++step) x = solver.solve(x).normalized();
    return x;
}

// The right and left null vectors of M = M(lambda) (unit 2-norm) and the residual |M v| / |M|_F,
// by inverse iteration; where the shifted matrix is still singular to working precision, the
// SVD's last singular vectors.
void null_vectors(const Eigen::MatrixXcd& M, RefinedRoot& root) {
    const Eigen::Index n = M.rows();
    const double norm = M.norm();
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu = shifted_lu(M);
    Eigen::VectorXcd right = inverse_iteration(lu, n), left = inverse_iteration(lu.adjoint(), n);
    if (!right.allFinite() || !left.allFinite()) {
        const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
        right = svd.matrixV().col(n - 1);
        left = svd.matrixU().col(n - 1);
    }
    root.right = std::move(right);
    root.left = std::move(left);
    root.residual = norm > 0.0 ? (M * root.right).norm() / norm : 0.0;
}

double damping_derivative(Complex lambda, Complex d_lambda) {
    const double x = lambda.real(), y = lambda.imag(), r = std::abs(lambda);
    return (y * y * d_lambda.real() - x * y * d_lambda.imag()) / (r * r * r);
}

// Everything a case's sensitivities need: its loop, the output D T_1 that the gains feed back
// (no rows for the passive bogie) and the parameters' derivatives.
struct CaseLoop {
    Loop loop;
    Eigen::MatrixXd A1, output;
    std::vector<LoopDerivative> parameters;
};

// The mode's derivatives: the gains, the parameters, and the delay last when with_delay. The gains
// act in A1 = Bd K_c D T_1 only, and linearly: w^H dA1/dk_j v = (w^H Bd) (dK_c/dk_j) (D T_1 v),
// a product of 2 and 4 numbers; the parameters through their derivative matrices.
ModeSensitivity sensitivity_of(const CaseLoop& c, double tau, const RefinedRoot& root, bool with_delay) {
    const Complex lambda = root.value, e = std::exp(-lambda * tau);
    const Eigen::VectorXcd& v = root.right;
    const Eigen::VectorXcd& w = root.left;
    const Eigen::VectorXcd A1v = c.A1.cast<Complex>() * v;
    const Complex denominator = w.dot(v + tau * e * A1v);  // w^H (I + tau e A1) v; dot conjugates w
    const Eigen::Index parameters = static_cast<Eigen::Index>(c.parameters.size());
    const Eigen::Index count = 4 + parameters + (with_delay ? 1 : 0);
    ModeSensitivity mode;
    mode.eigenvalue = lambda;
    mode.zeta = damping_ratio(lambda);
    mode.residual = root.residual;
    mode.d_eigenvalue = Eigen::VectorXcd::Zero(count);
    mode.d_zeta.resize(count);
    if (c.output.rows() > 0) {
        const Eigen::RowVector2cd wB = w.adjoint() * c.loop.Bd.cast<Complex>();
        const Eigen::Vector4cd z = c.output.cast<Complex>() * v;
        // K_c: k1 at (0, 0), k2 at (0, 2), k3 at (1, 1), k4 at (1, 3) (gain_matrix).
        const Complex terms[4] = {wB(0) * z(0), wB(0) * z(2), wB(1) * z(1), wB(1) * z(3)};
        for (int j = 0; j < 4; ++j) mode.d_eigenvalue(j) = e * terms[j] / denominator;
    }
    for (Eigen::Index j = 0; j < parameters; ++j) {
        const LoopDerivative& d = c.parameters[static_cast<std::size_t>(j)];
        const Eigen::VectorXcd dv = d.dA0.cast<Complex>() * v + e * (d.dA1.cast<Complex>() * v);
        mode.d_eigenvalue(4 + j) = w.dot(dv) / denominator;
    }
    if (with_delay) mode.d_eigenvalue(count - 1) = w.dot(-lambda * e * A1v) / denominator;
    for (Eigen::Index j = 0; j < count; ++j) mode.d_zeta(j) = damping_derivative(lambda, mode.d_eigenvalue(j));
    return mode;
}

// The candidates for the reported modes: Im >= 0, outside the neutral circle, inside the band, by
// zeta decreasing; at most `count`.
std::vector<Complex> least_damped(const Eigen::VectorXcd& values, const SensitivityOptions& options, double band,
                                  std::size_t count) {
    std::vector<Complex> chosen;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        const Complex lambda = values(i);
        if (lambda.imag() < 0.0 || std::abs(lambda) <= options.neutral_tolerance || std::abs(lambda.imag()) > band)
            continue;
        chosen.push_back(lambda);
    }
    std::sort(chosen.begin(), chosen.end(), [](Complex a, Complex b) { return damping_ratio(a) > damping_ratio(b); });
    if (chosen.size() > count) chosen.resize(count);
    return chosen;
}

void validate_options(const SensitivityOptions& options) {
    check_in_range("modes", options.modes, closed(1, 1000), "", " (least-damped modes per case)");
    const auto& specs = parameter_specs();
    for (const int index : options.parameters)
        check_in_range("parameter index", index, {0.0, static_cast<double>(specs.size()), true, false}, "",
                       " (an index into the parameter table)");
    validate_neutral_tolerance(options.neutral_tolerance);
    validate_band(options.band);
}

CaseLoop case_loop(const CaseBatch& cases, long long i, const SensitivityOptions& options) {
    const BogieParameters& p = cases.params[broadcast_index(static_cast<long long>(cases.params.size()), i)];
    const double speed = cases.speeds(broadcast_index(cases.speeds.size(), i));
    Eigen::VectorXd gains;
    if (cases.gains.rows() > 0) gains = cases.gains.row(broadcast_index(cases.gains.rows(), i)).transpose();
    CaseLoop result{loop_of(p, speed, cases.config, gains), {}, {}, {}};
    result.A1 = result.loop.A1();
    if (cases.config == Configuration::with_oscillators) result.output = output_matrix_full_state(p);
    const auto& specs = parameter_specs();
    for (const int index : options.parameters)
        result.parameters.push_back(parameter_derivative(p, specs[index], speed, cases.config, gains, result.loop));
    return result;
}

}  // namespace

// Newton's method on the bordered system [M, M' v; c^H, 0] (dv, dlambda) = -(M v, c^H v - 1) in its
// inverse-iteration form (A. Ruhe, SIAM J. Numer. Anal. 10, 1973): with c^H v = 1 it is
// u = M^-1 M' v, lambda <- lambda - 1 / c^H u, v <- u / c^H u, one LU of M (n x n) per step. The
// LU of the last step serves the null vectors too (its lambda is within the tolerance of the
// root), and that of the guess its start: a root costs one LU per step and no other.
RefinedRoot refine_delayed_root(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, double tau, Complex guess,
                                double tolerance, int max_iterations) {
    const Eigen::Index n = A0.rows();
    const Eigen::MatrixXcd A1c = A1.cast<Complex>();
    RefinedRoot root;
    root.value = guess;
    Eigen::PartialPivLU<Eigen::MatrixXcd> lu;
    Eigen::VectorXcd v, c;
    bool diverged = false, singular = false;  // singular: M exactly singular to working precision
    for (int k = 1; k <= max_iterations; ++k) {
        const Complex lambda = root.value;
        const Eigen::MatrixXcd M = characteristic_matrix(A0, A1, tau, lambda);
        if (!M.allFinite()) {
            diverged = true;
            break;
        }
        lu.compute(M);
        if (k == 1) {
            v = inverse_iteration(lu, n);  // the start: M's null vector at the guess
            c = v;                         // c^H v = 1 fixes v's scale and phase
        }
        const Eigen::VectorXcd u = lu.solve(v + tau * std::exp(-lambda * tau) * (A1c * v));  // M^-1 M' v
        if (!v.allFinite() || !u.allFinite()) {  // the LU of a finite M met a zero pivot
            singular = true;
            break;
        }
        const Complex cu = c.dot(u);
        const Complex step = -1.0 / cu;
        v = u / cu;
        root.value += step;
        root.iterations = k;
        if (!std::isfinite(std::abs(root.value)) || !v.allFinite()) {  // c^H u = 0, or overflow
            diverged = true;
            break;
        }
        if (std::abs(step) <= tolerance * std::max(1.0, std::abs(root.value))) {
            root.converged = true;
            break;
        }
    }
    if (diverged) root.value = guess;  // report the guess, unconverged, with its residual
    const Eigen::MatrixXcd M = characteristic_matrix(A0, A1, tau, root.value);
    if (root.converged) {
        root.right = v.normalized();
        root.left = inverse_iteration(lu.adjoint(), n);
        const double norm = M.norm();
        root.residual = norm > 0.0 ? (M * root.right).norm() / norm : 0.0;
    }
    if (singular) root.converged = true;  // the current value is a root to working precision
    if (!root.converged || singular || !root.right.allFinite() || !root.left.allFinite()) null_vectors(M, root);
    return root;
}

std::vector<CaseSensitivity> mode_sensitivities_batch(const CaseBatch& cases, const SensitivityOptions& options,
                                                      int threads) {
    validate_options(options);
    const long long n = cases.size();
    std::vector<CaseSensitivity> result(n);
    parallel_for(n, threads, [&](long long begin, long long end) {
        EigenvalueSolver solver(2 * dof_count(cases.config));
        for (long long i = begin; i < end; ++i) {
            result[i] = for_case(cases, i, [&] {
                const CaseLoop c = case_loop(cases, i, options);
                const Eigen::MatrixXd A = c.loop.A0 + c.A1;
                CaseSensitivity modes;
                for (const Complex lambda : least_damped(solver.compute(A), options, options.band, options.modes)) {
                    RefinedRoot root;
                    root.value = lambda;
                    null_vectors(characteristic_matrix(c.loop.A0, c.A1, 0.0, lambda), root);
                    modes.push_back(sensitivity_of(c, 0.0, root, false));
                }
                return modes;
            });
        }
    });
    return result;
}

std::vector<CaseSensitivity> delayed_mode_sensitivities_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                                              const DelayOptions& delay,
                                                              const SensitivityOptions& options, int threads) {
    validate_options(options);
    const long long n = validate_delays(cases, delays, delay);
    const double band = delay.band;  // the delayed index's band
    std::vector<CaseSensitivity> result(n);
    parallel_for(n, threads, [&](long long begin, long long end) {
        EigenvalueSolver solver;
        for (long long i = begin; i < end; ++i) {
            const double tau = delays(broadcast_index(delays.size(), i));
            result[i] = for_case(cases, i, [&] {
                const CaseLoop c = case_loop(cases, i, options);
                const bool delayed = tau >= kMinResolvedDelay;  // below: the undelayed loop, as the index
                const double t = delayed ? tau : 0.0;
                const Eigen::MatrixXd system = delayed ? cta_matrix(c.loop.A0, c.loop.Bd, c.loop.G, tau, delay)
                                                       : Eigen::MatrixXd(c.loop.A0 + c.A1);
                // A few more candidates than asked: two CTA roots may refine to the same exact one.
                const auto guesses = least_damped(solver.compute(system), options, band, options.modes + 2);
                CaseSensitivity modes;
                for (const Complex guess : guesses) {
                    const RefinedRoot root = refine_delayed_root(c.loop.A0, c.A1, t, guess);
                    const bool repeated = std::any_of(modes.begin(), modes.end(), [&](const ModeSensitivity& m) {
                        return std::abs(m.eigenvalue - root.value) <= 1e-8 * std::max(1.0, std::abs(root.value));
                    });
                    if (!repeated && root.value.imag() >= 0.0 && std::abs(root.value.imag()) <= band)
                        modes.push_back(sensitivity_of(c, t, root, true));
                }
                std::sort(modes.begin(), modes.end(),
                          [](const ModeSensitivity& a, const ModeSensitivity& b) { return a.zeta > b.zeta; });
                if (modes.size() > static_cast<std::size_t>(options.modes)) modes.resize(options.modes);
                return modes;
            });
        }
    });
    return result;
}

}  // namespace bogie
