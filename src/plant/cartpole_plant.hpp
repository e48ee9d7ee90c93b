#pragma once
// The MuJoCo cart-pole plant: an immutable model (CartPoleModel) and a preallocated workspace
// (CartPoleData), as MuJoCo splits mjModel and mjData. Nothing in CartPoleData's per-step path allocates.
#include <mujoco/mujoco.h>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "control/linear_model.hpp"

namespace ipbench::plant {

/// Thrown at load time with a one-line message naming the model file and what was wrong.
class PlantError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Named parameter presets of the built-in model: "paper" (Table 2 as printed, I = 0.3 kg m^2)
/// and "ctms" (I = 0.006 kg m^2, the CTMS example). Throws PlantError on another name.
control::CartPoleParameters preset_parameters(const std::string& preset);

/// Path of the built-in MJCF (models/cartpole.xml in the source tree).
std::string builtin_model_path();
/// Path of the Quanser IP02 MJCF of preset "ip02" (models/quanser_ip02.xml).
std::string ip02_model_path();

/// How to load and adjust a cart-pole MJCF.
struct PlantOptions {
  std::string model_path;                 ///< MJCF file; empty means the built-in models/cartpole.xml
  std::string slide_joint = "cart_slide"; ///< name of the cart's slide joint
  std::string hinge_joint = "pole_hinge"; ///< name of the pole's hinge joint
  int hinge_sign = 1;                     ///< theta = hinge_sign * (qpos[hinge] - upright qpos); +1 or -1
  /// MJCF actuator that u goes through; unset: u is written to qfrc_applied of the slide dof.
  std::optional<std::string> actuator;
  /// What u is: "force", a force on the cart [N] (through `actuator` when set: ctrl = u / (gear gain), a force
  /// motor); or "actuator", the actuator's own ctrl in its unit (a DC motor's volts: the force is then
  /// gear (gain ctrl + bias), back-EMF included, and the linearization is per unit of that ctrl).
  std::string input = "force";
  /// Parameter overrides written straight into the loaded mjModel (body_mass, body_inertia, body_ipos,
  /// dof_damping, opt.gravity). Unset fields keep the MJCF's values.
  std::optional<double> cart_mass_kg, pole_mass_kg, pole_inertia_kgm2, pole_com_length_m,
      cart_damping_Nspm, gravity_mps2;
  /// Dry (Coulomb) friction, MuJoCo's dof_frictionloss: on the slide [N] and on the hinge [N m]; and the hinge's
  /// viscous damping dof_damping [N m s/rad]. Unset keeps the MJCF's.
  std::optional<double> cart_friction_N, hinge_friction_Nm, hinge_damping_Nmsprad;
  /// Factors on the DC motor behind `actuator` (a general actuator with gaintype fixed and biastype affine, whose
  /// gain is Kg Kt / (Rm r) and velocity bias biasprm[2] = -Kg^2 Kt Km / (Rm r^2)): on the armature resistance Rm
  /// (gain and bias / f) and on the motor constant Kt = Km (gain x c, bias x c^2). 1 leaves the MJCF's values; any
  /// other value needs such an actuator.
  double motor_resistance_factor = 1.0, motor_constant_factor = 1.0;
  std::optional<double> timestep_s;       ///< physics step; unset keeps the MJCF's <option timestep>
  std::optional<std::string> integrator;  ///< "Euler" or "RK4"; unset keeps the MJCF's
};

/// Immutable cart-pole model: owns the mjModel with overrides applied. Move-only.
class CartPoleModel {
 public:
  /// Loads the MJCF, finds the joints (and the actuator, if asked), applies overrides, finds the upright
  /// equilibrium. Throws PlantError: "FILE: what was wrong".
  static CartPoleModel load(const PlantOptions& options);
  ~CartPoleModel();
  CartPoleModel(CartPoleModel&&) noexcept;
  CartPoleModel& operator=(CartPoleModel&&) noexcept;
  CartPoleModel(const CartPoleModel&) = delete;
  CartPoleModel& operator=(const CartPoleModel&) = delete;

  const mjModel* mj() const { return model_; }
  const std::string& path() const { return path_; }
  int slide_qpos() const { return slide_qpos_; }
  int slide_dof() const { return slide_dof_; }
  int hinge_qpos() const { return hinge_qpos_; }
  int hinge_dof() const { return hinge_dof_; }
  int hinge_sign() const { return hinge_sign_; }
  double timestep_s() const { return model_->opt.timestep; }
  /// Hinge qpos [rad] that puts the pole's centre of mass straight above the hinge (theta = 0 there); exactly 0 when
  /// it already stands there at qpos = 0.
  double upright_hinge_qpos_rad() const { return upright_hinge_qpos_rad_; }
  /// Actuator that u goes through (mjModel id), or -1: u goes to qfrc_applied of the slide dof.
  int actuator_id() const { return actuator_id_; }
  /// ctrl per unit of u for the actuator: 1 / (gear gain) [1/N] for input "force", 1 for input "actuator"; 0
  /// without an actuator.
  double actuator_ctrl_per_u() const { return actuator_ctrl_per_u_; }
  /// Largest |u| the actuator takes, in u's unit: for input "force" its ctrlrange and forcerange as a force [N],
  /// for input "actuator" its ctrlrange (a motor's voltage limit [V]); inf without limits or actuator.
  double actuator_u_max() const { return actuator_u_max_; }
  /// True when u is the actuator's ctrl (PlantOptions::input "actuator"), false when u is a force [N].
  bool u_is_actuator_ctrl() const { return u_is_ctrl_; }
  /// Travel limits of the slide joint [m]; (-inf, inf) if the joint is not limited.
  double rail_min_m() const { return rail_min_m_; }
  double rail_max_m() const { return rail_max_m_; }

  /// Effective physical parameters read back from the mjModel: M = cart body mass, m = pole body mass,
  /// I = pole inertia about the hinge axis through its centre of mass, l = distance hinge to pole CoM,
  /// b = slide dof damping, g = |gravity|. Exact for the built-in model; for other MJCFs an approximation.
  control::CartPoleParameters parameters() const;

  /// Numeric linearization about the upright equilibrium (x = 0, hinge qpos = upright_hinge_qpos_rad(), qvel zero):
  /// the one-step transition of a
  /// scratch copy (RK4, small step) by centred differences of mj_step (what mjd_transitionFD computes; its
  /// MuJoCo 2.2.2 version is wrong under RK4), converted to continuous time by the matrix logarithm; B from
  /// the response of qacc to u (the actuator's ctrl when there is one, else a generalized force on the slide dof),
  /// per unit of u (newton, or the actuator's ctrl unit). State order
  /// x, x_dot, theta, theta_dot with the hinge sign applied; C = I4, D = 0.
  control::StateSpace linearize() const;

 private:
  CartPoleModel() = default;
  mjModel* model_ = nullptr;
  std::string path_;
  int slide_qpos_ = -1, slide_dof_ = -1, hinge_qpos_ = -1, hinge_dof_ = -1, hinge_sign_ = 1;
  double rail_min_m_ = 0, rail_max_m_ = 0;
  double upright_hinge_qpos_rad_ = 0;
  int actuator_id_ = -1;
  double actuator_ctrl_per_u_ = 0, actuator_u_max_ = std::numeric_limits<double>::infinity();
  bool u_is_ctrl_ = false;
};

/// Per-run workspace: owns one mjData for a CartPoleModel (which must outlive it). Move-only.
class CartPoleData {
 public:
  explicit CartPoleData(const CartPoleModel& model);
  ~CartPoleData();
  CartPoleData(CartPoleData&&) noexcept;
  CartPoleData(const CartPoleData&) = delete;
  CartPoleData& operator=(const CartPoleData&) = delete;

  /// Resets time to 0 and sets the state (x, x_dot, theta, theta_dot in our convention), then mj_forward.
  /// ctrl is cleared, and the hinge is set to upright_hinge_qpos_rad() + hinge_sign theta.
  void reset(const std::array<double, 4>& state);
  /// Sets the total horizontal force on the cart [N] (control + disturbance), held until changed.
  /// Written to qfrc_applied of the slide dof, which MuJoCo never clears.
  void set_cart_force(double force_N);
  /// Sets the control u (in u's unit: N, or the actuator's ctrl unit) and the disturbance [N], held until changed.
  /// u goes through the model's actuator when it has one (ctrl = u * actuator_ctrl_per_u(); MuJoCo clamps ctrl to
  /// ctrlrange), else it is added to the disturbance; the disturbance always goes to qfrc_applied of the slide dof.
  void set_forces(double u, double disturbance_N);
  /// Applies an ideal impulse on the cart [N s] now: qvel += M^{-1} e_slide * impulse (mj_solveM), then mj_forward.
  void apply_cart_impulse(double impulse_Ns);
  /// One physics step (mj_step). Returns false if MuJoCo reported a warning that invalidates the state
  /// (bad qacc, NaN) or the state is no longer finite.
  bool step();
  /// Current state in our convention.
  std::array<double, 4> state() const;
  double time_s() const;
  mjData* mj() { return data_; }
  const mjData* mj() const { return data_; }

 private:
  const CartPoleModel* model_;
  mjData* data_ = nullptr;
  // Right-hand side and solution of the impulse solve M dv = e_slide J (the plant has exactly nv = 2).
  std::array<mjtNum, 2> impulse_rhs_{}, impulse_dv_{};
};

}  // namespace ipbench::plant
