#include "plant/cartpole_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "control/lti.hpp"

namespace ipbench::plant {

namespace {

// Scratch step of the linearization. RK4 over h reproduces e^{A h} up to (|lambda| h)^5 / 120 per step, so
// log(Ad)/h misses A by about |lambda|^5 h^4 / 120; the finite-difference round-off in Ad is divided by h when
// taking the log, so h must not be tiny either. Measured against the analytic model (largest relative error
// over the entries, eps = 1e-6): paper 9e-11 / 2e-12 / 3e-10 and ctms 2e-11 / 9e-12 / 8e-8 at
// h = 1e-4 / 1e-3 / 1e-2 s. 1e-3 s is at the bottom of both curves.
constexpr double kLinearizeStep = 1e-3;
constexpr double kTransitionEps = 1e-6;  // state perturbation of the centred differences
constexpr double kForceEps = 1e-2;       // [N]; qacc is affine in qfrc_applied, so the value hardly matters

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

using Vec3 = std::array<double, 3>;
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 vec3(const mjtNum* p) { return {p[0], p[1], p[2]}; }
std::string fmt_vec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

// MuJoCo's error text spans several lines ("XML Error: ...\n\nElement 'geom', line 34"): join them with "; ".
std::string one_line(const char* text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    const auto e = line.find_last_not_of(" \t\r");
    if (!out.empty()) out += "; ";
    out += line.substr(b, e - b + 1);
  }
  return out.empty() ? std::string("unknown error") : out;
}

std::string joint_list(const mjModel* m) {
  std::string s;
  for (int j = 0; j < m->njnt; ++j) {
    if (!s.empty()) s += ", ";
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    s += (name && *name) ? std::string(name) : "#" + std::to_string(j) + " (unnamed)";
  }
  return s.empty() ? std::string("none") : s;
}

std::string actuator_list(const mjModel* m) {
  std::string s;
  for (int a = 0; a < m->nu; ++a) {
    if (!s.empty()) s += ", ";
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
    s += (name && *name) ? std::string(name) : "#" + std::to_string(a) + " (unnamed)";
  }
  return s.empty() ? std::string("none") : s;
}

const char* joint_type_name(int type) {
  switch (type) {
    case mjJNT_FREE: return "free";
    case mjJNT_BALL: return "ball";
    case mjJNT_SLIDE: return "slide";
    case mjJNT_HINGE: return "hinge";
    default: return "unknown";
  }
}

// Principal axes of a body's inertia, expressed in the body frame: axis k is column k of R(body_iquat).
std::array<Vec3, 3> principal_axes(const mjModel* m, int body) {
  mjtNum R[9];
  mju_quat2Mat(R, m->body_iquat + 4 * body);
  return {Vec3{R[0], R[3], R[6]}, Vec3{R[1], R[4], R[7]}, Vec3{R[2], R[5], R[8]}};
}

// Hinge axis (unit, body frame) and the arm from the hinge line to the pole's centre of mass (body frame):
// the component of body_ipos - jnt_pos perpendicular to the axis.
struct PoleGeometry {
  Vec3 axis, anchor, arm;
  double along = 0;  // component of body_ipos - jnt_pos along the axis
};
PoleGeometry pole_geometry(const mjModel* m, int hinge_joint) {
  const int body = m->jnt_bodyid[hinge_joint];
  PoleGeometry g;
  g.axis = vec3(m->jnt_axis + 3 * hinge_joint);
  const double n = norm(g.axis);
  for (double& c : g.axis) c /= n;
  g.anchor = vec3(m->jnt_pos + 3 * hinge_joint);
  const Vec3 ipos = vec3(m->body_ipos + 3 * body);
  const Vec3 r{ipos[0] - g.anchor[0], ipos[1] - g.anchor[1], ipos[2] - g.anchor[2]};
  g.along = dot(r, g.axis);
  for (int i = 0; i < 3; ++i) g.arm[i] = r[i] - g.along * g.axis[i];
  return g;
}

bool all_finite(const mjtNum* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

control::CartPoleParameters preset_parameters(const std::string& preset) {
  // The single source of the preset values; models/cartpole.xml carries "paper" (a test checks it).
  control::CartPoleParameters p;
  p.cart_mass_kg = 0.5;
  p.pole_mass_kg = 0.2;
  p.pole_com_length_m = 0.3;
  p.cart_damping_Nspm = 0.1;
  p.gravity_mps2 = 9.8;
  if (preset == "paper") {
    p.pole_inertia_kgm2 = 0.3;  // Table 2 as printed
  } else if (preset == "ctms") {
    p.pole_inertia_kgm2 = 0.006;  // uniform 0.6 m rod of 0.2 kg about its centre (CTMS example)
  } else if (preset == "ip02") {
    // Quanser IP02 cart and long pendulum, as models/quanser_ip02.xml carries them (docs/plants.md cites each).
    p.cart_mass_kg = 0.57;
    p.pole_mass_kg = 0.230;
    p.pole_com_length_m = 0.3302;
    p.pole_inertia_kgm2 = 0.230 * 0.6413 * 0.6413 / 12.0;  // uniform rod of length 0.6413 m about its centre
    p.cart_damping_Nspm = 4.3;
    p.gravity_mps2 = 9.81;
  } else {
    throw PlantError("unknown plant preset '" + preset + "'; valid presets: paper, ctms, ip02");
  }
  return p;
}

std::string builtin_model_path() { return std::string(IPBENCH_MODELS_DIR) + "/cartpole.xml"; }

std::string ip02_model_path() { return std::string(IPBENCH_MODELS_DIR) + "/quanser_ip02.xml"; }

CartPoleModel::~CartPoleModel() {
  if (model_) mj_deleteModel(model_);
}

CartPoleModel::CartPoleModel(CartPoleModel&& o) noexcept
    : model_(std::exchange(o.model_, nullptr)),
      path_(std::move(o.path_)),
      slide_qpos_(o.slide_qpos_),
      slide_dof_(o.slide_dof_),
      hinge_qpos_(o.hinge_qpos_),
      hinge_dof_(o.hinge_dof_),
      hinge_sign_(o.hinge_sign_),
      rail_min_m_(o.rail_min_m_),
      rail_max_m_(o.rail_max_m_),
      upright_hinge_qpos_rad_(o.upright_hinge_qpos_rad_),
      actuator_id_(o.actuator_id_),
      actuator_ctrl_per_u_(o.actuator_ctrl_per_u_),
      actuator_u_max_(o.actuator_u_max_),
      u_is_ctrl_(o.u_is_ctrl_) {}

CartPoleModel& CartPoleModel::operator=(CartPoleModel&& o) noexcept {
  if (this != &o) {
    if (model_) mj_deleteModel(model_);
    model_ = std::exchange(o.model_, nullptr);
    path_ = std::move(o.path_);
    slide_qpos_ = o.slide_qpos_;
    slide_dof_ = o.slide_dof_;
    hinge_qpos_ = o.hinge_qpos_;
    hinge_dof_ = o.hinge_dof_;
    hinge_sign_ = o.hinge_sign_;
    rail_min_m_ = o.rail_min_m_;
    rail_max_m_ = o.rail_max_m_;
    upright_hinge_qpos_rad_ = o.upright_hinge_qpos_rad_;
    actuator_id_ = o.actuator_id_;
    actuator_ctrl_per_u_ = o.actuator_ctrl_per_u_;
    actuator_u_max_ = o.actuator_u_max_;
    u_is_ctrl_ = o.u_is_ctrl_;
  }
  return *this;
}

CartPoleModel CartPoleModel::load(const PlantOptions& options) {
  const std::string path = options.model_path.empty() ? builtin_model_path() : options.model_path;
  auto error = [&path](const std::string& what) { return PlantError(path + ": " + what); };

  // Options first: they need no file.
  if (options.hinge_sign != 1 && options.hinge_sign != -1)
    throw error("hinge_sign must be +1 or -1, got " + std::to_string(options.hinge_sign));
  auto check = [&](const std::optional<double>& v, const char* name, bool zero_ok) {
    if (!v) return;
    if (!std::isfinite(*v) || *v < 0.0 || (!zero_ok && *v == 0.0)) {
      std::ostringstream s;
      s << "override " << name << " = " << *v << " must be finite and " << (zero_ok ? ">= 0" : "> 0");
      throw error(s.str());
    }
  };
  check(options.cart_mass_kg, "cart_mass_kg", false);
  check(options.pole_mass_kg, "pole_mass_kg", false);
  check(options.pole_inertia_kgm2, "pole_inertia_kgm2", false);
  check(options.pole_com_length_m, "pole_com_length_m", false);
  check(options.cart_damping_Nspm, "cart_damping_Nspm", true);
  check(options.gravity_mps2, "gravity_mps2", true);
  check(options.cart_friction_N, "cart_friction_N", true);
  check(options.hinge_friction_Nm, "hinge_friction_Nm", true);
  check(options.hinge_damping_Nmsprad, "hinge_damping_Nmsprad", true);
  check(options.timestep_s, "timestep_s", false);
  check(options.motor_resistance_factor, "motor_resistance_factor", false);
  check(options.motor_constant_factor, "motor_constant_factor", false);
  std::optional<int> integrator;
  if (options.integrator) {
    if (*options.integrator == "Euler")
      integrator = mjINT_EULER;
    else if (*options.integrator == "RK4")
      integrator = mjINT_RK4;
    else
      throw error("integrator '" + *options.integrator + "' is not one of Euler, RK4");
  }

  char err[1024] = "";
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!raw) throw error("mujoco: " + one_line(err));
  CartPoleModel model;  // owns raw from here on, also when we throw below
  model.model_ = raw;
  model.path_ = path;
  model.hinge_sign_ = options.hinge_sign;
  mjModel* m = raw;

  auto find_joint = [&](const std::string& name, int type, const char* what) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0)
      throw error(std::string("no ") + what + " joint named '" + name + "' (joints in the model: " + joint_list(m) +
                  ")");
    if (m->jnt_type[j] != type)
      throw error("joint '" + name + "' is a " + joint_type_name(m->jnt_type[j]) + " joint, expected a " +
                  joint_type_name(type) + " joint");
    return j;
  };
  const int slide = find_joint(options.slide_joint, mjJNT_SLIDE, "slide");
  const int hinge = find_joint(options.hinge_joint, mjJNT_HINGE, "hinge");
  if (m->nv != 2)
    throw error("the model has " + std::to_string(m->nv) +
                " degrees of freedom; the plant needs exactly 2, the slide joint '" + options.slide_joint +
                "' and the hinge joint '" + options.hinge_joint + "' (joints in the model: " + joint_list(m) + ")");
  const int cart_body = m->jnt_bodyid[slide], pole_body = m->jnt_bodyid[hinge];
  bool pole_on_cart = false;
  for (int b = m->body_parentid[pole_body]; b > 0; b = m->body_parentid[b])
    if (b == cart_body) pole_on_cart = true;
  if (cart_body == pole_body || !pole_on_cart)
    throw error("the body of hinge joint '" + options.hinge_joint + "' must be a descendant of the body of slide joint '" +
                options.slide_joint + "'");

  model.slide_qpos_ = m->jnt_qposadr[slide];
  model.slide_dof_ = m->jnt_dofadr[slide];
  model.hinge_qpos_ = m->jnt_qposadr[hinge];
  model.hinge_dof_ = m->jnt_dofadr[hinge];

  // Overrides, straight into the mjModel fields the dynamics read.
  if (options.cart_mass_kg) m->body_mass[cart_body] = *options.cart_mass_kg;
  if (options.pole_mass_kg) m->body_mass[pole_body] = *options.pole_mass_kg;
  if (options.pole_com_length_m) {
    const PoleGeometry g = pole_geometry(m, hinge);
    const double arm = norm(g.arm);
    if (!(arm > 0.0))
      throw error("cannot override pole_com_length_m: the centre of mass of body '" +
                  std::string(mj_id2name(m, mjOBJ_BODY, pole_body) ? mj_id2name(m, mjOBJ_BODY, pole_body) : "?") +
                  "' lies on the hinge axis");
    // Scale the arm (perpendicular to the hinge axis) to the new length; keep any offset along the axis.
    const double s = *options.pole_com_length_m / arm;
    for (int i = 0; i < 3; ++i)
      m->body_ipos[3 * pole_body + i] = g.anchor[i] + g.along * g.axis[i] + s * g.arm[i];
  }
  if (options.pole_inertia_kgm2) {
    const PoleGeometry g = pole_geometry(m, hinge);
    const auto axes = principal_axes(m, pole_body);
    const double arm = norm(g.arm);
    int k_hinge = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(dot(axes[k], g.axis)) > 1.0 - 1e-9) k_hinge = k;
    if (k_hinge < 0)
      throw error("cannot override pole_inertia_kgm2: the hinge axis " + fmt_vec(g.axis) +
                  " is not a principal axis of the pole's inertia (principal axes " + fmt_vec(axes[0]) + ", " +
                  fmt_vec(axes[1]) + ", " + fmt_vec(axes[2]) + " in the body frame)");
    // A rod: every principal moment about an axis perpendicular to the pole (its CoM direction) becomes I.
    for (int k = 0; k < 3; ++k) {
      const bool perpendicular = arm > 0.0 && std::abs(dot(axes[k], g.arm)) < 1e-9 * arm;
      if (k == k_hinge || perpendicular) m->body_inertia[3 * pole_body + k] = *options.pole_inertia_kgm2;
    }
    const mjtNum* in = m->body_inertia + 3 * pole_body;
    for (int k = 0; k < 3; ++k)
      if (in[k] > in[(k + 1) % 3] + in[(k + 2) % 3] + 1e-15) {
        std::ostringstream s;
        s << "override pole_inertia_kgm2 = " << *options.pole_inertia_kgm2 << " gives principal moments (" << in[0]
          << ", " << in[1] << ", " << in[2] << "), which violate the triangle inequality A + B >= C";
        throw error(s.str());
      }
  }
  if (options.cart_damping_Nspm) m->dof_damping[model.slide_dof_] = *options.cart_damping_Nspm;
  if (options.cart_friction_N) m->dof_frictionloss[model.slide_dof_] = *options.cart_friction_N;
  if (options.hinge_friction_Nm) m->dof_frictionloss[model.hinge_dof_] = *options.hinge_friction_Nm;
  if (options.hinge_damping_Nmsprad) m->dof_damping[model.hinge_dof_] = *options.hinge_damping_Nmsprad;
  if (options.gravity_mps2) {
    m->opt.gravity[0] = 0;
    m->opt.gravity[1] = 0;
    m->opt.gravity[2] = -*options.gravity_mps2;
  }
  if (options.timestep_s) m->opt.timestep = *options.timestep_s;
  if (integrator) m->opt.integrator = *integrator;
  // The motor's resistance and constant, on top of the MJCF's gain Kg Kt / (Rm r) [N/V] and back-EMF bias
  // -Kg^2 Kt Km / (Rm r^2) [N s/m] (docs/plants.md): Rm x f divides both by f; Kt = Km x c multiplies the gain by c
  // and the bias by c^2. The rotor's inertia (the slide's armature) depends on neither. Written into the mjModel, so
  // the run and the design model (linearize() copies it) see the same motor.
  const bool motor_factors = options.motor_resistance_factor != 1.0 || options.motor_constant_factor != 1.0;
  if (motor_factors) {
    const char* key = options.motor_resistance_factor != 1.0 ? "plant.motor_resistance_factor" : "plant.motor_constant_factor";
    const double value = options.motor_resistance_factor != 1.0 ? options.motor_resistance_factor : options.motor_constant_factor;
    std::ostringstream head;
    head << key << " = " << value << ": ";
    if (!options.actuator)
      throw error(head.str() + "needs plant.actuator, a DC motor (a general actuator with gaintype fixed and biastype "
                  "affine) whose resistance and constant it scales; this plant has none");
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, options.actuator->c_str());
    if (a < 0)
      throw error("plant.actuator: no actuator named '" + *options.actuator + "' (actuators in the model: " +
                  actuator_list(m) + ")");
    if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_AFFINE)
      throw error(head.str() + "needs plant.actuator '" + *options.actuator + "' to be a DC motor, a general actuator "
                  "with gaintype fixed and biastype affine (gain proportional to Kt / Rm, back-EMF bias to Kt Km / Rm), which it is not");
    const double f = options.motor_resistance_factor, c = options.motor_constant_factor;
    m->actuator_gainprm[10 * a] *= c / f;
    m->actuator_biasprm[10 * a + 2] *= c * c / f;
  }

  // Derived constants (subtree masses, invweights, stat) follow the changed fields.
  DataPtr d(mj_makeData(m));
  if (!d) throw error("mujoco: could not allocate mjData");
  mj_setConst(m, d.get());

  if (m->jnt_limited[slide]) {
    model.rail_min_m_ = m->jnt_range[2 * slide];
    model.rail_max_m_ = m->jnt_range[2 * slide + 1];
  } else {
    model.rail_min_m_ = -std::numeric_limits<double>::infinity();
    model.rail_max_m_ = std::numeric_limits<double>::infinity();
  }

  // The upright equilibrium: the hinge angle q0 that puts the pole's centre of mass straight above the hinge, so
  // that "linearize about upright" and theta = hinge_sign * (qpos - q0) mean what they say. Public models draw
  // their poles a hair off vertical (Gymnasium's inverted_pendulum.xml: 1 mm over 0.6 m), rotate the body or give
  // the hinge a ref, so the angle comes from MuJoCo's own kinematics, not from the MJCF's numbers.
  const double gnorm = mju_norm3(m->opt.gravity);
  if (gnorm > 0.0) {
    const Vec3 up{-m->opt.gravity[0] / gnorm, -m->opt.gravity[1] / gnorm, -m->opt.gravity[2] / gnorm};
    const std::string hinge_name = "hinge joint '" + options.hinge_joint + "'";
    // Angle [rad] about the hinge axis from the hinge-to-CoM arm to "up", at hinge qpos q (everything else 0).
    auto tilt_at = [&](double q) {
      mj_resetData(m, d.get());
      mju_zero(d->qpos, m->nq);
      d->qpos[model.hinge_qpos_] = q;
      mj_kinematics(m, d.get());
      mj_comPos(m, d.get());  // subtree_com: the whole pole, welded children included
      const Vec3 axis = vec3(d->xaxis + 3 * hinge);
      Vec3 r;
      for (int i = 0; i < 3; ++i) r[i] = d->subtree_com[3 * pole_body + i] - d->xanchor[3 * hinge + i];
      const double along = dot(r, axis);
      for (int i = 0; i < 3; ++i) r[i] -= along * axis[i];
      const double up_along = dot(up, axis);
      if (std::abs(up_along) > 1.0 - 1e-9)
        throw error("the axis of " + hinge_name + " is vertical: the pole swings in a horizontal plane and has no "
                    "upright equilibrium");
      if (std::abs(up_along) > 1e-6)
        throw error("the axis of " + hinge_name + " " + fmt_vec(axis) + " is not horizontal (perpendicular to gravity, "
                    "up is " + fmt_vec(up) + "): the pole's centre of mass can never be straight above the hinge");
      const double rn = norm(r);
      // Below 1e-9 of the size of the coordinates the arm's direction is round-off.
      if (!(rn > 1e-9 * std::max(1.0, norm(vec3(d->subtree_com + 3 * pole_body)))))
        throw error("the centre of mass of the pole (the subtree of the body of " + hinge_name +
                    ") lies on the hinge axis: gravity exerts no torque, so there is no upright equilibrium to balance");
      const Vec3 c{r[1] * up[2] - r[2] * up[1], r[2] * up[0] - r[0] * up[2], r[0] * up[1] - r[1] * up[0]};
      return std::atan2(dot(axis, c), dot(r, up));  // rotating r by this about the axis points it up
    };
    // A hinge rotates its body by qpos about the (world) joint axis, so q0 = tilt(0); one more evaluation at q0
    // takes out the round-off of the first. Below 1e-12 rad the tilt is round-off of an upright pole: q0 stays
    // exactly 0, so a model that stands upright at qpos = 0 (the built-in one) behaves exactly as before.
    double q0 = 0.0;
    const double tilt0 = tilt_at(0.0);
    if (std::abs(tilt0) > 1e-12) {
      q0 = tilt0;
      q0 += tilt_at(q0);
    }
    if (m->jnt_limited[hinge] && (q0 < m->jnt_range[2 * hinge] || q0 > m->jnt_range[2 * hinge + 1])) {
      std::ostringstream s;
      s << "the pole stands upright at " << hinge_name << " qpos = " << q0 << " rad, outside its range ["
        << m->jnt_range[2 * hinge] << ", " << m->jnt_range[2 * hinge + 1] << "] rad: no upright equilibrium";
      throw error(s.str());
    }
    model.upright_hinge_qpos_rad_ = q0;
  }
  mj_resetData(m, d.get());
  mju_zero(d->qpos, m->nq);
  d->qpos[model.hinge_qpos_] = model.upright_hinge_qpos_rad_;
  mj_forward(m, d.get());

  // The actuator u goes through, if asked. Input "force": a force motor on the slide joint, so that u [N] maps to one
  // ctrl. Input "actuator": any fixed-gain actuator on the slide joint whose bias depends on velocity only (a DC
  // motor's back-EMF), u being its ctrl.
  if (options.input != "force" && options.input != "actuator")
    throw error("plant.input: '" + options.input + "': expected force or actuator");
  if (options.input == "actuator" && !options.actuator)
    throw error("plant.input: actuator needs plant.actuator, the MJCF actuator whose ctrl u is");
  if (options.actuator) {
    const std::string& name = *options.actuator;
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0)
      throw error("plant.actuator: no actuator named '" + name + "' (actuators in the model: " + actuator_list(m) + ")");
    const std::string act = "plant.actuator: actuator '" + name + "'";
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != slide)
      throw error(act + " does not transmit to the slide joint '" + options.slide_joint + "'");
    const double gear = m->actuator_gear[6 * a];
    if (!(gear != 0.0) || !std::isfinite(gear)) throw error(act + " has gear[0] = 0: it moves nothing");
    const bool as_ctrl = options.input == "actuator";
    if (m->actuator_dyntype[a] != mjDYN_NONE)
      throw error(act + " has actuator dynamics (dyntype): not supported yet, the design model has the plant's 4 states");
    if (m->actuator_gaintype[a] != mjGAIN_FIXED || !(m->actuator_gainprm[10 * a] != 0.0))
      throw error(act + " has no fixed gain != 0 (gaintype fixed), so u has no one ctrl");
    if (!as_ctrl && m->actuator_biastype[a] != mjBIAS_NONE)
      throw error(act + " has a bias (a motor's back-EMF?), so u [N] has no one ctrl; with plant.input: actuator u is "
                  "its ctrl (e.g. volts)");
    if (as_ctrl && m->actuator_biastype[a] == mjBIAS_AFFINE &&
        (m->actuator_biasprm[10 * a] != 0.0 || m->actuator_biasprm[10 * a + 1] != 0.0))
      throw error(act + ": its affine bias has a constant or position term (biasprm[0], biasprm[1] != 0), which "
                  "moves the upright equilibrium; only a velocity term (back-EMF, biasprm[2]) is supported");
    if (as_ctrl && m->actuator_biastype[a] != mjBIAS_NONE && m->actuator_biastype[a] != mjBIAS_AFFINE)
      throw error(act + " has a bias other than affine");
    // Force on the slide dof = gear * (gain * ctrl + bias).
    const double newton_per_ctrl = gear * m->actuator_gainprm[10 * a];
    const double u_per_ctrl = as_ctrl ? 1.0 : newton_per_ctrl;
    double u_max = std::numeric_limits<double>::infinity();
    if (m->actuator_ctrllimited[a]) {
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      u_max = std::min(u_max, std::min(-lo, hi) * std::abs(u_per_ctrl));
    }
    if (m->actuator_forcelimited[a] && !as_ctrl) {
      const double lo = m->actuator_forcerange[2 * a], hi = m->actuator_forcerange[2 * a + 1];
      u_max = std::min(u_max, std::min(-lo, hi) * std::abs(gear));
    }
    if (!(u_max > 0.0)) {
      std::ostringstream s;
      s << act << ": its ctrlrange/forcerange leaves no input of both signs (|u| <= " << u_max << ")";
      throw error(s.str());
    }
    model.actuator_id_ = a;
    model.actuator_ctrl_per_u_ = 1.0 / u_per_ctrl;
    model.actuator_u_max_ = u_max;
    model.u_is_ctrl_ = as_ctrl;
  }

  // Sign, at the equilibrium: a positive cart force must make theta_ddot > 0 (the convention of the whole project).
  mjtNum e[2] = {0, 0}, dv[2] = {0, 0};
  e[model.slide_dof_] = 1.0;
  mj_solveM(m, d.get(), dv, e, 1);
  if (!(model.hinge_sign_ * dv[model.hinge_dof_] > 0.0))
    throw error("a positive force on '" + options.slide_joint + "' gives theta_ddot = " +
                std::to_string(model.hinge_sign_ * dv[model.hinge_dof_]) +
                " <= 0 with hinge_sign = " + std::to_string(model.hinge_sign_) +
                "; flip plant.hinge_sign (theta > 0 must be the way a positive cart force tips the pole)");
  return model;
}

control::CartPoleParameters CartPoleModel::parameters() const {
  const mjModel* m = model_;
  const int slide = m->dof_jntid[slide_dof_], hinge = m->dof_jntid[hinge_dof_];
  const int cart_body = m->jnt_bodyid[slide], pole_body = m->jnt_bodyid[hinge];
  const PoleGeometry g = pole_geometry(m, hinge);
  const auto axes = principal_axes(m, pole_body);
  double I = 0;
  for (int k = 0; k < 3; ++k) {
    const double c = dot(axes[k], g.axis);
    I += m->body_inertia[3 * pole_body + k] * c * c;
  }
  control::CartPoleParameters p;
  p.cart_mass_kg = m->body_mass[cart_body];
  p.pole_mass_kg = m->body_mass[pole_body];
  p.pole_inertia_kgm2 = I;
  p.pole_com_length_m = norm(g.arm);
  p.cart_damping_Nspm = m->dof_damping[slide_dof_];
  p.gravity_mps2 = mju_norm3(m->opt.gravity);
  return p;
}

control::StateSpace CartPoleModel::linearize() const {
  ModelPtr m(mj_copyModel(nullptr, model_));
  if (!m) throw PlantError(path_ + ": mujoco: could not copy the model for linearization");
  m->opt.integrator = mjINT_RK4;
  m->opt.timestep = kLinearizeStep;
  // Dry friction is a nonsmooth constraint at rest (MuJoCo's frictionloss): no derivative there, so the design model
  // leaves it out, as a textbook model does.
  for (int i = 0; i < m->nv; ++i) m->dof_frictionloss[i] = 0;
  DataPtr d(mj_makeData(m.get()));
  if (!d) throw PlantError(path_ + ": mujoco: could not allocate mjData for linearization");
  const int nv = m->nv, nq = m->nq;  // 2 and 2: one slide and one hinge joint (checked at load)

  // Discrete tangent transition of one RK4 step by centred differences of mj_step about the upright equilibrium.
  // This is what mjd_transitionFD(m, d, eps, 1, A, ...) is meant to return, but MuJoCo 2.2.2's version gets
  // the velocity columns wrong under RK4 (an O(h^2) error in Ad, so O(h) in A: 1.6e-4 /s in d(theta_ddot)/
  // d(theta_dot) at h = 1e-3, where the true value is 0), so the differences are taken here.
  auto at_equilibrium = [&] {
    mj_resetData(m.get(), d.get());
    mju_zero(d->qpos, nq);
    mju_zero(d->qvel, nv);
    d->qpos[hinge_qpos_] = upright_hinge_qpos_rad_;
  };
  auto run_step = [&](int column, double delta, Eigen::Ref<Eigen::VectorXd> out) {
    at_equilibrium();
    if (column < nv)
      d->qpos[m->jnt_qposadr[m->dof_jntid[column]]] += delta;
    else
      d->qvel[column - nv] += delta;
    mj_step(m.get(), d.get());
    for (int i = 0; i < nv; ++i) {
      out(i) = d->qpos[m->jnt_qposadr[m->dof_jntid[i]]];
      out(nv + i) = d->qvel[i];
    }
    out(hinge_dof_) -= upright_hinge_qpos_rad_;  // deviation from the equilibrium, as the differences need
    if (d->warning[mjWARN_BADQACC].number || d->warning[mjWARN_BADQPOS].number || d->warning[mjWARN_BADQVEL].number)
      throw PlantError(path_ + ": mujoco reported a bad number while linearizing");
  };
  Eigen::MatrixXd Ad(2 * nv, 2 * nv);
  Eigen::VectorXd plus(2 * nv), minus(2 * nv);
  for (int j = 0; j < 2 * nv; ++j) {
    run_step(j, +kTransitionEps, plus);
    run_step(j, -kTransitionEps, minus);
    Ad.col(j) = (plus - minus) / (2 * kTransitionEps);
  }
  const Eigen::MatrixXd Ac = control::continuous_from_discrete(Ad, kLinearizeStep);

  // B: central difference of qacc in u, through the same path as the closed loop (the actuator's ctrl, or a
  // generalized force on the slide dof), so B is per newton of u either way. The step stays inside the
  // actuator's range, where MuJoCo does not clamp ctrl.
  at_equilibrium();
  const double du = std::min(kForceEps, 0.5 * actuator_u_max_);
  auto set_u = [&](double u) {
    if (actuator_id_ >= 0)
      d->ctrl[actuator_id_] = u * actuator_ctrl_per_u_;
    else
      d->qfrc_applied[slide_dof_] = u;
  };
  Eigen::VectorXd Bmj = Eigen::VectorXd::Zero(2 * nv);
  set_u(du);
  mj_forward(m.get(), d.get());
  for (int i = 0; i < nv; ++i) Bmj(nv + i) = d->qacc[i];
  set_u(-du);
  mj_forward(m.get(), d.get());
  for (int i = 0; i < nv; ++i) Bmj(nv + i) = (Bmj(nv + i) - d->qacc[i]) / (2 * du);

  // MuJoCo's tangent state [dq; dv] -> ours [x, x_dot, theta, theta_dot], theta = hinge_sign * q_hinge.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(4, 2 * nv);
  T(0, slide_dof_) = 1.0;
  T(1, nv + slide_dof_) = 1.0;
  T(2, hinge_dof_) = hinge_sign_;
  T(3, nv + hinge_dof_) = hinge_sign_;

  control::StateSpace s;
  s.A = T * Ac * T.transpose();
  s.B = T * Bmj;
  s.C = Eigen::MatrixXd::Identity(4, 4);
  s.D = Eigen::MatrixXd::Zero(4, 1);
  if (!s.A.allFinite() || !s.B.allFinite())
    throw PlantError(path_ + ": linearization produced non-finite matrices");
  if (!(s.B(3, 0) > 0.0))
    throw PlantError(path_ + ": linearization gives theta_ddot per unit cart force = " + std::to_string(s.B(3, 0)) +
                     " <= 0; flip plant.hinge_sign (theta > 0 must be the way a positive cart force tips the pole)");
  return s;
}

CartPoleData::CartPoleData(const CartPoleModel& model) : model_(&model), data_(mj_makeData(model.mj())) {
  if (!data_) throw PlantError(model.path() + ": mujoco: could not allocate mjData");
  reset({0.0, 0.0, 0.0, 0.0});
}

CartPoleData::~CartPoleData() {
  if (data_) mj_deleteData(data_);
}

CartPoleData::CartPoleData(CartPoleData&& o) noexcept
    : model_(o.model_), data_(std::exchange(o.data_, nullptr)), impulse_rhs_(o.impulse_rhs_), impulse_dv_(o.impulse_dv_) {}

void CartPoleData::reset(const std::array<double, 4>& state) {
  const mjModel* m = model_->mj();
  mj_resetData(m, data_);  // time 0; qfrc_applied, xfrc_applied, ctrl, act, warnings cleared; qpos = qpos0
  mju_zero(data_->qpos, m->nq);
  mju_zero(data_->qvel, m->nv);
  data_->qpos[model_->slide_qpos()] = state[0];
  data_->qvel[model_->slide_dof()] = state[1];
  data_->qpos[model_->hinge_qpos()] = model_->upright_hinge_qpos_rad() + model_->hinge_sign() * state[2];
  data_->qvel[model_->hinge_dof()] = model_->hinge_sign() * state[3];
  mj_forward(m, data_);
}

void CartPoleData::set_cart_force(double force_N) { data_->qfrc_applied[model_->slide_dof()] = force_N; }

void CartPoleData::set_forces(double u, double disturbance_N) {
  const int a = model_->actuator_id();
  if (a < 0) {
    data_->qfrc_applied[model_->slide_dof()] = u + disturbance_N;
    return;
  }
  data_->ctrl[a] = u * model_->actuator_ctrl_per_u();
  data_->qfrc_applied[model_->slide_dof()] = disturbance_N;
}

void CartPoleData::apply_cart_impulse(double impulse_Ns) {
  const mjModel* m = model_->mj();
  mj_forward(m, data_);  // factorizes M at the current qpos (after an RK4 step qLD belongs to a stage state)
  impulse_rhs_.fill(0.0);
  impulse_rhs_[model_->slide_dof()] = impulse_Ns;
  mj_solveM(m, data_, impulse_dv_.data(), impulse_rhs_.data(), 1);
  for (int i = 0; i < m->nv; ++i) data_->qvel[i] += impulse_dv_[i];
  mj_forward(m, data_);
}

bool CartPoleData::step() {
  const mjModel* m = model_->mj();
  const int bad_before = data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
                         data_->warning[mjWARN_BADQACC].number;
  const double t_before = data_->time;
  mj_step(m, data_);
  const int bad_after = data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
                        data_->warning[mjWARN_BADQACC].number;
  // On a bad value MuJoCo 2.2.2 resets mjData (time back to 0, forces cleared) and counts the warning.
  if (bad_after != bad_before || !(data_->time > t_before)) return false;
  return all_finite(data_->qpos, m->nq) && all_finite(data_->qvel, m->nv);
}

std::array<double, 4> CartPoleData::state() const {
  const int s = model_->hinge_sign();
  return {data_->qpos[model_->slide_qpos()], data_->qvel[model_->slide_dof()],
          s * (data_->qpos[model_->hinge_qpos()] - model_->upright_hinge_qpos_rad()), s * data_->qvel[model_->hinge_dof()]};
}

double CartPoleData::time_s() const { return data_->time; }

}  // namespace ipbench::plant
