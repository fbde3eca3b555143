#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "bogie/critical_speed.hpp"
#include "bogie/model.hpp"
#include "bogie/stability.hpp"
#include "helpers.hpp"

using namespace bogie;

namespace {
// Largest imaginary part among eigenvalues below `limit` rad/s: the kinematic mode at low speed.
double kinematic_frequency(const Eigen::VectorXcd& values, double expected) {
    return std::abs(bogie_test::nearest(values, {0.0, expected}).imag());
}
}  // namespace

TEST_CASE("damping ratio: Re/|lambda|, and 0 at lambda = 0") {
    CHECK(damping_ratio({-3.0, 4.0}) == doctest::Approx(-0.6));
    CHECK(damping_ratio({0.0, 0.0}) == 0.0);
}

TEST_CASE("zeta_max leaves out neutral eigenvalues and refuses a tolerance that leaves none") {
    Eigen::VectorXcd values(3);
    values << std::complex<double>(1e-6, 0.0), std::complex<double>(-1.0, 2.0), std::complex<double>(-1.0, -2.0);
    CHECK(zeta_max(values, 1e-3) == doctest::Approx(-1.0 / std::sqrt(5.0)));
    CHECK(zeta_max(values, 0.0) == doctest::Approx(1.0));
    CHECK_THROWS_AS(zeta_max(values, 10.0), std::invalid_argument);
    CHECK_THROWS_AS(validate_neutral_tolerance(-1.0), std::invalid_argument);
}

TEST_CASE("free wheelsets hunt at Klingel's kinematic frequency at low speed") {
    BogieParameters p;
    p.primary_lateral_stiffness = 0.0;
    p.primary_longitudinal_stiffness = 0.0;
    const double v = 1.0;
    const double wavelength = 2 * M_PI * std::sqrt(p.wheel_radius * p.contact_semispacing / p.equivalent_conicity);
    const double expected = 2 * M_PI * v / wavelength;
    const Eigen::VectorXcd values = eigenvalues(state_space(p, v, Configuration::passive).A);
    // Inertia corrects the kinematic frequency by O(v^2 m / f22): 1e-4 at 1 m/s.
    CHECK(kinematic_frequency(values, expected) == doctest::Approx(expected).epsilon(1e-3));
}

TEST_CASE("a rigid two-axle bogie hunts at the rigid-bogie kinematic frequency") {
    BogieParameters p;
    p.primary_lateral_stiffness = 1e11;
    p.primary_longitudinal_stiffness = 1e11;
    p.secondary_lateral_stiffness = 0.0;
    p.secondary_longitudinal_stiffness = 0.0;
    p.yaw_damping = 0.0;
    p.secondary_lateral_damping = 0.0;
    const double v = 1.0, l0 = p.contact_semispacing, b = p.semi_wheelbase;
    // Zero net creep force and moment on the rigid bogie give the wavelength
    // 2 pi sqrt(r0 l0 / lambda (1 + (f22 / f11) b^2 / l0^2)); the textbook form without f22 / f11
    // assumes equal creep coefficients and would be 4 % off here.
    const double ratio = p.kalker_lateral / p.kalker_longitudinal;
    const double wavelength =
        2 * M_PI * std::sqrt(p.wheel_radius * l0 / p.equivalent_conicity * (1 + ratio * b * b / (l0 * l0)));
    const double expected = 2 * M_PI * v / wavelength;
    const Eigen::VectorXcd values = eigenvalues(state_space(p, v, Configuration::passive).A);
    // Tolerance: creep forces deflect the 1e11 N/m primary suspension by a relative 1e-4.
    CHECK(kinematic_frequency(values, expected) == doctest::Approx(expected).epsilon(2e-3));
}

TEST_CASE("wheelsets on a clamped frame reach Wickens' single-wheelset critical speed") {
    BogieParameters p;
    p.primary_longitudinal_stiffness = 9e6;  // half the default: Wickens' speed inside the speed range
    p.secondary_lateral_stiffness = 1e13;
    p.secondary_longitudinal_stiffness = 1e13 / (p.yaw_damper_semispacing * p.yaw_damper_semispacing);
    const double m = p.wheelset_mass, I = p.wheelset_yaw_inertia, f11 = p.kalker_longitudinal, f22 = p.kalker_lateral;
    const double l0 = p.contact_semispacing, r0 = p.wheel_radius, lambda = p.equivalent_conicity;
    const double Ky = p.primary_lateral_stiffness;
    const double Kpsi = p.primary_lateral_semispacing * p.primary_lateral_semispacing * p.primary_longitudinal_stiffness;
    const double numerator = 4 * l0 * r0 * (I * Kpsi * f22 * f22 + I * Ky * f11 * f22 * l0 * l0 +
                                            m * Kpsi * f11 * f22 * l0 * l0 + m * Ky * f11 * f11 * std::pow(l0, 4));
    const double denominator = 4 * lambda * std::pow(I * f22 + m * f11 * l0 * l0, 2) - l0 * r0 * std::pow(I * Ky - m * Kpsi, 2);
    const double expected = std::sqrt(numerator / denominator);
    const CriticalSpeedResult result = critical_speed(p, Eigen::MatrixXd(0, 4), Configuration::passive, 2.0, kMaxSpeed, 200, 1e-4);
    REQUIRE(result.status == CriticalSpeedStatus::found);
    // A 1e13 N/m clamp leaves the frame a relative compliance of 1e-6: agreement to 1e-4 is ample.
    CHECK(result.speed == doctest::Approx(expected).epsilon(1e-4));
}
