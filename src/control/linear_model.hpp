#pragma once
// Linear cart-pole models and state-space helpers. Eigen only: no MuJoCo here.
#include <Eigen/Dense>
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace ipbench::control {

/// State order used everywhere: cart position x [m], cart velocity [m/s],
/// pole angle theta from upright [rad] (positive where a positive cart force tips it), angular velocity [rad/s].
enum class StateIndex : int { x = 0, x_dot = 1, theta = 2, theta_dot = 3 };
inline constexpr int kStateSize = 4;
inline constexpr std::array<std::string_view, kStateSize> kStateNames = {"x", "x_dot", "theta", "theta_dot"};

/// Index of a state name ("x", "x_dot", "theta", "theta_dot"), or -1 if unknown.
int state_index(std::string_view name);

/// Physical parameters of the cart-pole (paper Table 2 names in comments).
struct CartPoleParameters {
  double cart_mass_kg = 0.5;          ///< M
  double pole_mass_kg = 0.2;          ///< m
  double pole_inertia_kgm2 = 0.3;     ///< I (paper's i), about the pole's centre of mass
  double pole_com_length_m = 0.3;     ///< l, pivot to the pole's centre of mass
  double cart_damping_Nspm = 0.1;     ///< b, viscous friction of the cart [N s/m]
  double gravity_mps2 = 9.8;          ///< g
};

/// Continuous-time LTI system x' = A x + B u, y = C x + D u.
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
};

/// psi = (M+m)(I+m l^2) - (m l)^2, the corrected denominator of paper eqs. 3-7.
double cartpole_psi(const CartPoleParameters& p);

/// Linearized cart-pole about upright (paper eqs. 3-7 with psi corrected): A 4x4, B 4x1 (force on cart),
/// C = I4, D = 0. The disturbance force enters exactly like u (B_d = B).
StateSpace analytic_cartpole(const CartPoleParameters& p);

/// The plant seen through its sensors: (A, B, C, 0), y = C x with no feedthrough.
StateSpace measured_plant(const StateSpace& plant, const Eigen::MatrixXd& C);

/// Rows of the 4x4 identity picking the named states; throws std::invalid_argument on an unknown name.
Eigen::MatrixXd output_matrix(const std::vector<std::string>& output_names);

}  // namespace ipbench::control
