// Tests of foreign cart-pole MJCFs: the upright equilibrium (a pole that does not stand straight above its hinge at
// qpos = 0), the models shipped under models/third_party, what cannot be a cart-pole, and u through an MJCF actuator.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "control/linear_model.hpp"
#include "control/lti.hpp"
#include "plant/cartpole_plant.hpp"
#include "temp_xml.hpp"

// GCC 12 at -O2 flags assigning a string to PlantOptions' optional strings as "may be used uninitialized": a known
// false positive of that compiler.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace {

using ipbench::control::StateSpace;
using ipbench::plant::CartPoleData;
using ipbench::plant::CartPoleModel;
using ipbench::plant::PlantError;
using ipbench::plant::PlantOptions;

std::string third_party(const std::string& rel) {
  return (std::filesystem::path(ipbench::plant::builtin_model_path()).parent_path() / "third_party" / rel).string();
}

using ipbench::test::TempXml;

// A cart-pole MJCF with the built-in model's joint names; pieces replaced per test. Angles in radians.
std::string xml(const std::string& pole_body_attributes, const std::string& hinge_attributes,
                const std::string& pole_inertial, const std::string& actuators = "") {
  return R"(<mujoco><compiler angle="radian"/><option timestep="0.001" integrator="RK4" gravity="0 0 -9.8"/>
    <worldbody><body name="cart"><joint name="cart_slide" type="slide" axis="1 0 0" damping="0.1"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
      <body name="pole" )" + pole_body_attributes + R"(><joint name="pole_hinge" type="hinge" )" + hinge_attributes +
         "/>" + pole_inertial + "</body></body></worldbody>" + (actuators.empty() ? "" : "<actuator>" + actuators + "</actuator>") +
         "</mujoco>";
}
const std::string kVerticalPole = R"(<inertial pos="0 0 0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)";

PlantOptions options_for(const std::string& path) {
  PlantOptions o;
  o.model_path = path;
  return o;
}

// Runs fn, expects a PlantError whose message contains every one of needles, on one line.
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

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) { return (a - ref).norm() / ref.norm(); }

// At theta = 0 the pole's centre of mass is straight above the hinge (against gravity) and nothing accelerates.
void expect_upright_at_theta_zero(const CartPoleModel& model) {
  CartPoleData data(model);
  data.reset({0, 0, 0, 0});
  EXPECT_EQ(data.state()[2], 0.0);
  EXPECT_EQ(data.mj()->qpos[model.hinge_qpos()], model.upright_hinge_qpos_rad());
  const mjModel* m = model.mj();
  const mjData* d = data.mj();
  const int hinge = m->dof_jntid[model.hinge_dof()], pole = m->jnt_bodyid[hinge];
  const double dx = d->subtree_com[3 * pole + 0] - d->xanchor[3 * hinge + 0];
  const double dz = d->subtree_com[3 * pole + 2] - d->xanchor[3 * hinge + 2];
  EXPECT_NEAR(dx, 0.0, 1e-12 * dz) << "centre of mass not above the hinge";
  EXPECT_GT(dz, 0.0);
  EXPECT_NEAR(d->qacc[model.hinge_dof()], 0.0, 1e-10);
  EXPECT_NEAR(d->qacc[model.slide_dof()], 0.0, 1e-10);
}

// The linearization about q0 of a tilted model equals that of the same pole drawn vertically.
void expect_same_linearization(const CartPoleModel& tilted, const CartPoleModel& vertical) {
  const StateSpace a = tilted.linearize(), b = vertical.linearize();
  EXPECT_LT(rel_diff(a.A, b.A), 1e-8) << a.A << "\n\n" << b.A;
  EXPECT_LT(rel_diff(a.B, b.B), 1e-8) << a.B << "\n\n" << b.B;
  EXPECT_GT(a.B(3, 0), 0.0);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(UprightEquilibrium, BuiltinAndDmControlStandUprightAtZeroExactly) {
  EXPECT_EQ(CartPoleModel::load({}).upright_hinge_qpos_rad(), 0.0);
  PlantOptions o = options_for(third_party("dm_control/cartpole.xml"));
  o.slide_joint = "slider";
  o.hinge_joint = "hinge_1";
  o.hinge_sign = -1;
  EXPECT_EQ(CartPoleModel::load(o).upright_hinge_qpos_rad(), 0.0);
}

TEST(UprightEquilibrium, OffsetCentreOfMassMatchesTheAnalyticAngle) {
  // Centre of mass 0.1 m to +x of the hinge's vertical at qpos = 0, 0.3 m up; an isotropic inertia, so the same pole
  // drawn vertically (centre of mass sqrt(0.1^2 + 0.3^2) up) is the same body. The hinge axis is -y: turning by
  // q about -y takes (x, z) to (x cos q - z sin q, ...), upright at q0 = atan2(0.1, 0.3).
  const std::string inertia = R"(mass="0.2" diaginertia="0.02 0.02 0.02")";
  const TempXml tilted("foreign_offset", xml("", R"(axis="0 -1 0")", "<inertial pos=\"0.1 0 0.3\" " + inertia + "/>"));
  char length[32];
  std::snprintf(length, sizeof length, "%.17g", std::sqrt(0.1 * 0.1 + 0.3 * 0.3));
  const TempXml vertical("foreign_offset_vertical",
                         xml("", R"(axis="0 -1 0")", std::string("<inertial pos=\"0 0 ") + length + "\" " + inertia + "/>"));
  const auto model = CartPoleModel::load(options_for(tilted.path()));
  EXPECT_NEAR(model.upright_hinge_qpos_rad(), std::atan2(0.1, 0.3), 1e-12);
  expect_upright_at_theta_zero(model);
  const auto upright = CartPoleModel::load(options_for(vertical.path()));
  EXPECT_EQ(upright.upright_hinge_qpos_rad(), 0.0);
  EXPECT_NEAR(model.parameters().pole_com_length_m, upright.parameters().pole_com_length_m, 1e-6);
  expect_same_linearization(model, upright);
}

TEST(UprightEquilibrium, RotatedBodyAndHingeRefAreTakenFromMujocosKinematics) {
  // The pole body is turned 0.2 rad about +y (top toward +x) and the hinge has ref = 0.05 (qpos = ref is the drawn
  // pose, so qpos = 0 turns it 0.05 further toward +x): upright at hinge qpos 0.2 + 0.05 about the -y axis.
  const TempXml tilted("foreign_rotated", xml(R"(axisangle="0 1 0 0.2")", R"(axis="0 -1 0" ref="0.05")", kVerticalPole));
  const TempXml vertical("foreign_rotated_vertical", xml("", R"(axis="0 -1 0")", kVerticalPole));
  const auto model = CartPoleModel::load(options_for(tilted.path()));
  EXPECT_NEAR(model.upright_hinge_qpos_rad(), 0.25, 1e-12);
  expect_upright_at_theta_zero(model);
  const auto upright = CartPoleModel::load(options_for(vertical.path()));
  expect_same_linearization(model, upright);
  // theta follows qpos one to one from there: the same small-angle fall as the vertical model.
  CartPoleData a(model), b(upright);
  a.reset({0, 0, 0.01, 0});
  b.reset({0, 0, 0.01, 0});
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(a.step());
    ASSERT_TRUE(b.step());
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.state()[i], b.state()[i], 1e-10) << "state " << i;
  EXPECT_GT(a.state()[2], 0.015);  // it did fall, the positive way (cosh(1.37 /s x 1 s) = 2.1 on the paper plant)
}

TEST(UprightEquilibrium, HangingPoleStandsUpAtPi) {
  const TempXml f("foreign_hanging", xml("", R"(axis="0 -1 0")", R"(<inertial pos="0 0 -0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)"));
  const auto model = CartPoleModel::load(options_for(f.path()));
  EXPECT_NEAR(std::abs(model.upright_hinge_qpos_rad()), M_PI, 1e-12);
  expect_upright_at_theta_zero(model);
}

TEST(UprightEquilibrium, GymnasiumLoadsWithItsSmallTilt) {
  PlantOptions o = options_for(third_party("gymnasium/inverted_pendulum.xml"));
  o.slide_joint = "slider";
  o.hinge_joint = "hinge";
  o.hinge_sign = -1;
  const auto model = CartPoleModel::load(o);
  // Capsule from (0, 0, 0) to (0.001, 0, 0.6): centre of mass (0.0005, 0, 0.3); the hinge axis is +y, so turning by
  // q takes x to x cos q + z sin q: upright at -atan(0.0005 / 0.3).
  EXPECT_NEAR(model.upright_hinge_qpos_rad(), -std::atan2(0.0005, 0.3), 1e-12);
  EXPECT_NEAR(model.upright_hinge_qpos_rad(), -1.6667e-3, 1e-7);
  expect_upright_at_theta_zero(model);
  // At the equilibrium the pole stays up (round-off grows at about 3 /s); from qpos = 0 it falls.
  CartPoleData data(model);
  data.reset({0, 0, 0, 0});
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(data.step());
  EXPECT_LT(std::abs(data.state()[2]), 1e-9);
  data.reset({0, 0, -o.hinge_sign * model.upright_hinge_qpos_rad(), 0});  // hinge qpos = 0
  EXPECT_EQ(data.mj()->qpos[model.hinge_qpos()], 0.0);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(data.step());
  EXPECT_GT(std::abs(data.state()[2]), 1e-2);
  const StateSpace lin = model.linearize();
  EXPECT_GT(lin.B(3, 0), 0.0);
  const auto ev = ipbench::control::sorted_eigenvalues(lin.A);
  EXPECT_GT(ev(3).real(), 1.0);  // one unstable pole
  EXPECT_LT(ev(2).real(), 1e-6);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(NotACartPole, CentreOfMassOnTheHingeAxis) {
  const TempXml f("foreign_on_axis", xml("", R"(axis="0 -1 0")", R"(<inertial pos="0 0 0" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)"));
  expect_plant_error([&] { CartPoleModel::load(options_for(f.path())); },
                     {f.path() + ": ", "lies on the hinge axis", "no upright equilibrium"});
}

TEST(NotACartPole, VerticalOrTiltedHingeAxis) {
  const TempXml vertical("foreign_vertical_axis", xml("", R"(axis="0 0 1")",
                                              R"(<inertial pos="0.3 0 0" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)"));
  expect_plant_error([&] { CartPoleModel::load(options_for(vertical.path())); },
                     {vertical.path() + ": ", "'pole_hinge' is vertical", "no upright equilibrium"});
  const TempXml tilted("foreign_tilted_axis", xml("", R"(axis="0 -1 0.1")", kVerticalPole));
  expect_plant_error([&] { CartPoleModel::load(options_for(tilted.path())); },
                     {tilted.path() + ": ", "is not horizontal"});
}

TEST(NotACartPole, UprightOutsideTheHingeRange) {
  const TempXml f("foreign_hanging_limited", xml("", R"(axis="0 -1 0" limited="true" range="-1 1")",
                                         R"(<inertial pos="0 0 -0.3" mass="0.2" diaginertia="0.3 0.3 1e-6"/>)"));
  expect_plant_error([&] { CartPoleModel::load(options_for(f.path())); },
                     {f.path() + ": ", "outside its range [-1, 1] rad", "no upright equilibrium"});
}

TEST(NotACartPole, SignIsCheckedAtTheEquilibrium) {
  // Upright at q0 = 0.25 (see above): hinge_sign -1 is wrong there as it is for the vertical pole.
  const TempXml f("foreign_rotated_sign", xml(R"(axisangle="0 1 0 0.2")", R"(axis="0 -1 0" ref="0.05")", kVerticalPole));
  PlantOptions o = options_for(f.path());
  o.hinge_sign = -1;
  expect_plant_error([&] { CartPoleModel::load(o); }, {f.path() + ": ", "flip plant.hinge_sign"});
}

// ---------------------------------------------------------------------------------------------------------------
// The vertical pole with a motor on the slide joint: gear 25, ctrlrange -2..2 (so |u| <= 50 N), and others to refuse.
// Motors at ctrl = 0 push nothing, so the unused ones do not change the trajectories; a position servo would.
const std::string kMotors =
    R"(<motor name="cart_motor" joint="cart_slide" gear="25" ctrllimited="true" ctrlrange="-2 2"/>
       <motor name="free_motor" joint="cart_slide" gear="4"/>
       <motor name="force_limited" joint="cart_slide" gear="25" forcelimited="true" forcerange="-1.5 1.5"/>)";
const std::string kBadMotors = kMotors +
    R"(<motor name="hinge_motor" joint="pole_hinge" gear="1"/>
       <motor name="no_gear" joint="cart_slide" gear="0"/>
       <position name="servo" joint="cart_slide" kp="10"/>
       <motor name="one_sided" joint="cart_slide" gear="1" ctrllimited="true" ctrlrange="0 1"/>)";

TEST(Actuator, GearScalesUAndTheTrajectoryEqualsTheForcePath) {
  const TempXml f("foreign_motors", xml("", R"(axis="0 -1 0")", kVerticalPole, kMotors));
  PlantOptions o = options_for(f.path());
  const auto force_path = CartPoleModel::load(o);
  o.actuator = "cart_motor";
  const auto motor = CartPoleModel::load(o);
  EXPECT_EQ(force_path.actuator_id(), -1);
  EXPECT_EQ(force_path.actuator_u_max(), INFINITY);
  EXPECT_EQ(motor.actuator_id(), mj_name2id(motor.mj(), mjOBJ_ACTUATOR, "cart_motor"));
  EXPECT_DOUBLE_EQ(motor.actuator_ctrl_per_u(), 1.0 / 25.0);
  EXPECT_EQ(motor.actuator_u_max(), 50.0);
  CartPoleData a(force_path), b(motor);
  a.reset({0, 0, 0.02, 0});
  b.reset({0, 0, 0.02, 0});
  for (int k = 0; k < 500; ++k) {
    const double u = 3.0 * std::sin(0.02 * k), F = k >= 100 && k < 200 ? 1.0 : 0.0;
    a.set_forces(u, F);
    b.set_forces(u, F);
    ASSERT_TRUE(a.step());
    ASSERT_TRUE(b.step());
    if (k == 10) {
      EXPECT_DOUBLE_EQ(b.mj()->ctrl[motor.actuator_id()], u / 25.0);
      EXPECT_EQ(b.mj()->qfrc_applied[motor.slide_dof()], F);  // the disturbance still goes to qfrc_applied
      EXPECT_NEAR(b.mj()->qfrc_actuator[motor.slide_dof()], u, 1e-14);
    }
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.state()[i], b.state()[i], 1e-12) << "state " << i;
  EXPECT_GT(std::abs(a.state()[0]), 1e-3);  // the force did move the cart
  // B is per newton of u either way.
  EXPECT_LT(rel_diff(motor.linearize().B, force_path.linearize().B), 1e-9);
  EXPECT_LT(rel_diff(motor.linearize().A, force_path.linearize().A), 1e-12);
}

TEST(Actuator, SaturationComesFromCtrlrangeAndForcerange) {
  const TempXml f("foreign_motors_sat", xml("", R"(axis="0 -1 0")", kVerticalPole, kMotors));
  PlantOptions o = options_for(f.path());
  const auto force_path = CartPoleModel::load(o);
  o.actuator = "cart_motor";
  const auto motor = CartPoleModel::load(o);
  // Asking for 80 N delivers 50 N: MuJoCo clamps ctrl to ctrlrange, the same as a force of 50 N.
  CartPoleData a(force_path), b(motor);
  a.reset({0, 0, 0, 0});
  b.reset({0, 0, 0, 0});
  for (int k = 0; k < 50; ++k) {
    a.set_forces(50.0, 0.0);
    b.set_forces(80.0, 0.0);
    ASSERT_TRUE(a.step());
    ASSERT_TRUE(b.step());
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.state()[i], b.state()[i], 1e-12) << "state " << i;
  o.actuator = "force_limited";
  EXPECT_EQ(CartPoleModel::load(o).actuator_u_max(), 1.5 * 25.0);
  o.actuator = "free_motor";
  EXPECT_EQ(CartPoleModel::load(o).actuator_u_max(), INFINITY);
}

TEST(Actuator, ShippedModelsReportTheirMotors) {
  PlantOptions dm = options_for(third_party("dm_control/cartpole.xml"));
  dm.slide_joint = "slider";
  dm.hinge_joint = "hinge_1";
  dm.hinge_sign = -1;
  dm.actuator = "slide";
  const auto d = CartPoleModel::load(dm);
  EXPECT_EQ(d.actuator_u_max(), 10.0);
  EXPECT_DOUBLE_EQ(d.actuator_ctrl_per_u(), 0.1);
  PlantOptions gym = options_for(third_party("gymnasium/inverted_pendulum.xml"));
  gym.slide_joint = "slider";
  gym.hinge_joint = "hinge";
  gym.hinge_sign = -1;
  gym.actuator = "slide";
  const auto g = CartPoleModel::load(gym);
  EXPECT_EQ(g.actuator_u_max(), 300.0);
  EXPECT_DOUBLE_EQ(g.actuator_ctrl_per_u(), 0.01);
}

TEST(Actuator, BadActuatorsAreRefusedNamingTheKey) {
  const TempXml f("foreign_motors_bad", xml("", R"(axis="0 -1 0")", kVerticalPole, kBadMotors));
  auto expect_refused = [&](const std::string& name, const std::string& why) {
    PlantOptions o = options_for(f.path());
    o.actuator = name;
    expect_plant_error([&] { CartPoleModel::load(o); }, {f.path() + ": plant.actuator: ", why});
  };
  expect_refused("nope", "no actuator named 'nope' (actuators in the model: cart_motor, free_motor, force_limited, ");
  expect_refused("hinge_motor", "'hinge_motor' does not transmit to the slide joint 'cart_slide'");
  expect_refused("no_gear", "'no_gear' has gear[0] = 0");
  expect_refused("servo", "'servo' has a bias");
  expect_refused("one_sided", "'one_sided': its ctrlrange/forcerange leaves no input of both signs");
  PlantOptions builtin;
  builtin.actuator = "slide";
  expect_plant_error([&] { CartPoleModel::load(builtin); },
                     {"plant.actuator: no actuator named 'slide' (actuators in the model: none)"});
}

}  // namespace
