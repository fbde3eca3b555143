#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <stdexcept>

#include "bogie/batch.hpp"
#include "bogie/sensitivity.hpp"

using namespace bogie;

namespace {
const double kSpeed = 350.0 / 3.6;

CaseBatch paper_case(const Eigen::MatrixXd& gains) {
    BogieParameters p;
    p.yaw_damper_fault = true;
    return CaseBatch{{p}, Eigen::VectorXd::Constant(1, kSpeed), gains, Configuration::with_oscillators};
}

Eigen::MatrixXd paper_gains() {
    Eigen::MatrixXd g(1, 4);
    g << 1858.0, 40630.0, 1858.0, 40630.0;
    return g;
}

// d f / dx by the fourth-order central difference with step h.
template <class F>
double difference(F f, double h) {
    return (8.0 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12.0 * h);
}
}  // namespace

TEST_CASE("a root of a scalar delay equation is refined to rounding, with unit null vectors") {
    // x' = a x + b x(t - tau): lambda - a - b exp(-lambda tau) = 0; started 5 % off a root.
    const double a = -1.0, b = -2.0, tau = 0.5;
    Eigen::MatrixXd A0(1, 1), A1(1, 1);
    A0 << a;
    A1 << b;
    RefinedRoot root = refine_delayed_root(A0, A1, tau, {-0.5, 2.0});
    const std::complex<double> lambda = root.value;
    CHECK(root.converged);
    CHECK(std::abs(lambda - a - b * std::exp(-lambda * tau)) <= 1e-14 * std::abs(lambda));
    CHECK(std::abs(root.right.norm() - 1.0) <= 1e-15);
    // From 5 % off the root just found, Newton comes back to it.
    root = refine_delayed_root(A0, A1, tau, lambda * 1.05);
    CHECK(std::abs(root.value - lambda) <= 1e-14 * std::abs(lambda));
    CHECK(root.iterations < 10);
}

TEST_CASE("gain derivatives of zeta_max equal differences of the batch index") {
    const Eigen::MatrixXd gains = paper_gains();
    const SensitivityOptions options;
    const CaseSensitivity modes = mode_sensitivities_batch(paper_case(gains), options, 1)[0];
    REQUIRE(modes.size() == 4);
    for (std::size_t j = 1; j < modes.size(); ++j) CHECK(modes[j - 1].zeta >= modes[j].zeta);
    CHECK(modes[0].zeta == doctest::Approx(zeta_max_batch(paper_case(gains))(0)).epsilon(1e-13));
    for (int k = 0; k < 4; ++k) {
        const double h = 1e-3 * gains(0, k);
        const double expected = difference([&](double dk) {
            Eigen::MatrixXd moved = gains;
            moved(0, k) += dk;
            return zeta_max_batch(paper_case(moved))(0);
        }, h);
        CHECK(modes[0].d_zeta(k) == doctest::Approx(expected).epsilon(1e-6));
    }
}

TEST_CASE("the delay derivative of the delayed loop's least-damped root equals its difference") {
    const CaseBatch cases = paper_case(paper_gains());
    const SensitivityOptions options;
    const DelayOptions delay;
    const double tau = 0.015;
    const auto zeta_at = [&](double dt) {
        return delayed_mode_sensitivities_batch(cases, Eigen::VectorXd::Constant(1, tau + dt), delay, options, 1)[0][0];
    };
    const ModeSensitivity mode = zeta_at(0.0);
    CHECK(mode.residual <= 1e-14);
    CHECK(mode.d_zeta.size() == 5);  // k1..k4, then the delay
    CHECK(mode.d_zeta(4) == doctest::Approx(difference([&](double dt) { return zeta_at(dt).zeta; }, 1e-5)).epsilon(1e-6));
}

TEST_CASE("the passive bogie has zero gain derivatives; bad options are refused by name") {
    BogieParameters p;
    const CaseBatch passive{{p}, Eigen::VectorXd::Constant(1, kSpeed), Eigen::MatrixXd(0, 4), Configuration::passive};
    SensitivityOptions options;
    const ModeSensitivity mode = mode_sensitivities_batch(passive, options)[0][0];
    CHECK(mode.d_zeta.head(4).norm() == 0.0);
    options.modes = 0;
    CHECK_THROWS_WITH_AS(mode_sensitivities_batch(passive, options), doctest::Contains("modes = 0"), std::invalid_argument);
    options.modes = 4;
    options.parameters = {999};
    CHECK_THROWS_WITH_AS(mode_sensitivities_batch(passive, options), doctest::Contains("parameter index = 999"),
                         std::invalid_argument);
}
