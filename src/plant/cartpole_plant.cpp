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
  } else {
    throw PlantError("unknown plant preset '" + preset + "'; valid presets: paper, ctms");
  }
  return p;
}

std::string builtin_model_path() { return std::string(IPBENCH_MODELS_DIR) + "/cartpole.xml"; }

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
      rail_max_m_(o.rail_max_m_) {}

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
  check(options.timestep_s, "timestep_s", false);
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
  if (options.gravity_mps2) {
    m->opt.gravity[0] = 0;
    m->opt.gravity[1] = 0;
    m->opt.gravity[2] = -*options.gravity_mps2;
  }
  if (options.timestep_s) m->opt.timestep = *options.timestep_s;
  if (integrator) m->opt.integrator = *integrator;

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

  // At qpos = 0 the pole must stand upright (its CoM straight above the hinge line), or "linearize about
  // upright" and theta = hinge_sign * qpos would not mean what they say.
  mj_resetData(m, d.get());
  mju_zero(d->qpos, m->nq);
  mj_forward(m, d.get());
  const double gnorm = mju_norm3(m->opt.gravity);
  if (gnorm > 0.0) {
    Vec3 axis = vec3(d->xaxis + 3 * hinge), r;
    for (int i = 0; i < 3; ++i) r[i] = d->xipos[3 * pole_body + i] - d->xanchor[3 * hinge + i];
    const double along = dot(r, axis);
    for (int i = 0; i < 3; ++i) r[i] -= along * axis[i];
    const Vec3 up{-m->opt.gravity[0] / gnorm, -m->opt.gravity[1] / gnorm, -m->opt.gravity[2] / gnorm};
    const double rn = norm(r);
    if (!(rn > 0.0) || dot(r, up) < (1.0 - 1e-9) * rn)
      throw error("at qpos = 0 the pole's centre of mass is not straight above the hinge (hinge to CoM " +
                  fmt_vec(r) + " in world, up is " + fmt_vec(up) + ")");
  }

  // Sign: a positive cart force must make theta_ddot > 0 (the convention of the whole project).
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
  DataPtr d(mj_makeData(m.get()));
  if (!d) throw PlantError(path_ + ": mujoco: could not allocate mjData for linearization");
  const int nv = m->nv, nq = m->nq;  // 2 and 2: one slide and one hinge joint (checked at load)

  // Discrete tangent transition of one RK4 step by centred differences of mj_step about qpos = qvel = 0.
  // This is what mjd_transitionFD(m, d, eps, 1, A, ...) is meant to return, but MuJoCo 2.2.2's version gets
  // the velocity columns wrong under RK4 (an O(h^2) error in Ad, so O(h) in A: 1.6e-4 /s in d(theta_ddot)/
  // d(theta_dot) at h = 1e-3, where the true value is 0), so the differences are taken here.
  auto run_step = [&](int column, double delta, Eigen::Ref<Eigen::VectorXd> out) {
    mj_resetData(m.get(), d.get());
    mju_zero(d->qpos, nq);
    mju_zero(d->qvel, nv);
    if (column < nv)
      d->qpos[m->jnt_qposadr[m->dof_jntid[column]]] += delta;
    else
      d->qvel[column - nv] += delta;
    mj_step(m.get(), d.get());
    for (int i = 0; i < nv; ++i) {
      out(i) = d->qpos[m->jnt_qposadr[m->dof_jntid[i]]];
      out(nv + i) = d->qvel[i];
    }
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

  // B: central difference of qacc in the generalized force on the slide dof.
  mj_resetData(m.get(), d.get());
  mju_zero(d->qpos, m->nq);
  mju_zero(d->qvel, nv);
  Eigen::VectorXd Bmj = Eigen::VectorXd::Zero(2 * nv);
  d->qfrc_applied[slide_dof_] = kForceEps;
  mj_forward(m.get(), d.get());
  for (int i = 0; i < nv; ++i) Bmj(nv + i) = d->qacc[i];
  d->qfrc_applied[slide_dof_] = -kForceEps;
  mj_forward(m.get(), d.get());
  for (int i = 0; i < nv; ++i) Bmj(nv + i) = (Bmj(nv + i) - d->qacc[i]) / (2 * kForceEps);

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
  data_->qpos[model_->hinge_qpos()] = model_->hinge_sign() * state[2];
  data_->qvel[model_->hinge_dof()] = model_->hinge_sign() * state[3];
  mj_forward(m, data_);
}

void CartPoleData::set_cart_force(double force_N) { data_->qfrc_applied[model_->slide_dof()] = force_N; }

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
  return {data_->qpos[model_->slide_qpos()], data_->qvel[model_->slide_dof()], s * data_->qpos[model_->hinge_qpos()],
          s * data_->qvel[model_->hinge_dof()]};
}

double CartPoleData::time_s() const { return data_->time; }

}  // namespace ipbench::plant
