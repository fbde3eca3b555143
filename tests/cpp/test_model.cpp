#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "bogie/model.hpp"
#include "bogie/stability.hpp"
#include "helpers.hpp"

using namespace bogie;

namespace {
// A bogie whose every parameter differs from the default, so that a misplaced symbol shows.
BogieParameters unusual_bogie() {
    BogieParameters p;
    for (const auto& spec : parameter_specs()) {
        double& x = p.*(spec.field);
        x = spec.upper_inclusive ? 0.5 * (x + spec.upper) : 1.37 * x + 0.11;
    }
    return p;
}

bool is_symmetric(const Eigen::MatrixXd& m) { return (m - m.transpose()).norm() <= 1e-12 * m.norm(); }
}  // namespace

TEST_CASE("suspension stiffness and damping are symmetric and positive semi-definite") {
    for (const auto& p : {BogieParameters{}, unusual_bogie()}) {
        for (const auto config : {Configuration::with_oscillators, Configuration::passive}) {
            const SecondOrderModel model = assemble(p, 80.0, config);
            CHECK(is_symmetric(model.mass));
            CHECK(is_symmetric(model.suspension_stiffness));
            CHECK(is_symmetric(model.suspension_damping));
            // Springs store and dampers dissipate energy: no negative eigenvalue (up to round-off).
            const double scale_k = model.suspension_stiffness.norm(), scale_c = model.suspension_damping.norm();
            CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(model.suspension_stiffness).eigenvalues().minCoeff() >= -1e-12 * scale_k);
            CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(model.suspension_damping).eigenvalues().minCoeff() >= -1e-12 * scale_c);
        }
    }
}

TEST_CASE("the suspension matrices match the corrected appendix entry by entry") {
    const BogieParameters p = unusual_bogie();
    const SecondOrderModel m = assemble(p, 50.0, Configuration::with_oscillators);
    const Eigen::MatrixXd& K = m.suspension_stiffness;
    const Eigen::MatrixXd& C = m.suspension_damping;
    const double kpy = p.primary_lateral_stiffness, kpx = p.primary_longitudinal_stiffness;
    const double b = p.semi_wheelbase, l1 = p.primary_lateral_semispacing, l2 = p.yaw_damper_semispacing;
    const double lo = p.oscillator_arm, ko = oscillator_stiffness(p), co = oscillator_damping(p);
    CHECK(K(0, 0) == doctest::Approx(kpy));
    CHECK(K(0, 4) == doctest::Approx(-kpy));
    CHECK(K(0, 5) == doctest::Approx(-b * kpy));
    CHECK(K(2, 5) == doctest::Approx(+b * kpy));
    CHECK(K(1, 5) == doctest::Approx(-l1 * l1 * kpx));
    CHECK(K(1, 4) == 0.0);  // the printed -k_py in the wheelset yaw rows is misplaced
    CHECK(K(4, 4) == doctest::Approx(2 * kpy + p.secondary_lateral_stiffness + 2 * ko));
    CHECK(K(5, 5) == doctest::Approx(l2 * l2 * p.secondary_longitudinal_stiffness + 2 * l1 * l1 * kpx +
                                     2 * b * b * kpy + 2 * lo * lo * ko));
    CHECK(K(5, 6) == doctest::Approx(-lo * ko));
    CHECK(K(5, 7) == doctest::Approx(+lo * ko));
    CHECK(C(5, 5) == doctest::Approx(l2 * l2 * effective_yaw_damping(p) + 2 * lo * lo * co));  // factor 2
    CHECK(C(4, 4) == doctest::Approx(p.secondary_lateral_damping + 2 * co));
}

TEST_CASE("wheel-rail terms follow Wickens' linear model and C_r grows as 1/v") {
    const BogieParameters p;
    const SecondOrderModel slow = assemble(p, 20.0, Configuration::passive);
    const SecondOrderModel fast = assemble(p, 80.0, Configuration::passive);
    CHECK((slow.wheel_rail_damping - 4.0 * fast.wheel_rail_damping).norm() <= 1e-9 * slow.wheel_rail_damping.norm());
    const double l0 = p.contact_semispacing;
    CHECK(fast.wheel_rail_stiffness(0, 1) == doctest::Approx(-2 * p.kalker_lateral));
    CHECK(fast.wheel_rail_stiffness(1, 0) == doctest::Approx(2 * p.kalker_longitudinal * l0 * p.equivalent_conicity / p.wheel_radius));
    CHECK(fast.wheel_rail_damping(1, 1) == doctest::Approx(2 * p.kalker_longitudinal * l0 * l0 / 80.0));
    CHECK(fast.wheel_rail_damping(2, 2) == doctest::Approx(2 * p.kalker_lateral / 80.0));
}

TEST_CASE("the passive bogie is the oscillator model without the oscillator rows") {
    BogieParameters p;
    p.oscillator_frequency = 0.0;  // k_o = c_o = 0: the oscillators decouple
    const SecondOrderModel full = assemble(p, 60.0, Configuration::with_oscillators);
    const SecondOrderModel passive = assemble(p, 60.0, Configuration::passive);
    CHECK(passive.mass.rows() == 6);
    CHECK((full.stiffness().topLeftCorner(6, 6) - passive.stiffness()).norm() == 0.0);
    CHECK((full.damping().topLeftCorner(6, 6) - passive.damping()).norm() == 0.0);
}

TEST_CASE("the oscillator on a near-immovable frame has the frequency and damping of Eq. 11") {
    // The lightest oscillator on the heaviest frame the ranges allow (2e5 times its mass): the
    // frame's motion moves the root by 4.8e-6 of omega (measured); a wrong Eq. 11 (a factor 2 on
    // c_o, or k_o without 2 pi) moves it by more than 0.1.
    BogieParameters p;
    p.oscillator_mass = 0.1;
    p.frame_mass = 2e4;
    p.frame_yaw_inertia = 5e4;
    p.oscillator_frequency = 5.0;
    p.oscillator_damping_ratio = 0.3;
    const double omega = 2 * M_PI * 5.0, xi = 0.3;
    const std::complex<double> expected(-xi * omega, omega * std::sqrt(1 - xi * xi));
    const Eigen::VectorXcd values = eigenvalues(state_space(p, 50.0, Configuration::with_oscillators).A);
    CHECK(std::abs(bogie_test::nearest(values, expected) - expected) <= 1e-5 * omega);
}

TEST_CASE("reordering and closed loop: Eq. 10 in x_N has the spectrum of the loop in x") {
    const BogieParameters p;
    const StateSpace ss = state_space(p, 350.0 / 3.6, Configuration::with_oscillators);
    const Eigen::MatrixXd T = reorder_matrix();
    CHECK((T * T.transpose() - Eigen::MatrixXd::Identity(16, 16)).norm() == 0.0);
    const Eigen::Vector4d gains(1858.0, 40630.0, -900.0, 25000.0);
    const Eigen::MatrixXd original = closed_loop(ss, p, gains);
    const Eigen::MatrixXd reordered = closed_loop_reordered(ss, p, gains);
    CHECK((T * original * T.transpose() - reordered).norm() <= 1e-12 * reordered.norm());
    CHECK(bogie_test::spectral_distance(eigenvalues(original), eigenvalues(reordered)) <= 1e-9);
    // B_N has zero rows for the wheelset states (Eq. 7): the actuators act on the frame only.
    CHECK((T * ss.B).bottomRows(8).norm() == 0.0);
}

TEST_CASE("zero gains give the open-loop matrix") {
    const BogieParameters p;
    const StateSpace ss = state_space(p, 300.0 / 3.6, Configuration::with_oscillators);
    CHECK((closed_loop(ss, p, Eigen::Vector4d::Zero()) - ss.A).norm() == 0.0);
}

TEST_CASE("the output matrix picks relative displacement and absolute velocity of the oscillators") {
    BogieParameters p;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(16);
    x(4) = 0.01;   // y_f
    x(5) = 0.002;  // phi_f
    x(6) = 0.03;   // y_o1
    x(7) = -0.01;  // y_o2
    x(14) = 0.4;   // y_o1'
    x(15) = -0.2;  // y_o2'
    const Eigen::VectorXd z = output_matrix_full_state(p) * x;
    CHECK(z(0) == doctest::Approx(0.03 - (0.01 + p.oscillator_arm * 0.002)));
    CHECK(z(1) == doctest::Approx(-0.01 - (0.01 - p.oscillator_arm * 0.002)));
    CHECK(z(2) == doctest::Approx(0.4));
    CHECK(z(3) == doctest::Approx(-0.2));
}

TEST_CASE("bad inputs to the model are rejected") {
    BogieParameters p;
    CHECK_THROWS_AS(assemble(p, 0.0, Configuration::with_oscillators), std::invalid_argument);
    CHECK_THROWS_AS(assemble(p, -3.0, Configuration::passive), std::invalid_argument);
    p.oscillator_mass = 0.0;
    CHECK_THROWS_AS(assemble(p, 30.0, Configuration::with_oscillators), std::invalid_argument);
    const StateSpace passive = state_space(BogieParameters{}, 30.0, Configuration::passive);
    CHECK_THROWS_AS(closed_loop(passive, BogieParameters{}, Eigen::Vector4d::Zero()), std::invalid_argument);
    CHECK_THROWS_AS(gain_matrix(Eigen::Vector4d(1.0, std::nan(""), 0.0, 0.0)), std::invalid_argument);
}
