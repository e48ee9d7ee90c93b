// Scenarios on the foreign models of models/third_party: plant.actuator from the scenario to the loop (ctrl, the
// saturation it adds, its errors) and the plant facts the outputs report.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiment.hpp"
#include "test_helpers.hpp"

using namespace ipbench;

namespace {

const std::string kDmControl = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/dm_control_cartpole.yaml";
const std::string kGymnasium = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/gymnasium_inverted_pendulum.yaml";

sim::ScenarioOverrides only(const std::string& controller, std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.controllers = {controller};
  o.set = std::move(sets);
  return o;
}

// Runs fn, expects a ConfigError whose one-line message contains every one of needles.
template <class Fn>
void expect_config_error(Fn fn, const std::vector<std::string>& needles) {
  try {
    fn();
    ADD_FAILURE() << "no ConfigError thrown";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
  }
}

TEST(ActuatorKey, DefaultIsNoneAndResolvesToNull) {
  const sim::Scenario s = test::scenario_from(test::kImpulseYaml);
  EXPECT_FALSE(s.plant.actuator.has_value());
  ASSERT_TRUE(s.resolved["plant"]["actuator"].IsDefined());
  EXPECT_TRUE(s.resolved["plant"]["actuator"].IsNull());
  const engine::Experiment ex = engine::Experiment::plant_only(s);
  EXPECT_EQ(ex.model().actuator_id(), -1);
  EXPECT_EQ(sim::effective_u_max_N(ex.scenario(), ex.model()), INFINITY);
}

TEST(ActuatorKey, ShippedScenariosUseTheirMotorsAndTheSmallerBoundWins) {
  const sim::Scenario dm = sim::load_scenario(kDmControl, only("lqr"));
  ASSERT_TRUE(dm.plant.actuator.has_value());
  EXPECT_EQ(*dm.plant.actuator, "slide");
  EXPECT_EQ(dm.resolved["plant"]["actuator"].as<std::string>(), "slide");
  EXPECT_EQ(dm.u_max_N, INFINITY);  // control.u_max as written; the actuator's bound comes with the model
  const auto ex = test::prepare_file(kDmControl, only("lqr"));
  EXPECT_EQ(sim::effective_u_max_N(ex->scenario(), ex->model()), 10.0);
  EXPECT_EQ(ex->context().u_max_N, 10.0);  // designs see the loop's saturation
  EXPECT_EQ(sim::effective_u_max_N(test::prepare_file(kDmControl, only("lqr", {"control.u_max=4"}))->scenario(),
                                   ex->model()),
            4.0);
  const auto wide = test::prepare_file(kDmControl, only("lqr", {"control.u_max=25"}));
  EXPECT_EQ(wide->context().u_max_N, 10.0);
  const auto gym = test::prepare_file(kGymnasium, only("lqr"));
  EXPECT_EQ(gym->context().u_max_N, 300.0);
  // The design report says where theta is measured from and what limits u.
  const nlohmann::json design = test::design_json(test::first_controller(gym));
  EXPECT_NEAR(design["plant"]["upright_hinge_qpos_rad"].get<double>(), -std::atan2(0.0005, 0.3), 1e-12);
  EXPECT_EQ(design["plant"]["actuator"], "slide");
  EXPECT_EQ(design["plant"]["u_max"].get<double>(), 300.0);
  const nlohmann::json builtin = outputs::plant_json(test::scenario_from(test::kImpulseYaml),
                                                 engine::Experiment::plant_only(test::scenario_from(test::kImpulseYaml)).model());
  EXPECT_EQ(builtin["upright_hinge_qpos_rad"].get<double>(), 0.0);
  EXPECT_TRUE(builtin["actuator"].is_null());
  EXPECT_TRUE(builtin["u_max"].is_null());
}

TEST(ActuatorKey, ClosedLoopThroughTheMotorEqualsTheForcePathWithItsBound) {
  // dm_control's motor: gear 10, ctrlrange -1..1. The same loop with u as a force on the slide dof and
  // control.u_max = 10 must give the same run; a 9 N pulse makes LQR ask for more than 10 N, so the bound binds.
  const std::vector<std::string> pulse = {"disturbances=[{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 9}]"};
  std::vector<std::string> force_sets = pulse;
  force_sets.push_back("plant.actuator=~");
  force_sets.push_back("control.u_max=10");
  const auto motor = test::prepare_file(kDmControl, only("lqr", pulse));
  const auto force = test::prepare_file(kDmControl, only("lqr", force_sets));
  EXPECT_GE(motor->model().actuator_id(), 0);
  EXPECT_EQ(force->model().actuator_id(), -1);
  const sim::RunResult a = motor->run(0), b = force->run(0);
  ASSERT_EQ(a.rows, b.rows);
  ASSERT_EQ(a.columns, b.columns);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.data.size(); ++i) worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(a.metrics.max_abs_u, 10.0);  // saturated by the actuator's bound
  EXPECT_EQ(a.failure, sim::FailureReason::none) << a.failure_detail;
}

TEST(ActuatorKey, BadNamesAreOneLineErrorsNamingTheKey) {
  expect_config_error([] { test::prepare_file(kDmControl, only("lqr", {"plant.actuator=nope"})); },
                      {"dm_control_cartpole.yaml: plant: ", "cartpole.xml: plant.actuator: no actuator named 'nope'",
                       "(actuators in the model: slide)"});
  expect_config_error([] { sim::load_scenario(kDmControl, only("lqr", {"plant.actuator=''"})); },
                      {"plant.actuator: expected the name of an actuator of the MJCF, or ~ for none"});
  expect_config_error([] { sim::load_scenario(kDmControl, only("lqr", {"plant.actuator=[slide]"})); },
                      {"plant.actuator: expected a string"});
  expect_config_error([] { test::prepare_yaml(test::kImpulseYaml, "t.yaml", only("lqr", {"plant.actuator=slide"})); },
                      {"t.yaml: plant: ", "plant.actuator: no actuator named 'slide' (actuators in the model: none)"});
}

}  // namespace
