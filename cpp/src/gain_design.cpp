#include "bogie/gain_design.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "bogie/case_batch.hpp"
#include "bogie/checks.hpp"
#include "bogie/parallel.hpp"
#include "bogie/sensitivity.hpp"
#include "bogie/sqp.hpp"

namespace bogie {
namespace {

// The design variables v (the 4 gains, or k1 = k3 and k2 = k4) and gains = P (scale o u), u the
// scaled variables in [low, high]; the effort sum k_j^2 = sum_j count_j (scale_j u_j)^2 over the
// 4 gains' sum of scale^2, count_j the gains variable j sets.
struct Variables {
    Eigen::MatrixXd P;  // 4 x m, entries 0 or 1
    Eigen::VectorXd scale, low, high, count, weight;

    Eigen::Index size() const { return P.cols(); }
    Eigen::Vector4d gains(const Eigen::VectorXd& u) const { return P * scale.cwiseProduct(u.head(size())); }
    Eigen::VectorXd scaled(const Eigen::Vector4d& gains) const {  // the mean of the gains a variable sets
        return (P.transpose() * gains).cwiseQuotient(count).cwiseQuotient(scale);
    }
};

Variables variables_of(const GainCondition& c) {
    const Eigen::Vector4d box = c.low.cwiseAbs().cwiseMax(c.high.cwiseAbs());
    Variables v;
    const Eigen::Index m = c.symmetric ? 2 : 4;
    v.P = Eigen::MatrixXd::Zero(4, m);
    for (Eigen::Index j = 0; j < 4; ++j) v.P(j, j % m) = 1.0;
    v.scale = box.head(m);
    v.low = c.low.head(m).cwiseQuotient(v.scale);
    v.high = c.high.head(m).cwiseQuotient(v.scale);
    v.count = v.P.colwise().sum().transpose();
    v.weight = 2.0 * v.count.cwiseProduct(v.scale.cwiseAbs2()) / box.squaredNorm();
    return v;
}

void check_starts(const Eigen::MatrixXd& starts, int max_iterations) {
    if (starts.cols() != 4) throw std::invalid_argument("starts have " + std::to_string(starts.cols()) +
                                                        " columns; a start is 4 gains [k1, k2, k3, k4]");
    if (!starts.allFinite()) throw std::invalid_argument("starts: every gain must be finite");
    check_in_range("max_iterations", max_iterations, closed(1, 100000), "", " (SQP iterations per start)");
}

template <class Solve>
std::vector<GainSolution> for_starts(const Eigen::MatrixXd& starts, int threads, Solve solve) {
    std::vector<GainSolution> result(static_cast<std::size_t>(starts.rows()));
    parallel_for(starts.rows(), threads, [&](long long begin, long long end) {
        for (long long i = begin; i < end; ++i) result[i] = solve(Eigen::Vector4d(starts.row(i).transpose()));
    });
    return result;
}

// The SQP from x0 on the mode set's constraints; `objective` adds the objective to an evaluation
// whose c and jacobian hold the modes' zeta_i and d zeta_i / du, and turns them into its
// constraints; x's first entries are the scaled design variables u.
GainSolution solve(const GainCondition& c, const Variables& v, const Eigen::VectorXd& x0,
                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int max_iterations, double stall_step,
                   const std::function<void(const Eigen::VectorXd&, SqpEvaluation&)>& objective,
                   const std::function<double(const Eigen::VectorXd&, const SqpEvaluation&)>& zeta_max) {
    const Eigen::MatrixXd du = v.P * v.scale.asDiagonal();  // d gains / du
    int evaluations = 0;
    const SqpFunction function = [&](const Eigen::VectorXd& x) {
        ModeSet modes = mode_set(c, v.gains(x));
        ++evaluations;
        SqpEvaluation e;
        e.c = std::move(modes.zeta);
        e.jacobian = Eigen::MatrixXd::Zero(e.c.size(), x.size());
        e.jacobian.leftCols(v.size()) = modes.gradient * du;
        objective(x, e);
        return e;
    };
    SqpOptions options;
    options.max_iterations = max_iterations;
    options.stall_step = stall_step;
    const SqpResult r = minimize_sqp(function, x0, lower, upper, options);
    GainSolution solution;
    solution.gains = v.gains(r.x).cwiseMax(c.low).cwiseMin(c.high);
    solution.zeta_max = zeta_max(r.x, r.at);
    solution.iterations = r.iterations;
    solution.evaluations = evaluations;
    solution.converged = r.converged;
    return solution;
}

// The condition's CTA, with the nodes that start its exact roots (guess_nodes).
DelayOptions guess_options(const GainCondition& c) {
    DelayOptions options = c.delay;
    options.nodes = guess_nodes(c);
    return options;
}

}  // namespace

int guess_nodes(double longest_delay, double band, int nodes) {
    const double resolved = std::ceil(longest_delay * band) + 2.0;
    if (!std::isfinite(resolved) || resolved >= nodes) return nodes;
    return std::min(nodes, std::max(kMinGuessNodes, static_cast<int>(resolved)));
}

int guess_nodes(const GainCondition& c) {
    return guess_nodes(c.delays.empty() ? 0.0 : *std::max_element(c.delays.begin(), c.delays.end()), c.delay.band,
                       c.delay.nodes);
}

void validate(const GainCondition& c) {
    validate(c.params);
    validate_speed(c.speed);
    for (const double tau : c.delays) validate_delay(tau);
    if (!c.delays.empty()) {
        validate_nodes(c.delay.nodes);
        validate_band(c.delay.band);
    }
    for (int j = 0; j < 4; ++j) {
        const std::string name = "gain bound of k" + std::to_string(j + 1);
        check_in_range(name + " (lower)", c.low(j), finite());
        check_in_range(name + " (upper)", c.high(j), greater_than(c.low(j)));
        check_in_range(name + " (upper)", c.high(j), finite());
    }
    check_in_range("modes", c.modes, closed(1, 1000), "", " (least-damped modes per design delay)");
    if (c.symmetric && (c.low(0) != c.low(2) || c.low(1) != c.low(3) || c.high(0) != c.high(2) || c.high(1) != c.high(3)))
        throw std::invalid_argument("symmetric gains (k1 = k3, k2 = k4) need the same bounds for k1 and k3, and for k2 "
                                    "and k4");
}

ModeSet mode_set(const GainCondition& c, const Eigen::Vector4d& gains) {
    const CaseBatch cases{{c.params}, Eigen::VectorXd::Constant(1, c.speed), gains.transpose(),
                          Configuration::with_oscillators};
    SensitivityOptions options;
    options.modes = c.modes;
    options.neutral_tolerance = c.delay.neutral_tolerance;
    const std::vector<CaseSensitivity> cases_modes =
        c.delays.empty() ? mode_sensitivities_batch(cases, options, 1)
                         : delayed_mode_sensitivities_batch(
                               cases, Eigen::Map<const Eigen::VectorXd>(c.delays.data(),
                                                                        static_cast<Eigen::Index>(c.delays.size())),
                               guess_options(c), options, 1);
    const Eigen::Index per_case = c.modes, rows = per_case * static_cast<Eigen::Index>(cases_modes.size());
    // Missing modes (fewer in the band than asked): zeta = -1, the least a damping ratio can be.
    ModeSet set{Eigen::VectorXd::Constant(rows, -1.0), Eigen::MatrixXd::Zero(rows, 4)};
    for (std::size_t i = 0; i < cases_modes.size(); ++i)
        for (std::size_t j = 0; j < cases_modes[i].size(); ++j) {
            const Eigen::Index row = static_cast<Eigen::Index>(i) * per_case + static_cast<Eigen::Index>(j);
            set.zeta(row) = cases_modes[i][j].zeta;
            set.gradient.row(row) = cases_modes[i][j].d_zeta.head<4>().transpose();
        }
    return set;
}

// x = (u, t): min t s.t. t - zeta_i(P s u) >= 0, t in [-1, 1] (every damping ratio's range).
std::vector<GainSolution> least_zeta_solutions(const GainCondition& c, const Eigen::MatrixXd& starts,
                                               int max_iterations, int threads) {
    validate(c);
    check_starts(starts, max_iterations);
    const Variables v = variables_of(c);
    const Eigen::Index m = v.size();
    Eigen::VectorXd lower(m + 1), upper(m + 1);
    lower << v.low, -1.0;
    upper << v.high, 1.0;
    const auto objective = [m](const Eigen::VectorXd& x, SqpEvaluation& e) {
        e.f = x(m);
        e.gradient = Eigen::VectorXd::Unit(m + 1, m);
        e.c = (x(m) - e.c.array()).matrix();
        e.jacobian = -e.jacobian;
        e.jacobian.col(m).setOnes();
    };
    const auto zeta_max = [m](const Eigen::VectorXd& x, const SqpEvaluation& e) { return x(m) - e.c.minCoeff(); };
    return for_starts(starts, threads, [&](const Eigen::Vector4d& start) {
        Eigen::VectorXd x0(m + 1);
        x0 << v.scaled(start).cwiseMax(v.low).cwiseMin(v.high), 0.0;
        x0(m) = std::clamp(mode_set(c, v.gains(x0)).zeta.maxCoeff(), -1.0, 1.0);
        GainSolution s = solve(c, v, x0, lower, upper, max_iterations, kStallStep, objective, zeta_max);
        ++s.evaluations;  // the start's t
        return s;
    });
}

// u: min effort(u) s.t. target - zeta_i(P s u) >= 0. An end stalled just above zeta_set (the line
// search fails at a kink of the modes: coalescing modes, a mode at the band's edge) is continued
// once from where it stopped with the target tightened by twice its excess.
std::vector<GainSolution> least_effort_solutions(const GainCondition& c, double zeta_set,
                                                 const Eigen::MatrixXd& starts, int max_iterations, int threads) {
    validate(c);
    check_in_range("zeta_set", zeta_set, closed(-1.0, 1.0));
    check_starts(starts, max_iterations);
    const Variables v = variables_of(c);
    const auto solve_to = [&](double target, const Eigen::VectorXd& u0) {
        const auto objective = [&](const Eigen::VectorXd& u, SqpEvaluation& e) {
            e.f = 0.5 * v.weight.dot(u.cwiseAbs2());
            e.gradient = v.weight.cwiseProduct(u);
            e.c = (target - e.c.array()).matrix();
            e.jacobian = -e.jacobian;
        };
        const auto zeta_max = [&](const Eigen::VectorXd&, const SqpEvaluation& e) { return target - e.c.minCoeff(); };
        return solve(c, v, u0, v.low, v.high, max_iterations, 0.0, objective, zeta_max);
    };
    return for_starts(starts, threads, [&](const Eigen::Vector4d& start) {
        GainSolution end = solve_to(zeta_set, v.scaled(start));
        const double excess = end.zeta_max - zeta_set;
        if (excess > kDesignFeasibility && excess <= kBackOffWindow) {
            GainSolution retried = solve_to(std::max(zeta_set - 2.0 * excess, -1.0), v.scaled(end.gains));
            retried.iterations += end.iterations;
            retried.evaluations += end.evaluations;
            if (retried.zeta_max <= zeta_set + kDesignFeasibility) return retried;
            end.iterations = retried.iterations;
            end.evaluations = retried.evaluations;
        }
        return end;
    });
}

}  // namespace bogie
