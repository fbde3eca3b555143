// A small dense SQP for smooth problems of a few variables (the gain designs: 4 or 5), in C++ so
// that a design costs its eigen-analyses and nothing else: SciPy's SLSQP, driven from Python,
// spends about 110 us per iteration in the callbacks, three times an evaluation of the modes.
//
//   min f(x)  subject to  c(x) >= 0 (componentwise),  lower <= x <= upper.
//
// The method is that of SLSQP (D. Kraft, "A software package for sequential quadratic
// programming", DFVLR-FB 88-28, 1988): a BFGS approximation B of the Lagrangian's Hessian with
// Powell's damping; each step's quadratic subproblem reduced to a least-distance problem and solved
// by non-negative least squares (C. L. Lawson and R. J. Hanson, "Solving Least Squares Problems",
// 1974, ch. 23); an L1 merit function with Powell's penalty weights and backtracking. Where the
// linearised constraints are inconsistent the subproblem is relaxed by one elastic variable.
#pragma once

#include <functional>

#include <Eigen/Dense>

namespace bogie {

// f, its gradient, the constraints c and their Jacobian (rows: constraints) at one point.
struct SqpEvaluation {
    double f = 0.0;
    Eigen::VectorXd gradient;
    Eigen::VectorXd c;
    Eigen::MatrixXd jacobian;
};

using SqpFunction = std::function<SqpEvaluation(const Eigen::VectorXd& x)>;

struct SqpOptions {
    int max_iterations = 100;
    double tolerance = 1e-12;    // converged: |f change| or |step| below, with the constraints met
    double feasibility = 1e-10;  // the constraints are met when no c_i is below -feasibility
    // Stalled: stop after kStallSteps accepted steps in a row shorter than this (0: never). Where
    // the solution is not smooth (a minimax design at coalescing modes) the steps shrink by
    // backtracking while the merit creeps down, each step costing a dozen evaluations.
    double stall_step = 0.0;
};

// Accepted steps in a row below SqpOptions::stall_step that stop a run.
inline constexpr int kStallSteps = 3;

struct SqpResult {
    Eigen::VectorXd x;
    SqpEvaluation at;  // the evaluation at x
    int iterations = 0;
    int evaluations = 0;
    bool converged = false;
};

// From x0 (clipped to the bounds); the bounds must be finite with lower <= upper.
SqpResult minimize_sqp(const SqpFunction& function, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, const SqpOptions& options = {});

// min |E u - f| over u >= 0 (Lawson and Hanson's active-set algorithm).
Eigen::VectorXd nonnegative_least_squares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f);

// min 0.5 x'Gx + a'x subject to C x >= b, G symmetric positive definite. Returns false when the
// constraints are inconsistent; otherwise x and the multipliers (>= 0, one per row of C).
bool solve_convex_qp(const Eigen::MatrixXd& G, const Eigen::VectorXd& a, const Eigen::MatrixXd& C,
                     const Eigen::VectorXd& b, Eigen::VectorXd& x, Eigen::VectorXd& multipliers);

}  // namespace bogie
