#include "bogie/stability.hpp"

#include "bogie/checks.hpp"
#include "bogie/eigenvalues.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace bogie {

void validate_neutral_tolerance(double tolerance) { check_in_range("neutral_tolerance", tolerance, at_least(0.0), "rad/s"); }

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) { return EigenvalueSolver(A.rows()).compute(A); }

Modes modes(const Eigen::MatrixXd& A) {
    // Balanced first: Eigen's solver does not balance, and the CTA matrices span 8 decades.
    Eigen::MatrixXd balanced = A;
    const Eigen::VectorXd scale = balance(balanced);
    Eigen::EigenSolver<Eigen::MatrixXd> solver(balanced, /*computeEigenvectors=*/true);
    if (solver.info() != Eigen::Success) throw std::runtime_error("eigenvalue iteration did not converge");
    Modes result{solver.eigenvalues(), scale.asDiagonal() * solver.eigenvectors()};
    result.vectors.colwise().normalize();
    return result;
}

double damping_ratio(std::complex<double> lambda) {
    const double modulus = std::abs(lambda);
    return modulus > 0.0 ? lambda.real() / modulus : 0.0;
}

double zeta_max(const Eigen::Ref<const Eigen::VectorXcd>& values, double neutral_tolerance) {
    double best = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        if (std::abs(values(i)) > neutral_tolerance) best = std::max(best, damping_ratio(values(i)));
    }
    if (!std::isfinite(best)) {
        std::ostringstream msg;
        msg << "neutral_tolerance = " << neutral_tolerance
            << " rad/s leaves no eigenvalue to take zeta_max over";
        throw std::invalid_argument(msg.str());
    }
    return best;
}

}  // namespace bogie
