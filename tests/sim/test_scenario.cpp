// Scenario parsing: defaults, presets, overrides and the errors a user meets.
#include <gtest/gtest.h>

#include "test_helpers.hpp"

using namespace ipbench;
using ipbench::test::scenario_from;

namespace {
std::string error_of(const std::string& yaml, sim::ScenarioOverrides o = {}) {
  try {
    scenario_from(yaml, o, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, DefaultsAreFilledAndEchoed) {
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml);
  EXPECT_EQ(s.preset, "paper");
  EXPECT_EQ(s.design_model, "analytic");
  EXPECT_DOUBLE_EQ(*s.plant.pole_inertia_kgm2, 0.3);
  EXPECT_DOUBLE_EQ(s.control_period_s, 0.01);
  ASSERT_EQ(s.sensors.noise_std.size(), 2u);
  EXPECT_DOUBLE_EQ(s.sensors.noise_std[0], 0.01 * 0.1);   // 1 % of the x full scale
  EXPECT_DOUBLE_EQ(s.sensors.noise_std[1], 0.01 * 0.05);  // 1 % of the theta full scale
  EXPECT_DOUBLE_EQ(s.resolved["plant"]["timestep_s"].as<double>(), 0.001);
  EXPECT_EQ(s.resolved["plant"]["integrator"].as<std::string>(), "RK4");
  EXPECT_DOUBLE_EQ(s.resolved["failure"]["max_abs_theta_rad"].as<double>(), 0.8);
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].type, "lqr");
}

TEST(Scenario, PresetOverrideAndSet) {
  sim::ScenarioOverrides o;
  o.preset = "ctms";
  o.set = {"plant.cart_mass_kg=0.7"};
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, o);
  EXPECT_EQ(s.preset, "ctms");
  EXPECT_DOUBLE_EQ(*s.plant.pole_inertia_kgm2, 0.006);
  EXPECT_DOUBLE_EQ(*s.plant.cart_mass_kg, 0.7);
}

TEST(Scenario, ControllerSelectionAddsUnknownNamesWithDefaults) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr", "other"};
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, o);
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[1].type, "other");
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  EXPECT_NE(error_of("name: t\nplant: {pole_mass_kg: -0.2}\ncontrollers: {lqr: {}}\n")
                .find("bad.yaml:2: plant.pole_mass_kg: expected a number > 0, got '-0.2'"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndurration_s: 3\ncontrollers: {lqr: {}}\n").find("bad.yaml:2: durration_s: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ncontrol: {period_s: 0.0015}\ncontrollers: {lqr: {}}\n")
                .find("control.period_s: expected a whole multiple of plant.timestep_s"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\nsensors: {outputs: [x, phi]}\ncontrollers: {lqr: {}}\n").find("sensors.outputs"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\nplant: {model: nothere.xml}\ncontrollers: {lqr: {}}\n").find("plant.model"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\n").find("controllers: expected at least one controller"), std::string::npos);
  EXPECT_NE(error_of("name: t\ncontrollers: [lqr]\n").find("controllers: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2\n").find("bad.yaml:1: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("name: t\nsensors: {noise_percent: 1, noise_std: {x: 0.1}}\ncontrollers: {lqr: {}}\n")
                .find("either noise_percent or noise_std"),
            std::string::npos);
  sim::ScenarioOverrides o;
  o.set = {"plant.pole_mass_kg=heavy"};
  EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\n", o).find("--set plant.pole_mass_kg: expected a number"),
            std::string::npos);
}

TEST(Scenario, ReferenceSignals) {
  auto ref = [](const std::string& r) { return scenario_from("name: t\ncontrollers: {lqr: {}}\nreference: " + r + "\n").reference; };
  // A bare x_m is the constant reference of earlier scenarios.
  const sim::Reference c = ref("{x_m: 0.3}");
  EXPECT_EQ(c.type, sim::Reference::Type::constant);
  EXPECT_DOUBLE_EQ(c.at(0.0), 0.3);
  EXPECT_DOUBLE_EQ(c.at(5.0), 0.3);
  const sim::Reference s = ref("{type: step, x_m: 0.2, start_s: 1}");
  EXPECT_DOUBLE_EQ(s.at(0.999), 0.0);
  EXPECT_DOUBLE_EQ(s.at(1.0), 0.2);
  const sim::Reference w = ref("{type: sine, amplitude_m: 0.1, frequency_Hz: 0.5, offset_m: 0.05, start_s: 1}");
  EXPECT_DOUBLE_EQ(w.at(0.5), 0.05);
  EXPECT_NEAR(w.at(1.5), 0.05 + 0.1, 1e-12);  // a quarter period after the start
  EXPECT_NEAR(w.at(2.5), 0.05 - 0.1, 1e-12);
  const sim::Reference q = ref("{type: square, amplitude_m: 0.1, frequency_Hz: 0.25, start_s: 1}");
  EXPECT_DOUBLE_EQ(q.at(0.9), 0.0);
  EXPECT_DOUBLE_EQ(q.at(1.0), 0.1);
  EXPECT_DOUBLE_EQ(q.at(2.9), 0.1);
  EXPECT_DOUBLE_EQ(q.at(3.1), -0.1);
  EXPECT_DOUBLE_EQ(q.at(5.1), 0.1);
  EXPECT_NE(q.describe().find("square"), std::string::npos);
  EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\nreference: {type: ramp}\n").find("reference.type"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\nreference: {type: sine, amplitude_m: 0.1}\n")
                .find("reference.frequency_Hz"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\nreference: {type: step, x_m: 0.1, amplitude_m: 1}\n")
                .find("amplitude_m"),
            std::string::npos);
}
