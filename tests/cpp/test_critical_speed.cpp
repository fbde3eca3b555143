#include <doctest/doctest.h>

#include <stdexcept>

#include "bogie/batch.hpp"
#include "bogie/critical_speed.hpp"

using namespace bogie;

namespace {
BogieParameters faulty() {
    BogieParameters p;
    p.yaw_damper_fault = true;
    return p;
}
}  // namespace

TEST_CASE("critical speed: the fault lowers it, and the bracket meets the tolerance") {
    const Eigen::MatrixXd none(0, 4);
    const CriticalSpeedResult design = critical_speed(BogieParameters{}, none, Configuration::passive, 20 / 3.6, 800 / 3.6, 60, 1e-3);
    const CriticalSpeedResult fault = critical_speed(faulty(), none, Configuration::passive, 20 / 3.6, 800 / 3.6, 60, 1e-3);
    REQUIRE(design.status == CriticalSpeedStatus::found);
    REQUIRE(fault.status == CriticalSpeedStatus::found);
    CHECK(fault.speed < design.speed);
    CHECK(fault.upper_speed - fault.lower_speed <= 1e-3);
    // Just below the critical speed the bogie is stable, just above it is not.
    const auto zeta_at = [](double v) {
        return zeta_max_batch({{faulty()}, Eigen::VectorXd::Constant(1, v), Eigen::MatrixXd(0, 4), Configuration::passive})(0);
    };
    CHECK(zeta_at(fault.lower_speed) < 0.0);
    CHECK(zeta_at(fault.upper_speed) >= 0.0);
}

TEST_CASE("critical speed reports a range without a crossing instead of inventing one") {
    const Eigen::MatrixXd none(0, 4);
    const CriticalSpeedResult low = critical_speed(BogieParameters{}, none, Configuration::passive, 5.0, 30.0, 10, 1e-3);
    CHECK(low.status == CriticalSpeedStatus::stable_throughout);
    const CriticalSpeedResult high = critical_speed(faulty(), none, Configuration::passive, 150.0, 200.0, 10, 1e-3);
    CHECK(high.status == CriticalSpeedStatus::unstable_at_lowest_speed);
    CHECK_THROWS_AS(critical_speed(BogieParameters{}, none, Configuration::passive, 50.0, 40.0, 10, 1e-3), std::invalid_argument);
    CHECK_THROWS_AS(critical_speed(BogieParameters{}, none, Configuration::passive, 5.0, 40.0, 1, 1e-3), std::invalid_argument);
}
