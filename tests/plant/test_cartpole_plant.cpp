// Tests of the MuJoCo cart-pole plant: the built-in MJCF against the preset table, the numeric
// linearization against the analytic model, the sign convention, conservation laws, and load errors.
#include "plant/cartpole_plant.hpp"
#include "temp_xml.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "control/linear_model.hpp"
#include "control/lti.hpp"

// GCC 12 at -O2 flags assigning a string to PlantOptions::integrator (std::optional<std::string>) as
// "may be used uninitialized": a known false positive of that compiler.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace {

using ipbench::control::CartPoleParameters;
using ipbench::control::StateSpace;
using ipbench::control::analytic_cartpole;
using ipbench::plant::CartPoleData;
using ipbench::plant::CartPoleModel;
using ipbench::plant::PlantError;
using ipbench::plant::PlantOptions;
using ipbench::plant::builtin_model_path;
using ipbench::plant::preset_parameters;

std::string data_file(const std::string& name) {
  return (std::filesystem::path(__FILE__).parent_path() / "data" / name).string();
}

PlantOptions other_options() {
  PlantOptions o;
  o.model_path = data_file("other_cartpole.xml");
  o.slide_joint = "rail";
  o.hinge_joint = "pivot";
  o.hinge_sign = -1;
  return o;
}

using ipbench::test::TempXml;

// A minimal cart-pole MJCF; pieces can be replaced to make broken variants.
std::string cartpole_xml(const std::string& pole_inertial = R"(<inertial pos="0 0 0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)",
                         const std::string& extra_in_pole = "", const std::string& extra_in_world = "") {
  return R"(<mujoco><option timestep="0.001" integrator="RK4"/><worldbody>)" + extra_in_world +
         R"(<body name="cart"><joint name="cart_slide" type="slide" axis="1 0 0" damping="0.1"/>
         <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
         <body name="pole"><joint name="pole_hinge" type="hinge" axis="0 -1 0"/>)" +
         pole_inertial + extra_in_pole + R"(</body></body></worldbody></mujoco>)";
}

// Runs fn, expects a PlantError whose message contains every one of needles.
void expect_plant_error(const std::function<void()>& fn, const std::vector<std::string>& needles) {
  try {
    fn();
    ADD_FAILURE() << "no PlantError thrown";
  } catch (const PlantError& e) {
    const std::string what = e.what();
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
  }
}

double rel_norm_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) { return (a - ref).norm() / ref.norm(); }

// Largest relative difference over the nonzero entries of ref; zero entries of ref must be ~0 in a.
double max_entry_rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref, double zero_tol) {
  double worst = 0;
  for (Eigen::Index i = 0; i < ref.rows(); ++i)
    for (Eigen::Index j = 0; j < ref.cols(); ++j) {
      if (ref(i, j) != 0.0)
        worst = std::max(worst, std::abs(a(i, j) - ref(i, j)) / std::abs(ref(i, j)));
      else
        EXPECT_LT(std::abs(a(i, j)), zero_tol) << "entry (" << i << "," << j << ") should be 0";
    }
  return worst;
}

void expect_parameters_near(const CartPoleParameters& a, const CartPoleParameters& b, double tol) {
  EXPECT_NEAR(a.cart_mass_kg, b.cart_mass_kg, tol);
  EXPECT_NEAR(a.pole_mass_kg, b.pole_mass_kg, tol);
  EXPECT_NEAR(a.pole_inertia_kgm2, b.pole_inertia_kgm2, tol);
  EXPECT_NEAR(a.pole_com_length_m, b.pole_com_length_m, tol);
  EXPECT_NEAR(a.cart_damping_Nspm, b.cart_damping_Nspm, tol);
  EXPECT_NEAR(a.gravity_mps2, b.gravity_mps2, tol);
}

// Total mechanical energy of the ideal cart-pole in our convention (cart at height 0, pole CoM at l cos theta).
double energy(const CartPoleParameters& p, const std::array<double, 4>& s) {
  const double M = p.cart_mass_kg, m = p.pole_mass_kg, I = p.pole_inertia_kgm2, l = p.pole_com_length_m;
  const double xd = s[1], th = s[2], thd = s[3];
  return 0.5 * (M + m) * xd * xd - m * l * std::cos(th) * xd * thd + 0.5 * (I + m * l * l) * thd * thd +
         m * p.gravity_mps2 * l * std::cos(th);
}

// Horizontal momentum of cart + pole: (M+m) x_dot - m l cos(theta) theta_dot.
double horizontal_momentum(const CartPoleParameters& p, const std::array<double, 4>& s) {
  return (p.cart_mass_kg + p.pole_mass_kg) * s[1] - p.pole_mass_kg * p.pole_com_length_m * std::cos(s[2]) * s[3];
}

// ---------------------------------------------------------------------------------------------------------------
TEST(Presets, TableValues) {
  const auto p = preset_parameters("paper");
  EXPECT_EQ(p.cart_mass_kg, 0.5);
  EXPECT_EQ(p.pole_mass_kg, 0.2);
  EXPECT_EQ(p.pole_inertia_kgm2, 0.3);
  EXPECT_EQ(p.pole_com_length_m, 0.3);
  EXPECT_EQ(p.cart_damping_Nspm, 0.1);
  EXPECT_EQ(p.gravity_mps2, 9.8);
  auto c = preset_parameters("ctms");
  EXPECT_EQ(c.pole_inertia_kgm2, 0.006);
  c.pole_inertia_kgm2 = p.pole_inertia_kgm2;
  expect_parameters_near(c, p, 0.0);  // ctms differs from paper only in I
  expect_plant_error([] { preset_parameters("Paper"); }, {"'Paper'", "paper", "ctms"});
}

TEST(BuiltinModel, PathPointsAtTheSourceTree) {
  const std::string path = builtin_model_path();
  EXPECT_TRUE(path.ends_with("/cartpole.xml")) << path;
  EXPECT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_EQ(CartPoleModel::load({}).path(), path);
}

TEST(BuiltinModel, MatchesPaperPreset) {
  const auto model = CartPoleModel::load({});
  expect_parameters_near(model.parameters(), preset_parameters("paper"), 1e-12);
  const mjModel* m = model.mj();
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nv, 2);
  EXPECT_EQ(model.hinge_sign(), 1);
  EXPECT_EQ(model.timestep_s(), 0.001);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_EQ(model.rail_min_m(), -1.0);
  EXPECT_EQ(model.rail_max_m(), 1.0);
  const int hinge = m->dof_jntid[model.hinge_dof()];
  EXPECT_EQ(m->dof_damping[model.hinge_dof()], 0.0);
  EXPECT_EQ(m->dof_armature[model.hinge_dof()], 0.0);
  EXPECT_EQ(m->dof_frictionloss[model.hinge_dof()], 0.0);
  EXPECT_EQ(m->dof_armature[model.slide_dof()], 0.0);
  EXPECT_EQ(m->dof_frictionloss[model.slide_dof()], 0.0);
  EXPECT_EQ(m->jnt_axis[3 * hinge + 0], 0.0);
  EXPECT_EQ(m->jnt_axis[3 * hinge + 1], -1.0);
  EXPECT_EQ(m->jnt_axis[3 * hinge + 2], 0.0);
  for (int g = 0; g < m->ngeom; ++g) {
    EXPECT_EQ(m->geom_contype[g], 0) << "geom " << g;
    EXPECT_EQ(m->geom_conaffinity[g], 0) << "geom " << g;
  }
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "side"), 0);
  EXPECT_GE(m->nlight, 1);
  EXPECT_EQ(m->vis.global.offwidth, 1280);
  EXPECT_EQ(m->vis.global.offheight, 720);
}

// ---------------------------------------------------------------------------------------------------------------
void expect_linearization_matches(const CartPoleModel& model, const char* label) {
  const StateSpace num = model.linearize();
  const StateSpace ref = analytic_cartpole(model.parameters());
  ASSERT_EQ(num.A.rows(), 4);
  ASSERT_EQ(num.A.cols(), 4);
  ASSERT_EQ(num.B.rows(), 4);
  ASSERT_EQ(num.B.cols(), 1);
  EXPECT_TRUE(num.C.isIdentity());
  EXPECT_TRUE(num.D.isZero());
  const double ra = rel_norm_diff(num.A, ref.A), rb = rel_norm_diff(num.B, ref.B);
  const double ea = max_entry_rel_diff(num.A, ref.A, 1e-6 * ref.A.norm());
  const double eb = max_entry_rel_diff(num.B, ref.B, 1e-6 * ref.B.norm());
  EXPECT_LT(ra, 1e-3);
  EXPECT_LT(rb, 1e-3);
  EXPECT_LT(ea, 1e-3);
  EXPECT_LT(eb, 1e-3);
  std::cout << "[ linearize ] " << label << ": |dA|/|A| = " << ra << ", |dB|/|B| = " << rb
            << ", max entry rel diff A " << ea << ", B " << eb << "\n             poles:";
  const auto ev = ipbench::control::sorted_eigenvalues(num.A), ev_ref = ipbench::control::sorted_eigenvalues(ref.A);
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    std::cout << " " << ev(i).real() << (ev(i).imag() != 0 ? "(+j..)" : "");
    EXPECT_NEAR(std::abs(ev(i) - ev_ref(i)), 0.0, 1e-4 * std::max(1.0, std::abs(ev_ref(i))));
  }
  std::cout << "\n";
}

TEST(Linearize, PaperPresetMatchesAnalytic) {
  const auto model = CartPoleModel::load({});
  expect_parameters_near(model.parameters(), preset_parameters("paper"), 1e-12);
  expect_linearization_matches(model, "paper");
  // Notes: paper (I = 0.3) has poles 0, about -0.145 and a pair near +/-1.37.
  const auto ev = ipbench::control::sorted_eigenvalues(model.linearize().A);
  EXPECT_NEAR(ev(3).real(), 1.37, 0.01);
  EXPECT_NEAR(ev(0).real(), -1.37, 0.01);
}

TEST(Linearize, CtmsPresetMatchesAnalytic) {
  PlantOptions o;
  o.pole_inertia_kgm2 = 0.006;
  const auto model = CartPoleModel::load(o);
  expect_parameters_near(model.parameters(), preset_parameters("ctms"), 1e-12);
  expect_linearization_matches(model, "ctms");
  // CTMS open-loop poles: 0, -0.1428, -5.6041, +5.5651.
  const auto ev = ipbench::control::sorted_eigenvalues(model.linearize().A);
  EXPECT_NEAR(ev(0).real(), -5.6041, 1e-3);
  EXPECT_NEAR(ev(1).real(), -0.1428, 1e-3);
  EXPECT_NEAR(ev(2).real(), 0.0, 1e-6);
  EXPECT_NEAR(ev(3).real(), 5.5651, 1e-3);
}

// Independent numeric check: the continuous-time Jacobian of qacc (centred differences of mj_forward) must
// equal rows x_ddot and theta_ddot of linearize()'s A, which comes from a discrete transition and a matrix log.
Eigen::MatrixXd qacc_jacobian(const CartPoleModel& model) {
  const mjModel* m = model.mj();
  mjData* d = mj_makeData(m);
  const int s = model.hinge_sign();
  const int qadr[4] = {model.slide_qpos(), -1, model.hinge_qpos(), -1};
  const int vadr[4] = {-1, model.slide_dof(), -1, model.hinge_dof()};
  const double sign[4] = {1, 1, double(s), double(s)}, eps = 1e-6;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 1) = A(2, 3) = 1.0;
  for (int j = 0; j < 4; ++j) {
    double acc[2][2];
    for (int k = 0; k < 2; ++k) {
      mj_resetData(m, d);
      mju_zero(d->qpos, m->nq);
      const double delta = (k == 0 ? eps : -eps) * sign[j];
      if (qadr[j] >= 0) d->qpos[qadr[j]] += delta; else d->qvel[vadr[j]] += delta;
      mj_forward(m, d);
      acc[k][0] = d->qacc[model.slide_dof()];
      acc[k][1] = s * d->qacc[model.hinge_dof()];
    }
    A(1, j) = (acc[0][0] - acc[1][0]) / (2 * eps);
    A(3, j) = (acc[0][1] - acc[1][1]) / (2 * eps);
  }
  mj_deleteData(d);
  return A;
}

TEST(Linearize, AgreesWithTheContinuousJacobianOfQacc) {
  PlantOptions ctms;
  ctms.pole_inertia_kgm2 = 0.006;
  for (const auto& options : {PlantOptions{}, ctms, other_options()}) {
    const auto model = CartPoleModel::load(options);
    const Eigen::MatrixXd J = qacc_jacobian(model), A = model.linearize().A;
    EXPECT_LT((A - J).cwiseAbs().maxCoeff(), 1e-7 * J.norm()) << options.model_path << "\n" << A << "\n" << J;
  }
}

TEST(Linearize, LeavesTheModelAlone) {
  PlantOptions o;
  o.integrator = "Euler";
  o.timestep_s = 0.005;
  const auto model = CartPoleModel::load(o);
  const auto a = model.linearize();
  EXPECT_EQ(model.mj()->opt.integrator, mjINT_EULER);
  EXPECT_EQ(model.timestep_s(), 0.005);
  // The linearization uses its own RK4 copy, so the integrator of the model does not matter.
  EXPECT_LT(rel_norm_diff(a.A, analytic_cartpole(model.parameters()).A), 1e-3);
  const auto b = model.linearize();
  EXPECT_EQ((a.A - b.A).norm(), 0.0);  // repeatable: no state carried between calls
}

// ---------------------------------------------------------------------------------------------------------------
TEST(Overrides, WriteTheModelFieldsAndTheLinearizationFollows) {
  PlantOptions o;
  o.cart_mass_kg = 0.7;
  o.pole_mass_kg = 0.25;
  o.pole_inertia_kgm2 = 0.01;
  o.pole_com_length_m = 0.4;
  o.cart_damping_Nspm = 0.3;
  o.gravity_mps2 = 9.81;
  o.timestep_s = 0.002;
  o.integrator = "Euler";
  const auto model = CartPoleModel::load(o);
  const mjModel* m = model.mj();
  const int cart = m->jnt_bodyid[m->dof_jntid[model.slide_dof()]];
  const int pole = m->jnt_bodyid[m->dof_jntid[model.hinge_dof()]];
  EXPECT_EQ(m->body_mass[cart], 0.7);
  EXPECT_EQ(m->body_mass[pole], 0.25);
  EXPECT_EQ(m->body_inertia[3 * pole + 0], 0.01);  // both axes perpendicular to the pole
  EXPECT_EQ(m->body_inertia[3 * pole + 1], 0.01);
  EXPECT_EQ(m->body_inertia[3 * pole + 2], 1e-6);  // along the pole: unchanged
  EXPECT_NEAR(m->body_ipos[3 * pole + 2], 0.4, 1e-15);
  EXPECT_EQ(m->body_ipos[3 * pole + 0], 0.0);
  EXPECT_EQ(m->dof_damping[model.slide_dof()], 0.3);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  EXPECT_EQ(m->opt.timestep, 0.002);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_NEAR(m->body_subtreemass[cart], 0.95, 1e-15);  // mj_setConst ran

  CartPoleParameters want;
  want.cart_mass_kg = 0.7;
  want.pole_mass_kg = 0.25;
  want.pole_inertia_kgm2 = 0.01;
  want.pole_com_length_m = 0.4;
  want.cart_damping_Nspm = 0.3;
  want.gravity_mps2 = 9.81;
  expect_parameters_near(model.parameters(), want, 1e-12);
  const auto num = model.linearize(), ref = analytic_cartpole(want);
  EXPECT_LT(rel_norm_diff(num.A, ref.A), 1e-3);
  EXPECT_LT(rel_norm_diff(num.B, ref.B), 1e-3);
}

TEST(Overrides, SingleCartMassOverride) {
  PlantOptions o;
  o.cart_mass_kg = 0.7;
  const auto model = CartPoleModel::load(o);
  auto want = preset_parameters("paper");
  want.cart_mass_kg = 0.7;
  expect_parameters_near(model.parameters(), want, 1e-12);
  const auto ref = analytic_cartpole(want);
  EXPECT_LT(rel_norm_diff(model.linearize().A, ref.A), 1e-3);
  // And it really differs from the unmodified plant.
  EXPECT_GT(rel_norm_diff(analytic_cartpole(preset_parameters("paper")).A, ref.A), 1e-2);
}

TEST(Overrides, ZeroGravityAndZeroDampingAreAllowed) {
  PlantOptions o;
  o.gravity_mps2 = 0.0;
  o.cart_damping_Nspm = 0.0;
  const auto model = CartPoleModel::load(o);
  EXPECT_EQ(model.parameters().gravity_mps2, 0.0);
  EXPECT_EQ(model.parameters().cart_damping_Nspm, 0.0);
  const auto a = model.linearize();
  EXPECT_LT(a.A.cwiseAbs().maxCoeff() - 1.0, 1e-6);  // only the two kinematic ones remain
}

// ---------------------------------------------------------------------------------------------------------------
TEST(Simulation, PositiveForceTipsThePoleToPositiveThetaAndMovesTheCartRight) {
  for (const auto& options : {PlantOptions{}, other_options()}) {
    const auto model = CartPoleModel::load(options);
    CartPoleData data(model);
    data.reset({0, 0, 0, 0});
    for (int k = 0; k < 100; ++k) {
      data.set_cart_force(1.0);
      ASSERT_TRUE(data.step());
    }
    const auto s = data.state();
    EXPECT_GT(s[0], 0.0) << options.hinge_joint;
    EXPECT_GT(s[1], 0.0) << options.hinge_joint;
    EXPECT_GT(s[2], 0.0) << options.hinge_joint;
    EXPECT_GT(s[3], 0.0) << options.hinge_joint;
    EXPECT_EQ(s[2], options.hinge_sign * data.mj()->qpos[model.hinge_qpos()]);
  }
}

TEST(Simulation, ResetSetsStateAndClearsForcesAndTime) {
  const auto model = CartPoleModel::load({});
  CartPoleData data(model);
  EXPECT_EQ(data.time_s(), 0.0);
  data.set_cart_force(3.0);
  data.mj()->xfrc_applied[6 * 2 + 0] = 1.0;
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(data.step());
  EXPECT_NEAR(data.time_s(), 0.01, 1e-12);
  EXPECT_EQ(data.mj()->qfrc_applied[model.slide_dof()], 3.0);  // held: MuJoCo never clears it
  data.reset({0.1, -0.2, 0.03, 0.4});
  EXPECT_EQ(data.time_s(), 0.0);
  EXPECT_EQ(data.mj()->qfrc_applied[model.slide_dof()], 0.0);
  EXPECT_EQ(data.mj()->xfrc_applied[6 * 2 + 0], 0.0);
  const auto s = data.state();
  EXPECT_EQ(s[0], 0.1);
  EXPECT_EQ(s[1], -0.2);
  EXPECT_EQ(s[2], 0.03);
  EXPECT_EQ(s[3], 0.4);
}

TEST(Simulation, SmallAngleFallFollowsTheLinearModel) {
  PlantOptions o;
  o.pole_inertia_kgm2 = 0.006;  // ctms: unstable pole +5.565 /s
  const auto model = CartPoleModel::load(o);
  const auto lin = analytic_cartpole(model.parameters());
  CartPoleData data(model);
  const Eigen::Vector4d x0(0, 0, 1e-4, 0);
  data.reset({x0(0), x0(1), x0(2), x0(3)});
  double theta_half = 0;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_TRUE(data.step());
    if (k % 250 == 0) {
      const double t = data.time_s();
      const Eigen::Vector4d x_lin = ipbench::control::zoh_discretize(lin.A, lin.B, t).Ad * x0;
      EXPECT_NEAR(data.state()[2], x_lin(2), 1e-3 * std::abs(x_lin(2))) << "t = " << t;
      EXPECT_NEAR(data.state()[0], x_lin(0), 1e-3 * std::abs(x_lin(0)) + 1e-12) << "t = " << t;
      if (k == 500) theta_half = data.state()[2];
    }
  }
  const double rate = std::log(data.state()[2] / theta_half) / 0.5;
  const double unstable = ipbench::control::sorted_eigenvalues(lin.A)(3).real();
  EXPECT_NEAR(rate, unstable, 0.02 * unstable);
}

TEST(Simulation, EnergyIsConservedWithoutDamping) {
  for (double inertia : {0.3, 0.006}) {
    PlantOptions o;
    o.cart_damping_Nspm = 0.0;
    o.pole_inertia_kgm2 = inertia;
    const auto model = CartPoleModel::load(o);
    const auto p = model.parameters();
    CartPoleData data(model);
    data.reset({0, 0, 0.05, 0});
    const double e0 = energy(p, data.state()), scale = p.pole_mass_kg * p.gravity_mps2 * p.pole_com_length_m;
    double worst = 0, p_worst = 0, theta_max = 0;
    for (int k = 0; k < 4000; ++k) {
      ASSERT_TRUE(data.step());
      worst = std::max(worst, std::abs(energy(p, data.state()) - e0));
      p_worst = std::max(p_worst, std::abs(horizontal_momentum(p, data.state())));
      theta_max = std::max(theta_max, std::abs(data.state()[2]));
    }
    // The pole falls and swings through the bottom: a big motion, yet energy and momentum stay put
    // (momentum also shows that the cart never reached the end of the rail).
    EXPECT_GT(theta_max, 3.0) << "the pole should have swung through the bottom";
    EXPECT_LT(worst, 1e-8 * scale) << "I = " << inertia;
    EXPECT_LT(p_worst, 1e-10) << "I = " << inertia;
    std::cout << "[ energy ] I = " << inertia << ": max |E - E0| / (m g l) = " << worst / scale << "\n";
  }
}

TEST(Simulation, AnalyticEnergyEqualsMujocoEnergy) {
  const auto model = CartPoleModel::load({});
  const auto p = model.parameters();
  mjModel* m = mj_copyModel(nullptr, model.mj());
  m->opt.enableflags |= mjENBL_ENERGY;
  mjData* d = mj_makeData(m);
  for (const std::array<double, 4> s : {std::array<double, 4>{0, 0, 0, 0}, {0.2, -0.5, 0.7, 1.3}, {-0.4, 1.1, 2.5, -3.0}}) {
    mju_zero(d->qpos, m->nq);
    mju_zero(d->qvel, m->nv);
    d->qpos[model.slide_qpos()] = s[0];
    d->qvel[model.slide_dof()] = s[1];
    d->qpos[model.hinge_qpos()] = s[2];
    d->qvel[model.hinge_dof()] = s[3];
    mj_forward(m, d);
    mj_energyPos(m, d);
    mj_energyVel(m, d);
    EXPECT_NEAR(d->energy[0] + d->energy[1], energy(p, s), 1e-12);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(Simulation, EnergyDecreasesMonotonicallyWithDamping) {
  const auto model = CartPoleModel::load({});  // b = 0.1
  const auto p = model.parameters();
  CartPoleData data(model);
  data.reset({0, 0.2, 0.05, 0});
  double e_prev = energy(p, data.state()), dissipated = 0, x_max = 0;
  const double e0 = e_prev, h = model.timestep_s();
  for (int k = 0; k < 3000; ++k) {
    const double v0 = data.state()[1];
    ASSERT_TRUE(data.step());
    const double v1 = data.state()[1], e = energy(p, data.state());
    x_max = std::max(x_max, std::abs(data.state()[0]));
    EXPECT_LE(e, e_prev + 1e-13) << "step " << k;
    dissipated += 0.5 * h * p.cart_damping_Nspm * (v0 * v0 + v1 * v1);  // trapezoid of b x_dot^2
    e_prev = e;
  }
  EXPECT_LT(x_max, 0.9 * model.rail_max_m()) << "the rail limit would add its own forces";
  EXPECT_LT(e_prev, e0 - 1e-3);
  EXPECT_NEAR(e0 - e_prev, dissipated, 1e-4 * dissipated);  // dE/dt = -b x_dot^2
}

TEST(Simulation, ImpulseChangesHorizontalMomentumByJ) {
  for (const auto& options : {PlantOptions{}, other_options()}) {
    const auto model = CartPoleModel::load(options);
    const auto p = model.parameters();
    CartPoleData data(model);
    data.reset({0.1, 0.2, 0.3, -0.4});
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(data.step());
    const auto before = data.state();
    data.apply_cart_impulse(0.5);
    const auto after = data.state();
    EXPECT_EQ(after[0], before[0]);  // positions do not jump
    EXPECT_EQ(after[2], before[2]);
    EXPECT_NEAR(horizontal_momentum(p, after) - horizontal_momentum(p, before), 0.5, 1e-12) << options.hinge_joint;
    // Hinge row of M dv = e J: (I + m l^2) d(theta_dot) = m l cos(theta) d(x_dot).
    const double J = p.pole_inertia_kgm2 + p.pole_mass_kg * p.pole_com_length_m * p.pole_com_length_m;
    EXPECT_NEAR(J * (after[3] - before[3]),
                p.pole_mass_kg * p.pole_com_length_m * std::cos(after[2]) * (after[1] - before[1]), 1e-12);
    EXPECT_GT(after[3] - before[3], 0.0);  // a push to +x tips the pole to +theta
  }
}

// MuJoCo reports bad numbers through its warning counters and resets mjData; step() must say so.
std::atomic<int> g_quiet_warnings{0};
void quiet_warning(const char*) { ++g_quiet_warnings; }

TEST(Simulation, StepReportsBadNumbers) {
  const auto model = CartPoleModel::load({});
  CartPoleData data(model);
  data.reset({0, 0, 0.1, 0});
  ASSERT_TRUE(data.step());
  auto* saved = mju_user_warning;
  mju_user_warning = quiet_warning;  // keep MUJOCO_LOG.TXT out of the build folder
  data.set_cart_force(std::nan(""));
  EXPECT_FALSE(data.step());
  mju_user_warning = saved;
  EXPECT_GE(g_quiet_warnings.load(), 1);
  data.reset({0, 0, 0.1, 0});
  EXPECT_TRUE(data.step());
}

// Counts MuJoCo heap allocations too (mju_malloc goes through mju_user_malloc when set). MuJoCo 2.2 lays mjData's
// arrays out assuming its own 64-byte-aligned allocation, so a plain malloc here fails with "buffer size mismatch".
std::atomic<long> g_mj_allocations{0};
void* counting_malloc(std::size_t n) {
  ++g_mj_allocations;
  constexpr std::size_t kAlignment = 64;
  return std::aligned_alloc(kAlignment, (n + kAlignment - 1) / kAlignment * kAlignment);
}
void counting_free(void* p) { std::free(p); }

TEST(Simulation, PerStepPathDoesNotAllocate) {
  const auto model = CartPoleModel::load({});
  CartPoleData data(model);
  data.reset({0, 0, 0.05, 0});
  auto* saved_malloc = mju_user_malloc;
  auto* saved_free = mju_user_free;
  mju_user_malloc = counting_malloc;
  mju_user_free = counting_free;
  g_mj_allocations = 0;
  ipbench::test::start_counting_allocations();
  double sum = 0;
  for (int k = 0; k < 200; ++k) {
    data.set_cart_force(0.1 * std::sin(k * 0.01));
    if (k == 100) data.apply_cart_impulse(0.01);
    const bool ok = data.step();
    const auto s = data.state();
    sum += s[2] + (ok ? 0.0 : 1.0);
  }
  const long cxx = ipbench::test::stop_counting_allocations(), mj = g_mj_allocations.load();
  // The counters do count: a new mjData and a std::vector register.
  ipbench::test::start_counting_allocations();
  CartPoleData probe(model);
  std::vector<double> v(10);
  const long probe_cxx = ipbench::test::stop_counting_allocations();
  mju_user_malloc = saved_malloc;
  mju_user_free = saved_free;
  EXPECT_EQ(cxx, 0);
  EXPECT_EQ(mj, 0);
  EXPECT_GT(g_mj_allocations.load(), 0);
  EXPECT_GT(probe_cxx, 0);
  EXPECT_TRUE(std::isfinite(sum + v[0]));
}

TEST(Simulation, DataIsMovable) {
  const auto model = CartPoleModel::load({});
  CartPoleData a(model);
  a.reset({0, 0, 0.1, 0});
  ASSERT_TRUE(a.step());
  CartPoleData b(std::move(a));
  EXPECT_EQ(a.mj(), nullptr);
  EXPECT_NEAR(b.time_s(), 0.001, 1e-15);
  EXPECT_TRUE(b.step());
  CartPoleModel moved = CartPoleModel::load({});
  CartPoleModel other = std::move(moved);
  EXPECT_EQ(moved.mj(), nullptr);
  EXPECT_NE(other.mj(), nullptr);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(OtherModel, LoadsWithItsNamesAndNegativeHingeSign) {
  const auto model = CartPoleModel::load(other_options());
  EXPECT_EQ(model.hinge_sign(), -1);
  EXPECT_EQ(model.rail_min_m(), -0.8);
  EXPECT_EQ(model.rail_max_m(), 0.8);
  EXPECT_EQ(model.timestep_s(), 0.002);
  EXPECT_EQ(model.mj()->opt.integrator, mjINT_EULER);
  EXPECT_EQ(model.mj()->nu, 1);
  CartPoleParameters want;
  want.cart_mass_kg = 1.0;
  want.pole_mass_kg = 0.1;
  want.pole_inertia_kgm2 = 0.0084;
  want.pole_com_length_m = 0.5;
  want.cart_damping_Nspm = 0.05;
  want.gravity_mps2 = 9.81;
  expect_parameters_near(model.parameters(), want, 1e-12);
  const auto num = model.linearize();
  EXPECT_GT(num.B(3, 0), 0.0);
  const auto ref = analytic_cartpole(model.parameters());
  EXPECT_LT(rel_norm_diff(num.A, ref.A), 1e-3);
  EXPECT_LT(rel_norm_diff(num.B, ref.B), 1e-3);
  EXPECT_LT(max_entry_rel_diff(num.A, ref.A, 1e-6 * ref.A.norm()), 1e-3);
}

TEST(OtherModel, OverridesUseItsPrincipalFrame) {
  auto o = other_options();
  o.pole_inertia_kgm2 = 0.002;
  o.pole_com_length_m = 0.25;
  const auto model = CartPoleModel::load(o);
  const mjModel* m = model.mj();
  const int pole = mj_name2id(m, mjOBJ_BODY, "arm");
  EXPECT_EQ(m->body_inertia[3 * pole + 0], 0.002);  // the principal axis along the hinge (body y)
  EXPECT_EQ(m->body_inertia[3 * pole + 1], 0.002);  // the other axis perpendicular to the pole (body x)
  EXPECT_EQ(m->body_inertia[3 * pole + 2], 0.001);  // along the pole: unchanged
  EXPECT_NEAR(m->body_ipos[3 * pole + 2], -0.02 + 0.25, 1e-15);  // measured from the hinge at z = -0.02
  EXPECT_NEAR(model.parameters().pole_inertia_kgm2, 0.002, 1e-12);
  EXPECT_NEAR(model.parameters().pole_com_length_m, 0.25, 1e-12);
  const auto ref = analytic_cartpole(model.parameters());
  EXPECT_LT(rel_norm_diff(model.linearize().A, ref.A), 1e-3);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(LoadErrors, MissingFile) {
  PlantOptions o;
  o.model_path = "/nonexistent/ipbench/nope.xml";
  expect_plant_error([&] { CartPoleModel::load(o); }, {"/nonexistent/ipbench/nope.xml: mujoco: "});
}

TEST(LoadErrors, MalformedXml) {
  const TempXml f("plant_malformed", "<mujoco><worldbody><body name='a'></worldbody></mujoco>");
  PlantOptions o;
  o.model_path = f.path();
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path() + ": mujoco: "});
}

TEST(LoadErrors, MissingJointNames) {
  PlantOptions o;
  o.slide_joint = "rail";
  expect_plant_error([&] { CartPoleModel::load(o); },
                     {builtin_model_path(), "no slide joint named 'rail'", "cart_slide, pole_hinge"});
  o = {};
  o.hinge_joint = "pivot";
  expect_plant_error([&] { CartPoleModel::load(o); },
                     {builtin_model_path(), "no hinge joint named 'pivot'", "cart_slide, pole_hinge"});
  // The other model with the default names lists its own joints.
  o = {};
  o.model_path = data_file("other_cartpole.xml");
  expect_plant_error([&] { CartPoleModel::load(o); }, {"other_cartpole.xml", "'cart_slide'", "rail, pivot"});
}

TEST(LoadErrors, WrongJointTypes) {
  PlantOptions o;
  o.slide_joint = "pole_hinge";
  o.hinge_joint = "cart_slide";
  expect_plant_error([&] { CartPoleModel::load(o); },
                     {builtin_model_path(), "'pole_hinge' is a hinge joint, expected a slide joint"});
  o = {};
  o.hinge_joint = "cart_slide";
  expect_plant_error([&] { CartPoleModel::load(o); },
                     {builtin_model_path(), "'cart_slide' is a slide joint, expected a hinge joint"});
}

TEST(LoadErrors, ExtraDegreesOfFreedom) {
  const TempXml f("plant_three_dof", cartpole_xml(R"(<inertial pos="0 0 0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)",
                                            R"(<body pos="0 0 0.6"><joint name="second" type="hinge" axis="0 1 0"/>
                                               <inertial pos="0 0 0.1" mass="0.05" diaginertia="1e-4 1e-4 1e-6"/></body>)"));
  PlantOptions o;
  o.model_path = f.path();
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path(), "3 degrees of freedom", "exactly 2", "second"});
}

TEST(LoadErrors, HingeSign) {
  for (int sign : {0, 2, -3}) {
    PlantOptions o;
    o.hinge_sign = sign;
    expect_plant_error([&] { CartPoleModel::load(o); }, {builtin_model_path(), "hinge_sign must be +1 or -1"});
  }
  PlantOptions o;
  o.hinge_sign = -1;  // wrong for the built-in model
  expect_plant_error([&] { CartPoleModel::load(o); }, {builtin_model_path(), "flip plant.hinge_sign"});
  auto other = other_options();
  other.hinge_sign = 1;  // wrong for the other model
  expect_plant_error([&] { CartPoleModel::load(other); }, {"other_cartpole.xml", "flip plant.hinge_sign"});
}

TEST(LoadErrors, BadOverrides) {
  auto expect_bad = [](const std::function<void(PlantOptions&)>& set, const std::string& name) {
    PlantOptions o;
    set(o);
    expect_plant_error([&] { CartPoleModel::load(o); }, {builtin_model_path(), name});
  };
  expect_bad([](PlantOptions& o) { o.cart_mass_kg = -0.5; }, "cart_mass_kg");
  expect_bad([](PlantOptions& o) { o.cart_mass_kg = 0.0; }, "cart_mass_kg");
  expect_bad([](PlantOptions& o) { o.pole_mass_kg = -1.0; }, "pole_mass_kg");
  expect_bad([](PlantOptions& o) { o.pole_inertia_kgm2 = 0.0; }, "pole_inertia_kgm2");
  expect_bad([](PlantOptions& o) { o.pole_com_length_m = std::nan(""); }, "pole_com_length_m");
  expect_bad([](PlantOptions& o) { o.cart_damping_Nspm = -0.1; }, "cart_damping_Nspm");
  expect_bad([](PlantOptions& o) { o.gravity_mps2 = -9.8; }, "gravity_mps2");
  expect_bad([](PlantOptions& o) { o.gravity_mps2 = INFINITY; }, "gravity_mps2");
  expect_bad([](PlantOptions& o) { o.timestep_s = 0.0; }, "timestep_s");
  expect_bad([](PlantOptions& o) { o.integrator = "implicit"; }, "integrator 'implicit'");
}

TEST(LoadErrors, InertiaOverrideNeedsHingeAlongAPrincipalAxis) {
  // Principal frame turned 30 degrees about x: the hinge axis (y) is no longer a principal axis.
  const TempXml f("plant_tilted", cartpole_xml(R"(<inertial pos="0 0 0.3" mass="0.2" axisangle="1 0 0 0.5236" diaginertia="0.3 0.2 0.1"/>)"));
  PlantOptions o;
  o.model_path = f.path();
  const auto model = CartPoleModel::load(o);  // fine without the override
  EXPECT_GT(model.parameters().pole_inertia_kgm2, 0.1);
  EXPECT_LT(model.parameters().pole_inertia_kgm2, 0.3);
  o.pole_inertia_kgm2 = 0.01;
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path(), "not a principal axis"});
}

TEST(LoadErrors, InertiaOverrideMustKeepTheTriangleInequality) {
  auto o = other_options();  // along-pole moment 0.001
  o.pole_inertia_kgm2 = 1e-4;
  expect_plant_error([&] { CartPoleModel::load(o); }, {"other_cartpole.xml", "triangle inequality"});
}

// A pole that does not stand upright at qpos = 0 is measured from its upright equilibrium instead of being refused:
// tests/plant/test_foreign_models.cpp.

TEST(LoadErrors, LengthOverrideNeedsAnArm) {
  const TempXml f("plant_on_axis", cartpole_xml(R"(<inertial pos="0 0 0" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)"));
  PlantOptions o;
  o.model_path = f.path();
  o.pole_com_length_m = 0.3;
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path(), "lies on the hinge axis"});
}

TEST(LoadErrors, PoleMustRideOnTheCart) {
  const TempXml f("plant_sibling", R"(<mujoco><worldbody>
      <body name="cart"><joint name="cart_slide" type="slide" axis="1 0 0"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/></body>
      <body name="pole"><joint name="pole_hinge" type="hinge" axis="0 -1 0"/>
        <inertial pos="0 0 0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/></body>
    </worldbody></mujoco>)");
  PlantOptions o;
  o.model_path = f.path();
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path(), "descendant"});
}

}  // namespace
