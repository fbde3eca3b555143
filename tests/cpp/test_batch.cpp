#include <doctest/doctest.h>

#include <stdexcept>

#include "bogie/batch.hpp"

using namespace bogie;

namespace {
Eigen::MatrixXd some_gains(int n) {
    Eigen::MatrixXd g(n, 4);
    for (int i = 0; i < n; ++i) g.row(i) << 500.0 * i, 3000.0 * i, -200.0 * i, 2500.0 * i;
    return g;
}
BogieParameters faulty() {
    BogieParameters p;
    p.yaw_damper_fault = true;
    return p;
}
}  // namespace

TEST_CASE("batch zeta_max equals the case-by-case eigen-analysis, whatever the thread count") {
    const BogieParameters p = faulty();
    const double v = 350.0 / 3.6;
    const Eigen::MatrixXd gains = some_gains(37);
    const CaseBatch cases{{p}, Eigen::VectorXd::Constant(1, v), gains, Configuration::with_oscillators};
    const Eigen::VectorXd serial = zeta_max_batch(cases, kDefaultNeutralTolerance, 1);
    const Eigen::VectorXd threaded = zeta_max_batch(cases, kDefaultNeutralTolerance, 4);
    CHECK((serial - threaded).norm() == 0.0);
    const StateSpace ss = state_space(p, v, Configuration::with_oscillators);
    for (int i = 0; i < gains.rows(); ++i) {
        const Eigen::Vector4d k = gains.row(i).transpose();
        CHECK(serial(i) == doctest::Approx(zeta_max(eigenvalues(closed_loop_reordered(ss, p, k)))).epsilon(1e-9));
    }
}

TEST_CASE("batch over speeds and over parameter sets broadcasts single entries") {
    const BogieParameters p = faulty();
    const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(9, 20.0, 160.0);
    const Eigen::MatrixXd one_gain = some_gains(2).bottomRows(1);
    const Eigen::VectorXd over_speeds =
        zeta_max_batch({{p}, speeds, one_gain, Configuration::with_oscillators});
    std::vector<BogieParameters> params(9, p);
    for (int i = 0; i < 9; ++i) params[i].equivalent_conicity = 0.05 + 0.02 * i;
    const Eigen::VectorXd over_params =
        zeta_max_batch({params, Eigen::VectorXd::Constant(1, 90.0), one_gain, Configuration::with_oscillators});
    for (int i = 0; i < 9; ++i) {
        const Eigen::Vector4d k = one_gain.row(0).transpose();
        CHECK(over_speeds(i) == doctest::Approx(zeta_max(eigenvalues(closed_loop(state_space(p, speeds(i), Configuration::with_oscillators), p, k)))));
        CHECK(over_params(i) == doctest::Approx(zeta_max(eigenvalues(closed_loop(state_space(params[i], 90.0, Configuration::with_oscillators), params[i], k)))));
    }
    const Eigen::MatrixXcd values = eigenvalues_batch({{p}, speeds, Eigen::MatrixXd(0, 4), Configuration::passive});
    CHECK(values.rows() == 9);
    CHECK(values.cols() == 12);
    const std::vector<Modes> modes = modes_batch({{p}, speeds, Eigen::MatrixXd(0, 4), Configuration::passive});
    const Eigen::MatrixXd A = state_space(p, speeds(3), Configuration::passive).A;
    for (Eigen::Index j = 0; j < 12; ++j) {
        const Eigen::VectorXcd residual = A * modes[3].vectors.col(j) - modes[3].values(j) * modes[3].vectors.col(j);
        CHECK(residual.norm() <= 1e-9 * A.norm());
    }
}

TEST_CASE("batch inputs of the wrong shape or value are rejected before any work") {
    const BogieParameters p;
    const Eigen::VectorXd three = Eigen::VectorXd::Constant(3, 50.0);
    CHECK_THROWS_AS(zeta_max_batch({{p}, three, some_gains(2), Configuration::with_oscillators}), std::invalid_argument);
    CHECK_THROWS_AS(zeta_max_batch({{p}, three, Eigen::MatrixXd::Zero(3, 3), Configuration::with_oscillators}), std::invalid_argument);
    CHECK_THROWS_AS(zeta_max_batch({{p}, three, some_gains(3), Configuration::passive}), std::invalid_argument);
    CHECK_THROWS_AS(zeta_max_batch({{}, three, some_gains(3), Configuration::with_oscillators}), std::invalid_argument);
    CHECK_THROWS_AS(zeta_max_batch({{p}, Eigen::VectorXd(0), some_gains(3), Configuration::with_oscillators}), std::invalid_argument);
    Eigen::VectorXd bad_speed = three;
    bad_speed(1) = -1.0;
    CHECK_THROWS_AS(zeta_max_batch({{p}, bad_speed, some_gains(3), Configuration::with_oscillators}), std::invalid_argument);
    Eigen::MatrixXd huge = some_gains(3);
    huge(2, 1) = 1e12;  // beyond kMaxGain
    CHECK_THROWS_AS(zeta_max_batch({{p}, three, huge, Configuration::with_oscillators}), std::invalid_argument);
}

TEST_CASE("a failing case of a batch is named by its index, speed and gains") {
    // A neutral tolerance above every root leaves none in the band: the message says which case failed.
    const BogieParameters p;
    DelayOptions options;
    options.neutral_tolerance = 1e12;
    try {
        delayed_index_batch({{p}, Eigen::VectorXd::Constant(2, 50.0), some_gains(2), Configuration::with_oscillators},
                            Eigen::VectorXd::Constant(1, 0.01), options, 1);
        FAIL("no exception");
    } catch (const std::invalid_argument& error) {
        const std::string what = error.what();
        CHECK(what.find("case 0 (speed 180 km/h, gains [") != std::string::npos);
        CHECK(what.find("band") != std::string::npos);
    }
}
