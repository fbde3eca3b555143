#include "bogie/model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bogie/checks.hpp"

namespace bogie {
namespace {

// DOF indices of the 8-DOF model.
enum Dof { YW1 = 0, PW1, YW2, PW2, YF, PF, YO1, YO2, kDofs };

// Adds the symmetric stiffness (or damping) of a linear element 1/2 k (g . y)^2, g its geometry
// vector: the matrix contribution is k g g^T. Deriving every suspension element this way keeps K_b
// and C_b symmetric, which the printed appendix is not (see docs/model.md).
void add_element(Eigen::MatrixXd& matrix, double k, const Eigen::VectorXd& g) {
    matrix.noalias() += k * g * g.transpose();
}

Eigen::VectorXd relative(std::initializer_list<std::pair<int, double>> terms) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(kDofs);
    for (const auto& [index, weight] : terms) g(index) += weight;
    return g;
}

}  // namespace

int dof_count(Configuration config) { return config == Configuration::passive ? 6 : kDofs; }

SecondOrderModel assemble(const BogieParameters& p, double speed, Configuration config) {
    validate(p);
    validate_speed(speed);
    const bool oscillators = config == Configuration::with_oscillators;
    const double b = p.semi_wheelbase, l1 = p.primary_lateral_semispacing;
    const double l2 = p.yaw_damper_semispacing, lo = p.oscillator_arm;
    const double kpx = p.primary_longitudinal_stiffness, kpy = p.primary_lateral_stiffness;
    const double ko = oscillators ? oscillator_stiffness(p) : 0.0;
    const double co = oscillators ? oscillator_damping(p) : 0.0;

    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(kDofs, kDofs);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(kDofs, kDofs);
    // Primary lateral springs between each wheelset and the frame point above it (x = +b, -b).
    add_element(K, kpy, relative({{YW1, 1}, {YF, -1}, {PF, -b}}));
    add_element(K, kpy, relative({{YW2, 1}, {YF, -1}, {PF, +b}}));
    // Primary longitudinal springs: yaw of each wheelset relative to the frame, arm l_1.
    add_element(K, l1 * l1 * kpx, relative({{PW1, 1}, {PF, -1}}));
    add_element(K, l1 * l1 * kpx, relative({{PW2, 1}, {PF, -1}}));
    // Secondary suspension to the (fixed) car body.
    add_element(K, p.secondary_lateral_stiffness, relative({{YF, 1}}));
    add_element(K, l2 * l2 * p.secondary_longitudinal_stiffness, relative({{PF, 1}}));
    add_element(C, p.secondary_lateral_damping, relative({{YF, 1}}));
    add_element(C, l2 * l2 * effective_yaw_damping(p), relative({{PF, 1}}));
    // Oscillators relative to their mounts on the frame (x = +l_o, -l_o), Eq. 11.
    const Eigen::VectorXd osc1 = relative({{YO1, 1}, {YF, -1}, {PF, -lo}});
    const Eigen::VectorXd osc2 = relative({{YO2, 1}, {YF, -1}, {PF, +lo}});
    add_element(K, ko, osc1);
    add_element(K, ko, osc2);
    add_element(C, co, osc1);
    add_element(C, co, osc2);

    // Wickens' linear wheel-rail forces per wheelset: lateral -2 f22 (y'/v - psi),
    // yaw -2 f11 l0 (l0 psi'/v + lambda_e y / r0). The appendix prints l0 as "l_o": it is the half
    // contact distance, not the oscillator arm.
    const double f11 = p.kalker_longitudinal, f22 = p.kalker_lateral, l0 = p.contact_semispacing;
    Eigen::MatrixXd Kr = Eigen::MatrixXd::Zero(kDofs, kDofs);
    Eigen::MatrixXd Cr = Eigen::MatrixXd::Zero(kDofs, kDofs);
    for (const int y : {YW1, YW2}) {
        const int psi = y + 1;
        Kr(y, y) = p.gravitational_lateral_stiffness;
        Kr(y, psi) = -2.0 * f22;
        Kr(psi, y) = 2.0 * f11 * l0 * p.equivalent_conicity / p.wheel_radius;
        Kr(psi, psi) = p.gravitational_yaw_stiffness;
        Cr(y, y) = 2.0 * f22 / speed;
        Cr(psi, psi) = 2.0 * f11 * l0 * l0 / speed;
    }

    Eigen::VectorXd m(kDofs);
    m << p.wheelset_mass, p.wheelset_yaw_inertia, p.wheelset_mass, p.wheelset_yaw_inertia, p.frame_mass,
        p.frame_yaw_inertia, p.oscillator_mass, p.oscillator_mass;

    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(kDofs, 2);
    E(YF, 0) = 1.0;
    E(PF, 0) = p.actuator_arm;
    E(YF, 1) = 1.0;
    E(PF, 1) = -p.actuator_arm;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kDofs);
    w(YW1) = kpy;
    w(YW2) = kpy;

    // The passive bogie is the same model with the oscillator rows and columns removed (their
    // coupling is already zero above).
    const int n = dof_count(config);
    SecondOrderModel model;
    model.mass = m.head(n).asDiagonal();
    model.suspension_stiffness = K.topLeftCorner(n, n);
    model.suspension_damping = C.topLeftCorner(n, n);
    model.wheel_rail_stiffness = Kr.topLeftCorner(n, n);
    model.wheel_rail_damping = Cr.topLeftCorner(n, n);
    model.control_input = E.topRows(n);
    model.disturbance_input = w.head(n);
    return model;
}

StateSpace state_space(const SecondOrderModel& model) {
    const Eigen::Index n = model.mass.rows();
    // M_b is diagonal and positive (validated), so M^-1 is exact and cheap.
    const Eigen::VectorXd inv_m = model.mass.diagonal().cwiseInverse();
    StateSpace ss;
    ss.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    ss.A.topRightCorner(n, n).setIdentity();
    ss.A.bottomLeftCorner(n, n) = -(inv_m.asDiagonal() * model.stiffness());
    ss.A.bottomRightCorner(n, n) = -(inv_m.asDiagonal() * model.damping());
    ss.B = Eigen::MatrixXd::Zero(2 * n, model.control_input.cols());
    ss.B.bottomRows(n) = inv_m.asDiagonal() * model.control_input;
    ss.F = Eigen::VectorXd::Zero(2 * n);
    ss.F.tail(n) = inv_m.cwiseProduct(model.disturbance_input);
    return ss;
}

StateSpace state_space(const BogieParameters& p, double speed, Configuration config) {
    return state_space(assemble(p, speed, config));
}

Eigen::MatrixXd reorder_matrix() {
    // x_N1 = [y_f, phi_f, y_o1, y_o2, and their rates], x_N2 = [wheelset states and their rates].
    constexpr int order[16] = {4, 5, 6, 7, 12, 13, 14, 15, 0, 1, 2, 3, 8, 9, 10, 11};
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(16, 16);
    for (int row = 0; row < 16; ++row) T(row, order[row]) = 1.0;
    return T;
}

Eigen::MatrixXd output_matrix(const BogieParameters& p) {
    const double lo = p.oscillator_arm;
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(4, 8);
    D.row(0) << -1, -lo, 1, 0, 0, 0, 0, 0;
    D.row(1) << -1, +lo, 0, 1, 0, 0, 0, 0;
    D(2, 6) = 1.0;
    D(3, 7) = 1.0;
    return D;
}

Eigen::MatrixXd output_matrix_full_state(const BogieParameters& p) {
    return output_matrix(p) * reorder_matrix().topRows(8);
}

void validate_gains(const Eigen::Ref<const Eigen::VectorXd>& gains) {
    if (gains.size() != 4) {
        std::ostringstream msg;
        msg << "gains must have 4 entries [k1, k2, k3, k4], got " << gains.size();
        throw std::invalid_argument(msg.str());
    }
    const Range allowed = closed(-kMaxGain, kMaxGain);
    for (Eigen::Index i = 0; i < 4; ++i)  // k1, k3 act on displacements, k2, k4 on rates
        if (!allowed.contains(gains(i)))
            out_of_range("gains[" + std::to_string(i) + "]", gains(i), describe_range(allowed), i % 2 == 0 ? "N/m" : "N s/m");
}


Eigen::MatrixXd gain_matrix(const Eigen::Vector4d& gains) {
    validate_gains(gains);
    Eigen::MatrixXd Kc = Eigen::MatrixXd::Zero(2, 4);
    Kc(0, 0) = gains(0);
    Kc(0, 2) = gains(1);
    Kc(1, 1) = gains(2);
    Kc(1, 3) = gains(3);
    return Kc;
}

namespace {
void require_oscillator_model(const StateSpace& ss) {
    if (ss.A.rows() != 16)
        throw std::invalid_argument(
            "configuration = passive has no oscillators to feed back: the closed loop needs "
            "configuration = with_oscillators (16 states)");
}
}  // namespace

Eigen::MatrixXd closed_loop(const StateSpace& ss, const BogieParameters& p, const Eigen::Vector4d& gains) {
    require_oscillator_model(ss);
    return ss.A - ss.B * gain_matrix(gains) * output_matrix_full_state(p);
}

Eigen::MatrixXd closed_loop_reordered(const StateSpace& ss, const BogieParameters& p,
                                      const Eigen::Vector4d& gains) {
    require_oscillator_model(ss);
    const Eigen::MatrixXd T = reorder_matrix();
    const Eigen::MatrixXd AN = T * ss.A * T.transpose();
    const Eigen::MatrixXd BN = T * ss.B;
    Eigen::MatrixXd feedback = Eigen::MatrixXd::Zero(2, 16);
    feedback.leftCols(8) = gain_matrix(gains) * output_matrix(p);
    return AN - BN * feedback;
}

}  // namespace bogie
