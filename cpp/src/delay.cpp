#include "bogie/delay.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bogie/checks.hpp"
#include "bogie/parameters.hpp"

namespace bogie {
namespace {
void validate_discretised_delay(double tau) {
    check_positive("delay", tau, "s", ": the CTA discretises a delay (at 0, use the undelayed matrix)");
}
}  // namespace

void validate_delay(double tau) { check_in_range("delay", tau, at_least(0.0), "s"); }

void validate_nodes(int N) {
    check_in_range("nodes", N, closed(kMinNodes, kMaxNodes), "", " (Chebyshev nodes of the CTA)");
}

void validate_band(double band) { check_in_range("band", band, {0.0, kInf, false, true}, "rad/s"); }  // inf: no limit

Eigen::MatrixXd chebyshev_differentiation(int N) {
    validate_nodes(N);
    Eigen::VectorXd x(N + 1), c(N + 1);
    for (int j = 0; j <= N; ++j) {
        x(j) = std::cos(kPi * j / N);
        c(j) = ((j == 0 || j == N) ? 2.0 : 1.0) * ((j % 2) ? -1.0 : 1.0);
    }
    Eigen::MatrixXd D(N + 1, N + 1);
    for (int i = 0; i <= N; ++i) {
        double row_sum = 0.0;
        for (int j = 0; j <= N; ++j) {
            if (i == j) continue;
            D(i, j) = c(i) / c(j) / (x(i) - x(j));
            row_sum += D(i, j);
        }
        D(i, i) = -row_sum;  // negative-sum trick: rows of a differentiation matrix sum to 0
    }
    return D;
}

Eigen::MatrixXd cta_full(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, double tau, int N) {
    validate_discretised_delay(tau);
    const Eigen::Index n = A0.rows();
    const Eigen::MatrixXd D = chebyshev_differentiation(N) * (2.0 / tau);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n * (N + 1), n * (N + 1));
    M.topLeftCorner(n, n) = A0;
    M.block(0, n * N, n, n) = A1;
    for (int i = 1; i <= N; ++i)
        for (int j = 0; j <= N; ++j)
            M.block(n * i, n * j, n, n).diagonal().setConstant(D(i, j));
    return M;
}

Eigen::MatrixXd cta_reduced(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Cd,
                            double tau, int N) {
    validate_discretised_delay(tau);
    const Eigen::Index n = A0.rows(), r = Cd.rows();
    const Eigen::MatrixXd D = chebyshev_differentiation(N) * (2.0 / tau);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + r * N, n + r * N);
    M.topLeftCorner(n, n) = A0;
    M.block(0, n + r * (N - 1), n, r) = Bd;
    for (int i = 1; i <= N; ++i) {
        M.block(n + r * (i - 1), 0, r, n) = D(i, 0) * Cd;
        for (int j = 1; j <= N; ++j) M.block(n + r * (i - 1), n + r * (j - 1), r, r).diagonal().setConstant(D(i, j));
    }
    return M;
}

Eigen::MatrixXd cta_matrix(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Cd,
                           double tau, const DelayOptions& options) {
    if (options.form == CtaForm::full) return cta_full(A0, Bd * Cd, tau, options.nodes);
    return cta_reduced(A0, Bd, Cd, tau, options.nodes);
}

DelayIndex band_limited_index(const Eigen::Ref<const Eigen::VectorXcd>& values, double band, double neutral_tolerance) {
    validate_band(band);
    DelayIndex index{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 0};
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        const std::complex<double> lambda = values(i);
        if (std::abs(lambda.imag()) > band || std::abs(lambda) <= neutral_tolerance) continue;
        index.zeta_max = std::max(index.zeta_max, lambda.real() / std::abs(lambda));
        index.spectral_abscissa = std::max(index.spectral_abscissa, lambda.real());
        ++index.roots_in_band;
    }
    if (index.roots_in_band == 0) {
        std::ostringstream msg;
        msg << "band = " << band << " rad/s excludes every root: widen it";
        throw std::invalid_argument(msg.str());
    }
    return index;
}

}  // namespace bogie
