#include "bogie/sqp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace bogie {
namespace {

// The elastic variable's weight in the relaxed subproblem: above the multipliers of the scaled
// problems (order 1 to 10), so that the relaxation only takes what the linearisation cannot meet.
constexpr double kElasticWeight = 1e3;
// Backtracking halvings of a step before the search gives up on it.
constexpr int kLineSearchSteps = 12;
// The Armijo fraction of the merit function's predicted decrease that a step must achieve.
constexpr double kArmijo = 0.1;
// The largest condition number of B kept (1-norm estimate; its square root bounds the subproblem's
// amplification).
constexpr double kMaxCondition = 1e8;

Eigen::VectorXd violation(const Eigen::VectorXd& c) { return (-c).cwiseMax(0.0); }

double largest(const Eigen::VectorXd& v) { return v.size() > 0 ? v.maxCoeff() : 0.0; }

// Powell's damped BFGS update of B by the step s and the Lagrangian gradient's change y: keeps B
// positive definite where the curvature s'y is small or negative (at constraints' corners).
void damped_bfgs(Eigen::MatrixXd& B, const Eigen::VectorXd& s, Eigen::VectorXd y) {
    const Eigen::VectorXd Bs = B * s;
    const double sBs = s.dot(Bs);
    if (!(sBs > 0.0)) return;
    double sy = s.dot(y);
    if (sy < 0.2 * sBs) {
        const double theta = 0.8 * sBs / (sBs - sy);
        y = theta * y + (1.0 - theta) * Bs;
        sy = s.dot(y);
    }
    B += y * y.transpose() / sy - Bs * Bs.transpose() / sBs;
    // Start afresh where B lost its positive definiteness to rounding, or became so ill-conditioned
    // that the subproblem's reduction (by B's Cholesky factor) would lose the step's accuracy: the
    // minimax problem's t has no curvature, and damping alone lets B's smallest eigenvalue fade.
    const Eigen::LLT<Eigen::MatrixXd> llt(B);
    if (llt.info() != Eigen::Success || !(llt.rcond() > 1.0 / kMaxCondition)) B.setIdentity();
}

void check_problem(const Eigen::VectorXd& x0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    if (lower.size() != x0.size() || upper.size() != x0.size())
        throw std::invalid_argument("sqp: bounds of " + std::to_string(lower.size()) + " and " +
                                    std::to_string(upper.size()) + " entries for " + std::to_string(x0.size()) +
                                    " variables");
    for (Eigen::Index j = 0; j < x0.size(); ++j)
        if (!std::isfinite(lower(j)) || !std::isfinite(upper(j)) || !(lower(j) <= upper(j)) || !std::isfinite(x0(j)))
            throw std::invalid_argument("sqp: variable " + std::to_string(j) + " has start " + std::to_string(x0(j)) +
                                        " and bounds [" + std::to_string(lower(j)) + ", " + std::to_string(upper(j)) +
                                        "] (finite, lower <= upper)");
}

SqpEvaluation evaluate(const SqpFunction& function, const Eigen::VectorXd& x, Eigen::Index constraints) {
    SqpEvaluation e = function(x);
    const Eigen::Index n = x.size();
    if (e.gradient.size() != n || (constraints >= 0 && e.c.size() != constraints) ||
        e.jacobian.rows() != e.c.size() || (e.c.size() > 0 && e.jacobian.cols() != n))
        throw std::invalid_argument("sqp: the function's gradient, constraints and Jacobian disagree in size");
    if (!std::isfinite(e.f) || !e.gradient.allFinite() || !e.c.allFinite() || !e.jacobian.allFinite())
        throw std::runtime_error("sqp: the function is not finite at a point of the box");
    return e;
}

}  // namespace

Eigen::VectorXd nonnegative_least_squares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f) {
    const Eigen::Index m = E.cols();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m);
    std::vector<char> passive(static_cast<std::size_t>(m), 0);
    const double tolerance = 1e-13 * std::max(1.0, E.norm() * std::max(1.0, f.norm()));
    const int limit = 3 * static_cast<int>(m) + 3;
    for (int outer = 0; outer < limit; ++outer) {
        const Eigen::VectorXd w = E.transpose() * (f - E * u);
        Eigen::Index entering = -1;
        double best = tolerance;
        for (Eigen::Index j = 0; j < m; ++j)
            if (!passive[j] && w(j) > best) best = w(j), entering = j;
        if (entering < 0) break;  // the Kuhn-Tucker conditions hold
        passive[entering] = 1;
        for (int inner = 0; inner < limit; ++inner) {
            std::vector<Eigen::Index> set;
            for (Eigen::Index j = 0; j < m; ++j)
                if (passive[j]) set.push_back(j);
            Eigen::MatrixXd Ep(E.rows(), static_cast<Eigen::Index>(set.size()));
            for (std::size_t k = 0; k < set.size(); ++k) Ep.col(static_cast<Eigen::Index>(k)) = E.col(set[k]);
            const Eigen::VectorXd z = Ep.colPivHouseholderQr().solve(f);
            double alpha = 1.0;
            Eigen::Index limiting = -1;
            for (std::size_t k = 0; k < set.size(); ++k) {
                const double zk = z(static_cast<Eigen::Index>(k)), uk = u(set[k]);
                if (zk <= 0.0) {
                    const double a = uk > 0.0 ? uk / (uk - zk) : 0.0;
                    if (limiting < 0 || a < alpha) alpha = a, limiting = set[k];
                }
            }
            if (limiting < 0) {
                u.setZero();
                for (std::size_t k = 0; k < set.size(); ++k) u(set[k]) = z(static_cast<Eigen::Index>(k));
                break;
            }
            if (inner == 0 && limiting == entering && u(entering) == 0.0) {
                passive[entering] = 0;  // its gradient was positive only by rounding: done
                return u;
            }
            for (std::size_t k = 0; k < set.size(); ++k)
                u(set[k]) += alpha * (z(static_cast<Eigen::Index>(k)) - u(set[k]));
            u(limiting) = 0.0;
            for (Eigen::Index j = 0; j < m; ++j)
                if (passive[j] && u(j) <= 0.0) passive[j] = 0, u(j) = 0.0;
        }
    }
    return u;
}

// By the least-distance problem: with G = L L', y = L' x + L^-1 a turns the problem into
// min |y| s.t. (C L'^-1) y >= b + C G^-1 a, whose solution is the residual of one NNLS
// (Lawson and Hanson, ch. 23, the dual of the least-distance problem).
bool solve_convex_qp(const Eigen::MatrixXd& G, const Eigen::VectorXd& a, const Eigen::MatrixXd& C,
                     const Eigen::VectorXd& b, Eigen::VectorXd& x, Eigen::VectorXd& multipliers) {
    const Eigen::Index n = G.rows(), m = C.rows();
    const Eigen::LLT<Eigen::MatrixXd> llt(G);
    if (llt.info() != Eigen::Success) throw std::invalid_argument("qp: the Hessian is not positive definite");
    const Eigen::VectorXd shift = llt.matrixL().solve(a);
    if (m == 0) {
        x = -llt.matrixU().solve(shift);
        multipliers.resize(0);
        return true;
    }
    const Eigen::MatrixXd Ct = llt.matrixL().solve(C.transpose());  // (C L'^-1)'
    const Eigen::VectorXd bh = b + Ct.transpose() * shift;
    Eigen::MatrixXd E(n + 1, m);
    E.topRows(n) = Ct;
    E.row(n) = bh.transpose();
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n + 1);
    f(n) = 1.0;
    const Eigen::VectorXd u = nonnegative_least_squares(E, f);
    const Eigen::VectorXd r = E * u - f;
    if (!(r(n) < 0.0)) return false;
    const Eigen::VectorXd y = -r.head(n) / r(n);
    // Inconsistent constraints leave r near 0 and y meaningless: check y against them.
    const double slack = 1e-9 * std::max(1.0, bh.cwiseAbs().maxCoeff());
    if (!y.allFinite() || ((Ct.transpose() * y - bh).array() < -slack).any()) return false;
    x = llt.matrixU().solve(y - shift);
    multipliers = u / (-r(n));
    return true;
}

SqpResult minimize_sqp(const SqpFunction& function, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, const SqpOptions& options) {
    check_problem(x0, lower, upper);
    const Eigen::Index n = x0.size();
    SqpResult result;
    Eigen::VectorXd x = x0.cwiseMax(lower).cwiseMin(upper);
    SqpEvaluation at = evaluate(function, x, -1);
    result.evaluations = 1;
    const Eigen::Index m = at.c.size();
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd rho = Eigen::VectorXd::Zero(m), lambda = Eigen::VectorXd::Zero(m);
    const auto merit = [&](const SqpEvaluation& e) { return e.f + rho.dot(violation(e.c)); };
    const auto meets_constraints = [&](const SqpEvaluation& e) {
        return largest(violation(e.c)) <= options.feasibility;
    };
    // The subproblem's rows: the linearised constraints, then the bounds of the step.
    Eigen::MatrixXd rows(m + 2 * n, n);
    rows.bottomRows(2 * n) << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
    int failed_searches = 0, short_steps = 0;
    for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
        result.iterations = iteration;
        rows.topRows(m) = at.jacobian;
        Eigen::VectorXd bounds(m + 2 * n);
        bounds << -at.c, lower - x, x - upper;
        Eigen::VectorXd d, multipliers;
        bool consistent = solve_convex_qp(B, at.gradient, rows, bounds, d, multipliers);
        if (!consistent && !B.isIdentity()) {  // perhaps B's conditioning, not the constraints: once more with I
            B.setIdentity();
            consistent = solve_convex_qp(B, at.gradient, rows, bounds, d, multipliers);
        }
        if (!consistent) {
            // Relaxed: one elastic variable s >= 0 added to every linearised constraint, at a cost.
            Eigen::MatrixXd G = Eigen::MatrixXd::Identity(n + 1, n + 1);
            G.topLeftCorner(n, n) = B;
            Eigen::VectorXd a(n + 1);
            a << at.gradient, kElasticWeight;
            Eigen::MatrixXd relaxed = Eigen::MatrixXd::Zero(m + 2 * n + 1, n + 1);
            relaxed.topLeftCorner(m + 2 * n, n) = rows;
            relaxed.col(n).head(m).setOnes();
            relaxed(m + 2 * n, n) = 1.0;
            Eigen::VectorXd relaxed_bounds(m + 2 * n + 1);
            relaxed_bounds << bounds, 0.0;
            Eigen::VectorXd z;
            if (!solve_convex_qp(G, a, relaxed, relaxed_bounds, z, multipliers)) break;
            d = z.head(n);
        }
        lambda = multipliers.head(m);
        for (Eigen::Index i = 0; i < m; ++i)
            rho(i) = std::max(std::abs(lambda(i)), 0.5 * (rho(i) + std::abs(lambda(i))));
        if (d.norm() < options.tolerance && meets_constraints(at)) {
            result.converged = true;
            break;
        }
        const double phi = merit(at), slope = at.gradient.dot(d) - rho.dot(violation(at.c));
        double alpha = 1.0;
        bool accepted = false;
        Eigen::VectorXd x_trial;
        SqpEvaluation trial;
        for (int k = 0; k < kLineSearchSteps; ++k, alpha *= 0.5) {
            x_trial = (x + alpha * d).cwiseMax(lower).cwiseMin(upper);
            trial = evaluate(function, x_trial, m);
            ++result.evaluations;
            if (merit(trial) <= phi + kArmijo * alpha * std::min(slope, 0.0)) {
                accepted = true;
                break;
            }
        }
        if (!accepted) {
            // No decrease along the quasi-Newton step: start the curvature afresh, once more.
            B.setIdentity();
            if (++failed_searches >= 2) break;
            continue;
        }
        failed_searches = 0;
        const Eigen::VectorXd s = x_trial - x;
        const Eigen::VectorXd y = (trial.gradient - trial.jacobian.transpose() * lambda) -
                                  (at.gradient - at.jacobian.transpose() * lambda);
        const double change = std::abs(trial.f - at.f);
        x = x_trial;
        at = std::move(trial);
        damped_bfgs(B, s, y);
        if ((change < options.tolerance || s.norm() < options.tolerance) && meets_constraints(at)) {
            result.converged = true;
            break;
        }
        short_steps = s.norm() < options.stall_step ? short_steps + 1 : 0;
        if (short_steps >= kStallSteps) break;
    }
    result.x = x;
    result.at = std::move(at);
    return result;
}

}  // namespace bogie
