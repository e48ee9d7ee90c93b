#pragma once
// The MuJoCo cart-pole plant: an immutable model (CartPoleModel) and a preallocated workspace
// (CartPoleData), as MuJoCo splits mjModel and mjData. Nothing in CartPoleData's per-step path allocates.
#include <mujoco/mujoco.h>

#include <array>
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

/// How to load and adjust a cart-pole MJCF.
struct PlantOptions {
  std::string model_path;                 ///< MJCF file; empty means the built-in models/cartpole.xml
  std::string slide_joint = "cart_slide"; ///< name of the cart's slide joint
  std::string hinge_joint = "pole_hinge"; ///< name of the pole's hinge joint
  int hinge_sign = 1;                     ///< theta = hinge_sign * qpos[hinge]; +1 or -1
  /// Parameter overrides written straight into the loaded mjModel (body_mass, body_inertia, body_ipos,
  /// dof_damping, opt.gravity). Unset fields keep the MJCF's values.
  std::optional<double> cart_mass_kg, pole_mass_kg, pole_inertia_kgm2, pole_com_length_m,
      cart_damping_Nspm, gravity_mps2;
  std::optional<double> timestep_s;       ///< physics step; unset keeps the MJCF's <option timestep>
  std::optional<std::string> integrator;  ///< "Euler" or "RK4"; unset keeps the MJCF's
};

/// Immutable cart-pole model: owns the mjModel with overrides applied. Move-only.
class CartPoleModel {
 public:
  /// Loads the MJCF, finds the joints, applies overrides. Throws PlantError: "FILE: what was wrong".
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
  /// Travel limits of the slide joint [m]; (-inf, inf) if the joint is not limited.
  double rail_min_m() const { return rail_min_m_; }
  double rail_max_m() const { return rail_max_m_; }

  /// Effective physical parameters read back from the mjModel: M = cart body mass, m = pole body mass,
  /// I = pole inertia about the hinge axis through its centre of mass, l = distance hinge to pole CoM,
  /// b = slide dof damping, g = |gravity|. Exact for the built-in model; for other MJCFs an approximation.
  control::CartPoleParameters parameters() const;

  /// Numeric linearization about the upright equilibrium (all qpos, qvel zero): the one-step transition of a
  /// scratch copy (RK4, small step) by centred differences of mj_step (what mjd_transitionFD computes; its
  /// MuJoCo 2.2.2 version is wrong under RK4), converted to continuous time by the matrix logarithm; B from
  /// the response of qacc to a generalized force on the slide dof. State order
  /// x, x_dot, theta, theta_dot with the hinge sign applied; C = I4, D = 0.
  control::StateSpace linearize() const;

 private:
  CartPoleModel() = default;
  mjModel* model_ = nullptr;
  std::string path_;
  int slide_qpos_ = -1, slide_dof_ = -1, hinge_qpos_ = -1, hinge_dof_ = -1, hinge_sign_ = 1;
  double rail_min_m_ = 0, rail_max_m_ = 0;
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
  void reset(const std::array<double, 4>& state);
  /// Sets the total horizontal force on the cart [N] (control + disturbance), held until changed.
  /// Written to qfrc_applied of the slide dof, which MuJoCo never clears.
  void set_cart_force(double force_N);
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
