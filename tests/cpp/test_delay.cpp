#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bogie/batch.hpp"
#include "bogie/delay.hpp"
#include "helpers.hpp"

using namespace bogie;

namespace {
CaseBatch paper_case(double speed) {
    BogieParameters p;
    p.yaw_damper_fault = true;
    Eigen::MatrixXd gains(1, 4);
    gains << 1858.0, 40630.0, 1858.0, 40630.0;
    return CaseBatch{{p}, Eigen::VectorXd::Constant(1, speed), gains, Configuration::with_oscillators};
}
}  // namespace

TEST_CASE("the Chebyshev matrix differentiates polynomials of degree <= N exactly") {
    const int N = 6;
    const Eigen::MatrixXd D = chebyshev_differentiation(N);
    Eigen::VectorXd x(N + 1), f(N + 1), df(N + 1);
    for (int j = 0; j <= N; ++j) {
        x(j) = std::cos(M_PI * j / N);
        f(j) = std::pow(x(j), 5) - 2 * x(j) * x(j);
        df(j) = 5 * std::pow(x(j), 4) - 4 * x(j);
    }
    CHECK((D * f - df).cwiseAbs().maxCoeff() <= 1e-12);
}

TEST_CASE("reduced and full CTA give the same roots in the band") {
    const CaseBatch cases = paper_case(350.0 / 3.6);
    const Eigen::VectorXd delays = Eigen::VectorXd::Constant(1, 0.015);
    DelayOptions reduced, full;
    full.form = CtaForm::full;
    CHECK(delayed_system_matrix(cases, delays, 0, reduced).rows() == 16 + 2 * 20);
    CHECK(delayed_system_matrix(cases, delays, 0, full).rows() == 16 * 21);
    const Eigen::MatrixXd a = delayed_index_batch(cases, delays, reduced);
    const Eigen::MatrixXd b = delayed_index_batch(cases, delays, full);
    CHECK(a(0, 0) == doctest::Approx(b(0, 0)).epsilon(1e-9));
    CHECK(a(0, 1) == doctest::Approx(b(0, 1)).epsilon(1e-9));
    // The full form also meshes the states that are not delayed: their transport modes are extra,
    // strongly damped roots, so it counts more roots in the band than the reduced form.
    CHECK(b(0, 2) >= a(0, 2));
}

TEST_CASE("a vanishing delay recovers the undelayed index") {
    // Below kMinResolvedDelay the delayed index is the undelayed closed loop's, exactly (the CTA at
    // 1e-12 s read 1.0 against -0.158). Just above it the CTA is still resolved: tau = 2e-6 s
    // against the undelayed loop, measured 2.2e-5 relative (the delay's own effect, d zeta / d tau
    // ~ 3.5 per s); a CTA that lost the feedback or its sign would be off by its whole effect, 0.2.
    const CaseBatch cases = paper_case(300.0 / 3.6);
    const StateSpace ss = state_space(cases.params[0], cases.speeds(0), Configuration::with_oscillators);
    const double undelayed = zeta_max(eigenvalues(closed_loop(ss, cases.params[0], cases.gains.row(0).transpose())));
    for (const double tau : {0.0, 1e-12, 1e-9, 0.99 * kMinResolvedDelay})
        CHECK(delayed_index_batch(cases, Eigen::VectorXd::Constant(1, tau), DelayOptions{})(0, 0) == undelayed);
    const Eigen::MatrixXd index = delayed_index_batch(cases, Eigen::VectorXd::Constant(1, 2e-6), DelayOptions{});
    CHECK(index(0, 0) != undelayed);
    CHECK(index(0, 0) == doctest::Approx(undelayed).epsilon(1e-4));
}

TEST_CASE("the index's node spread measures the CTA's convergence") {
    // At 15 ms the CTA has converged (spread 4e-14 measured); at 2 s it has not (5e-2 measured):
    // the band then holds more roots than 20 nodes resolve.
    const CaseBatch cases = paper_case(350.0 / 3.6);
    DelayOptions options;
    options.check_nodes = 30;
    Eigen::VectorXd delays(2);
    delays << 0.015, 2.0;
    const Eigen::MatrixXd index = delayed_index_batch(cases, delays, options);
    CHECK(index(0, 3) < 1e-10);
    CHECK(index(1, 3) > 1e-3);
    CHECK(std::isnan(delayed_index_batch(cases, delays, DelayOptions{})(0, 3)));  // unchecked
    options.check_nodes = 1;
    CHECK_THROWS_AS(delayed_index_batch(cases, delays, options), std::invalid_argument);
}

TEST_CASE("delay inputs are checked") {
    const CaseBatch cases = paper_case(80.0);
    DelayOptions options;
    CHECK_THROWS_AS(delayed_index_batch(cases, Eigen::VectorXd::Constant(1, -0.01), options), std::invalid_argument);
    CHECK_THROWS_AS(delayed_index_batch(cases, Eigen::VectorXd::Constant(1, std::nan("")), options), std::invalid_argument);
    options.nodes = 1;
    CHECK_THROWS_AS(delayed_index_batch(cases, Eigen::VectorXd::Constant(1, 0.01), options), std::invalid_argument);
    options = DelayOptions{};
    options.band = 0.0;
    CHECK_THROWS_AS(delayed_index_batch(cases, Eigen::VectorXd::Constant(1, 0.01), options), std::invalid_argument);
    // A band that excludes every root: only oscillatory roots, band below them.
    Eigen::VectorXcd only_oscillatory(2);
    only_oscillatory << std::complex<double>(-1.0, 5.0), std::complex<double>(-1.0, -5.0);
    CHECK_THROWS_AS(band_limited_index(only_oscillatory, 1.0, 1e-3), std::invalid_argument);
    CaseBatch no_gains = cases;
    no_gains.gains.resize(0, 4);
    CHECK_THROWS_AS(delayed_index_batch(no_gains, Eigen::VectorXd::Constant(1, 0.01), DelayOptions{}), std::invalid_argument);
    CHECK_THROWS_AS(cta_full(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2), 0.0, 10), std::invalid_argument);
}

TEST_CASE("modes of a badly scaled CTA matrix agree with the eigenvalues-only solver") {
    // Norm 3e8: without balancing, Eigen's solver is off by 3e-5 in the index at 20 km/h.
    const CaseBatch cases = paper_case(20.0 / 3.6);
    const Eigen::VectorXd delays = Eigen::VectorXd::Constant(1, 0.015);
    const DelayOptions options;
    const Eigen::MatrixXd M = delayed_system_matrix(cases, delays, 0, options);
    const Modes m = modes(M);
    const Eigen::VectorXcd values = eigenvalues(M);
    CHECK(band_limited_index(m.values, options.band, 1e-3).zeta_max ==
          doctest::Approx(band_limited_index(values, options.band, 1e-3).zeta_max).epsilon(1e-10));
    for (Eigen::Index j = 0; j < M.rows(); ++j) {
        if (std::abs(m.values(j).imag()) > options.band) continue;
        const Eigen::VectorXcd residual = M * m.vectors.col(j) - m.values(j) * m.vectors.col(j);
        CHECK(residual.norm() <= 1e-8 * std::max(1.0, std::abs(m.values(j))));
    }
    // The state part (the first 16 rows, theta = 0) of each eigenvector, renormalised to unit length.
    const std::vector<Modes> state_parts = delayed_modes_batch(cases, delays, options);
    REQUIRE(state_parts[0].vectors.rows() == 16);
    for (Eigen::Index j = 0; j < state_parts[0].vectors.cols(); ++j)
        CHECK(std::abs(state_parts[0].vectors.col(j).norm() - 1.0) <= 1e-12);
    CHECK_THROWS_AS(delayed_index_batch(cases, Eigen::VectorXd(0), options), std::invalid_argument);
}
