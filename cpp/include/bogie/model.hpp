// The linear bogie model: Eq. 1-10 of the paper, with the suspension matrices derived from the
// potential and dissipation functions (symmetric by construction; see docs/model.md for where this
// differs from the printed appendix).
#pragma once

#include <Eigen/Dense>

#include "bogie/parameters.hpp"

namespace bogie {

// with_oscillators: 8 DOF [y_w1, phi_w1, y_w2, phi_w2, y_f, phi_f, y_o1, y_o2], 16 states.
// passive: the bogie without the oscillators, 6 DOF [y_w1, phi_w1, y_w2, phi_w2, y_f, phi_f].
enum class Configuration { with_oscillators, passive };

int dof_count(Configuration config);

// M_b y'' + (C_b + C_r) y' + (K_b + K_r) y = E u + w d(t)   (Eq. 1, q = -K_r y - C_r y')
struct SecondOrderModel {
    Eigen::MatrixXd mass;                  // M_b
    Eigen::MatrixXd suspension_stiffness;  // K_b (symmetric)
    Eigen::MatrixXd suspension_damping;    // C_b (symmetric)
    Eigen::MatrixXd wheel_rail_stiffness;  // K_r (not symmetric: creep coupling of y and psi)
    Eigen::MatrixXd wheel_rail_damping;    // C_r (diagonal, grows as 1/v)
    Eigen::MatrixXd control_input;         // E, n x 2: actuator forces on the frame
    Eigen::VectorXd disturbance_input;     // w = [k_py, 0, k_py, 0, 0, ...]

    Eigen::MatrixXd stiffness() const { return suspension_stiffness + wheel_rail_stiffness; }
    Eigen::MatrixXd damping() const { return suspension_damping + wheel_rail_damping; }
};

// x' = A x + B u + F d   (Eq. 2-5); x = [y; y']
struct StateSpace {
    Eigen::MatrixXd A;
    Eigen::MatrixXd B;
    Eigen::VectorXd F;
};

SecondOrderModel assemble(const BogieParameters& p, double speed, Configuration config);
StateSpace state_space(const SecondOrderModel& model);
StateSpace state_space(const BogieParameters& p, double speed, Configuration config);

// T of Eq. 6-7 (16 x 16 permutation): x_N = T x with x_N1 = frame and oscillator states first.
Eigen::MatrixXd reorder_matrix();
// D of Eq. 9 (4 x 8): z = D x_N1 = [y_o1 - (y_f + l_o phi_f), y_o2 - (y_f - l_o phi_f), y_o1', y_o2'].
Eigen::MatrixXd output_matrix(const BogieParameters& p);
// D expressed on the original state x (4 x 16): z = D T_1 x, T_1 the first 8 rows of T.
Eigen::MatrixXd output_matrix_full_state(const BogieParameters& p);
// K_c (2 x 4) from the gain vector [k1, k2, k3, k4]: actuator 1 uses z1 (k1) and z3 (k2),
// actuator 2 uses z2 (k3) and z4 (k4). u = -K_c z.
Eigen::MatrixXd gain_matrix(const Eigen::Vector4d& gains);
// Gains beyond 1e9 (10^4 times the paper's search box) make closed loops whose fastest mode no
// integrator step and no eigen-solver tolerance was chosen for.
inline constexpr double kMaxGain = 1e9;
void validate_gains(const Eigen::Ref<const Eigen::VectorXd>& gains);

// A_cl in the original state order: A - B K_c D T_1. Same spectrum as Eq. 10's T A_cl T^T.
Eigen::MatrixXd closed_loop(const StateSpace& ss, const BogieParameters& p, const Eigen::Vector4d& gains);
// Eq. 10 exactly: A_N - B_N [K_c D, 0] in the reordered coordinates x_N.
Eigen::MatrixXd closed_loop_reordered(const StateSpace& ss, const BogieParameters& p, const Eigen::Vector4d& gains);

}  // namespace bogie
