// The Quanser IP02 preset (models/quanser_ip02.xml, driven in volts) against the motor and cart equations written
// from Quanser's constants, not from the MJCF: the terminal speed under a constant voltage, the linearization
// against the textbook voltage-input model with back-EMF, the preset's parameters, and MuJoCo's dry friction
// (frictionloss, a soft constraint) below and above its level.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "plant/cartpole_plant.hpp"

namespace {

using ipbench::plant::CartPoleData;
using ipbench::plant::CartPoleModel;
using ipbench::plant::PlantOptions;

// Quanser IP02 User Manual / courseware (docs/plants.md): motor, gearbox, pinion, cart, long pendulum.
constexpr double kRm = 2.6, kKt = 7.67e-3, kKm = 7.67e-3, kKg = 3.71, kJm = 3.9e-7, kR = 6.35e-3;
constexpr double kMc = 0.57, kBeq = 4.3, kMp = 0.230, kLp = 0.6413, kLcom = 0.3302, kBp = 0.0024, kG = 9.81;

// Force per volt and back-EMF damping of the motor through gearbox and pinion (efficiencies 1, inductance neglected).
constexpr double kNewtonPerVolt = kKg * kKt / (kRm * kR);
constexpr double kBackEmf_Nspm = kKg * kKg * kKt * kKm / (kRm * kR * kR);
constexpr double kRotor_kg = kKg * kKg * kJm / (kR * kR);

PlantOptions ip02(const std::string& input = "actuator") {
  PlantOptions o;
  o.model_path = ipbench::plant::ip02_model_path();
  o.actuator = "motor";
  o.input = input;
  return o;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// The cart alone: the pole locked (a huge hinge armature keeps it where it is), the rail unlimited, `volts` held for
// `seconds`; returns the cart's final velocity and displacement.
std::pair<double, double> drive_locked(const CartPoleModel& model, double volts, double seconds) {
  std::unique_ptr<mjModel, ModelDeleter> m(mj_copyModel(nullptr, model.mj()));
  m->dof_armature[model.hinge_dof()] = 1e9;
  m->jnt_limited[m->dof_jntid[model.slide_dof()]] = 0;
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  d->ctrl[model.actuator_id()] = volts;
  const int steps = static_cast<int>(std::lround(seconds / m->opt.timestep));
  for (int k = 0; k < steps; ++k) mj_step(m.get(), d.get());
  return {d->qvel[model.slide_dof()], d->qpos[model.slide_qpos()]};
}

TEST(Ip02, AConstantVoltageReachesTheMotorEquationsTerminalSpeed) {
  const CartPoleModel model = CartPoleModel::load(ip02());
  EXPECT_TRUE(model.u_is_actuator_ctrl());
  EXPECT_DOUBLE_EQ(model.actuator_u_max(), 10.0);  // the amplifier's +-10 V
  // At the terminal speed the motor's force Kg Kt / (Rm r) V - Kg^2 Kt Km / (Rm r^2) v balances Beq v. The
  // mechanical time constant (Mc + mp + rotor) / (Beq + back-EMF) is about 0.08 s: 2 s is 25 of them.
  for (double volts : {-6.0, 2.0, 5.0}) {
    const double expected = kNewtonPerVolt * volts / (kBeq + kBackEmf_Nspm);
    const double v = drive_locked(model, volts, 2.0).first;
    EXPECT_NEAR(v, expected, 0.01 * std::abs(expected)) << volts << " V";
    EXPECT_NEAR(v, expected, 1e-6 * std::abs(expected)) << volts << " V (tighter than the issue's 1 %)";
  }
}

// The textbook voltage-input model of the IP02 about the upright, from Lagrange's equations, theta positive where a
// positive cart force tips the pole:
//   (Meq + mp) x'' - mp l theta''          = Kv V - (Beq + Kb) x'
//   -mp l x'' + (Jp + mp l^2) theta''      = mp g l theta - Bp theta'
// with Meq = Mc + Kg^2 Jm / r^2 (the rotor), Kv = Kg Kt / (Rm r), Kb = Kg^2 Kt Km / (Rm r^2), Jp = mp L^2 / 12.
std::pair<Eigen::Matrix4d, Eigen::Vector4d> textbook_model(double Rm, double Kt, double Km) {
  const double Kv = kKg * Kt / (Rm * kR), Kb = kKg * kKg * Kt * Km / (Rm * kR * kR);
  const double Meq = kMc + kRotor_kg, Jp = kMp * kLp * kLp / 12.0, l = kLcom;
  Eigen::Matrix2d M;
  M << Meq + kMp, -kMp * l, -kMp * l, Jp + kMp * l * l;
  const Eigen::Matrix2d Minv = M.inverse();
  Eigen::Matrix2d K, D;  // generalized forces: -K q - D q'
  K << 0, 0, 0, -kMp * kG * l;
  D << kBeq + Kb, 0, 0, kBp;
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d B = Eigen::Vector4d::Zero();
  A(0, 1) = 1;
  A(2, 3) = 1;
  const Eigen::Matrix2d Aq = -Minv * K, Av = -Minv * D;
  const Eigen::Vector2d Bq = Minv * Eigen::Vector2d(Kv, 0);
  const int row[2] = {1, 3}, q[2] = {0, 2}, v[2] = {1, 3};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      A(row[i], q[j]) = Aq(i, j);
      A(row[i], v[j]) = Av(i, j);
    }
    B(row[i]) = Bq(i);
  }
  return {A, B};
}

}  // namespace

TEST(Ip02, LinearizationMatchesTheTextbookVoltageInputModelWithBackEmf) {
  const CartPoleModel model = CartPoleModel::load(ip02());
  const auto ss = model.linearize();
  // Lagrange's equations about the upright with the manual's motor constants (textbook_model above).
  const auto [A, B] = textbook_model(kRm, kKt, kKm);
  EXPECT_LE((ss.A - A).norm(), 1e-5 * A.norm()) << "MuJoCo:\n" << ss.A << "\ntextbook:\n" << A;
  EXPECT_LE((ss.B - B).norm(), 1e-5 * B.norm()) << "MuJoCo:\n" << ss.B << "\ntextbook:\n" << B;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (A(i, j) != 0.0) EXPECT_NEAR(ss.A(i, j), A(i, j), 1e-5 * std::abs(A(i, j))) << "A(" << i << "," << j << ")";
  for (int i = 0; i < 4; ++i)
    if (B(i) != 0.0) EXPECT_NEAR(ss.B(i, 0), B(i), 1e-5 * std::abs(B(i))) << "B(" << i << ")";
}

TEST(Ip02, PresetParametersAreTheModelsAndTheForceInputIsRefusedWithItsReason) {
  const auto p = ipbench::plant::preset_parameters("ip02");
  const auto m = CartPoleModel::load(ip02()).parameters();
  EXPECT_DOUBLE_EQ(m.cart_mass_kg, p.cart_mass_kg);
  EXPECT_DOUBLE_EQ(m.pole_mass_kg, p.pole_mass_kg);
  EXPECT_NEAR(m.pole_inertia_kgm2, p.pole_inertia_kgm2, 1e-15);
  EXPECT_NEAR(m.pole_com_length_m, p.pole_com_length_m, 1e-15);
  EXPECT_DOUBLE_EQ(m.cart_damping_Nspm, p.cart_damping_Nspm);
  EXPECT_NEAR(m.gravity_mps2, p.gravity_mps2, 1e-12);
  // A motor with back-EMF has no one ctrl per newton: u [N] through it is refused, naming the way out.
  try {
    (void)CartPoleModel::load(ip02("force"));
    ADD_FAILURE() << "force input through a motor with back-EMF was accepted";
  } catch (const ipbench::plant::PlantError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.input: actuator"), std::string::npos) << e.what();
  }
}

// MuJoCo's frictionloss is a soft constraint: under a steady force below the friction level the cart creeps instead
// of standing still. Measured with MuJoCo 2.2.2's default solreffriction/solimpfriction on the IP02 (docs/plants.md):
// about 13 um/s under half the level with the model's solimpfriction (1.4 mm/s with MuJoCo's default); above the level it moves at (F - Fc) / (Beq + back-EMF).
TEST(Ip02, DryFrictionHoldsTheCartBelowItsLevelUpToTheDocumentedCreepAndIsCoulombAbove) {
  PlantOptions o = ip02();
  o.cart_friction_N = 2.0;
  const CartPoleModel model = CartPoleModel::load(o);
  const double below_V = 1.0 / kNewtonPerVolt;  // 1 N of motor force at rest
  const auto [v_below, x_below] = drive_locked(model, below_V, 5.0);
  EXPECT_LT(std::abs(x_below), 2e-4) << "creep over 5 s under half the friction level";
  EXPECT_LT(std::abs(v_below), 5e-5);
  const double above_V = 3.0 / kNewtonPerVolt;  // 3 N at rest: 1 N over the friction level
  const double v_above = drive_locked(model, above_V, 2.0).first;
  const double expected = (3.0 - 2.0) / (kBeq + kBackEmf_Nspm);
  EXPECT_NEAR(v_above, expected, 0.02 * expected);
  std::printf("creep below the friction level: %.3g m in 5 s (%.3g m/s at the end); above: %.6g m/s, Coulomb %.6g m/s\n",
              x_below, v_below, v_above, expected);
}

// plant.motor_resistance_factor f and plant.motor_constant_factor c against the motor equations: the gain
// Kg Kt / (Rm r) and the back-EMF Kg^2 Kt Km / (Rm r^2) with Rm x f and Kt = Km x c, read back from the mjModel; the
// linearization against the textbook model with those constants; the terminal speed under a constant voltage.
TEST(Ip02, MotorFactorsScaleTheGainAndBackEmfAsTheMotorEquationsSay) {
  struct Case {
    double f, c;
  };
  for (const Case k : {Case{2.0, 1.0}, Case{1.0, 1.5}, Case{1.3, 0.8}}) {
    PlantOptions o = ip02();
    o.motor_resistance_factor = k.f;
    o.motor_constant_factor = k.c;
    const CartPoleModel model = CartPoleModel::load(o);
    const int a = model.actuator_id();
    const double Rm = kRm * k.f, Kt = kKt * k.c, Km = kKm * k.c;
    const double gain = kKg * Kt / (Rm * kR), back_emf = kKg * kKg * Kt * Km / (Rm * kR * kR);
    EXPECT_NEAR(model.mj()->actuator_gainprm[10 * a], gain, 1e-12 * gain) << "f " << k.f << " c " << k.c;
    EXPECT_NEAR(model.mj()->actuator_biasprm[10 * a + 2], -back_emf, 1e-12 * back_emf) << "f " << k.f << " c " << k.c;
    // Against the nominal motor: gain x c / f, back-EMF x c^2 / f; the rotor (armature) unchanged.
    const CartPoleModel nominal = CartPoleModel::load(ip02());
    EXPECT_NEAR(model.mj()->actuator_gainprm[10 * a], nominal.mj()->actuator_gainprm[10 * a] * k.c / k.f, 1e-15);
    EXPECT_NEAR(model.mj()->actuator_biasprm[10 * a + 2], nominal.mj()->actuator_biasprm[10 * a + 2] * k.c * k.c / k.f,
                1e-14);
    EXPECT_EQ(model.mj()->dof_armature[model.slide_dof()], nominal.mj()->dof_armature[nominal.slide_dof()]);
    // The design model sees the changed motor: B per volt x c / f, the cart's damping Beq + back-EMF.
    const auto ss = model.linearize();
    const auto [A, B] = textbook_model(Rm, Kt, Km);
    EXPECT_LE((ss.A - A).norm(), 1e-5 * A.norm()) << "MuJoCo:\n" << ss.A << "\ntextbook:\n" << A;
    for (int i = 0; i < 4; ++i) {
      if (B(i) != 0.0) {
        EXPECT_NEAR(ss.B(i, 0), B(i), 1e-5 * std::abs(B(i))) << "B(" << i << ") f " << k.f << " c " << k.c;
      }
    }
    const auto nominal_ss = nominal.linearize();
    EXPECT_NEAR(ss.B(1, 0), nominal_ss.B(1, 0) * k.c / k.f, 1e-9 * std::abs(nominal_ss.B(1, 0)));
    EXPECT_NEAR(ss.B(3, 0), nominal_ss.B(3, 0) * k.c / k.f, 1e-9 * std::abs(nominal_ss.B(3, 0)));
    // The cart under 4 V reaches Kv V / (Beq + Kb) with the changed constants.
    const double terminal = gain * 4.0 / (kBeq + back_emf);
    EXPECT_NEAR(drive_locked(model, 4.0, 2.0).first, terminal, 1e-6 * terminal) << "f " << k.f << " c " << k.c;
  }
  // With factor 2 on the resistance, gain and velocity bias halve.
  PlantOptions o = ip02();
  o.motor_resistance_factor = 2.0;
  const CartPoleModel hot = CartPoleModel::load(o), nominal = CartPoleModel::load(ip02());
  const int a = hot.actuator_id();
  EXPECT_DOUBLE_EQ(hot.mj()->actuator_gainprm[10 * a], 0.5 * nominal.mj()->actuator_gainprm[10 * a]);
  EXPECT_DOUBLE_EQ(hot.mj()->actuator_biasprm[10 * a + 2], 0.5 * nominal.mj()->actuator_biasprm[10 * a + 2]);
}

TEST(Ip02, MotorFactorsNeedADcMotorAndArePositiveAndFinite) {
  auto error_of = [](const PlantOptions& o) -> std::string {
    try {
      (void)CartPoleModel::load(o);
    } catch (const ipbench::plant::PlantError& e) {
      return e.what();
    }
    return "";
  };
  // No actuator (the built-in model driven by a force): nothing to scale.
  PlantOptions force;
  force.motor_resistance_factor = 2.0;
  EXPECT_NE(error_of(force).find("plant.motor_resistance_factor = 2: needs plant.actuator"), std::string::npos)
      << error_of(force);
  // A force motor (dm_control's: fixed gain, no bias) is not a DC motor with back-EMF.
  PlantOptions motor;
  motor.model_path = std::string(IPBENCH_MODELS_DIR) + "/third_party/dm_control/cartpole.xml";
  motor.slide_joint = "slider";
  motor.hinge_joint = "hinge_1";
  motor.hinge_sign = -1;
  motor.actuator = "slide";
  motor.motor_constant_factor = 1.5;
  const std::string m = error_of(motor);
  EXPECT_NE(m.find("plant.motor_constant_factor = 1.5: needs plant.actuator 'slide' to be a DC motor"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  motor.motor_constant_factor = 1.0;
  EXPECT_EQ(error_of(motor), "") << "1 is no change";
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    PlantOptions o = ip02();
    o.motor_resistance_factor = bad;
    EXPECT_NE(error_of(o).find("motor_resistance_factor"), std::string::npos) << bad << ": " << error_of(o);
  }
}
