// Scenario parsing: defaults, presets, overrides and the errors a user meets.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/experiment.hpp"
#include "sim/simulation.hpp"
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

TEST(Scenario, DuplicateKeyIsAnErrorNamingFileKeyAndBothLines) {
  auto file_error = [](const std::string& yaml) {
    const std::string path = testing::TempDir() + "/dup.yaml";
    std::ofstream(path) << yaml;
    try {
      sim::load_scenario(path, {});
    } catch (const ConfigError& e) {
      return std::make_pair(path, std::string(e.what()));
    }
    return std::make_pair(path, std::string());
  };
  const auto [path, top] = file_error("name: t\nduration_s: 3\ncontrollers: {lqr: {}}\nduration_s: 4\n");
  EXPECT_EQ(top, path + ":4: duration_s: duplicate key (first at line 2)");
  const auto [path2, nested] =
      file_error("name: t\ncontrollers:\n  lqr: {}\ndisturbances:\n  - type: pulse\n    start_s: 1\n    duration_s: 0.1\n"
                 "    amplitude_N: 1\n    start_s: 2\n");
  EXPECT_EQ(nested, path2 + ":9: disturbances[0].start_s: duplicate key (first at line 6)");
  const auto [path3, controller] = file_error("name: t\ncontrollers:\n  lqr: {R: 1, R: 2}\n");
  EXPECT_EQ(controller, path3 + ":3: controllers.lqr.R: duplicate key (first at line 3)");
}

TEST(Scenario, NonFiniteNumbersAreRejectedWhereInfinityMeansNothing) {
  const std::string head = "name: t\ncontrollers: {lqr: {}}\n";
  // Disturbance amplitudes, intensities, durations and times: .inf, -.inf and .nan all refused, one line each.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"disturbances: [{type: pulse, start_s: 1, duration_s: 0.1, amplitude_N: .inf}]",
       "bad.yaml:3: disturbances[0].amplitude_N: expected a finite number, got '.inf'"},
      {"disturbances: [{type: pulse, start_s: 1, duration_s: 0.1, amplitude_N: -.inf}]",
       "bad.yaml:3: disturbances[0].amplitude_N: expected a finite number, got '-.inf'"},
      {"disturbances: [{type: pulse, start_s: 1, duration_s: 0.1, amplitude_N: .nan}]",
       "bad.yaml:3: disturbances[0].amplitude_N: expected a finite number, got '.nan'"},
      {"disturbances: [{type: pulse, start_s: 1, duration_s: .inf, amplitude_N: 1}]",
       "bad.yaml:3: disturbances[0].duration_s: expected a finite number > 0, got '.inf'"},
      {"disturbances: [{type: step, start_s: .inf, amplitude_N: 1}]",
       "bad.yaml:3: disturbances[0].start_s: expected a finite number >= 0, got '.inf'"},
      {"disturbances: [{type: impulse, time_s: 1, impulse_Ns: .nan}]",
       "bad.yaml:3: disturbances[0].impulse_Ns: expected a finite number, got '.nan'"},
      {"disturbances: [{type: sine, amplitude_N: .inf, frequency_Hz: 1}]",
       "bad.yaml:3: disturbances[0].amplitude_N: expected a finite number, got '.inf'"},
      {"disturbances: [{type: sine, amplitude_N: 1, frequency_Hz: .inf}]",
       "bad.yaml:3: disturbances[0].frequency_Hz: expected a finite number > 0, got '.inf'"},
      {"disturbances: [{type: stochastic, intensity_N2ps: .inf}]",
       "bad.yaml:3: disturbances[0].intensity_N2ps: expected a finite number > 0, got '.inf'"},
      {"disturbances: [{type: stochastic, intensity_N2ps: .nan}]",
       "bad.yaml:3: disturbances[0].intensity_N2ps: expected a finite number > 0, got '.nan'"},
      {"disturbances: [{type: stochastic, intensity_N2ps: 0.1, sample_time_s: .inf}]",
       "bad.yaml:3: disturbances[0].sample_time_s: expected a finite number > 0, got '.inf'"},
      // Other keys where infinity has no meaning.
      {"plant: {cart_mass_kg: .inf}", "bad.yaml:3: plant.cart_mass_kg: expected a finite number > 0, got '.inf'"},
      {"plant: {initial_state: {theta: .nan}}", "bad.yaml:3: plant.initial_state.theta: expected a finite number"},
      {"sensors: {full_scale: {x: .inf}}", "bad.yaml:3: sensors.full_scale.x: expected a finite number > 0"},
      {"sensors: {noise_std: {x: .inf, theta: 0}}", "bad.yaml:3: sensors.noise_std.x: expected a finite number >= 0"},
      {"failure: {rail_margin_m: .inf}", "bad.yaml:3: failure.rail_margin_m: expected a finite number >= 0"},
      {"metrics: {band_floor_rad: .inf}", "bad.yaml:3: metrics.band_floor_rad: expected a finite number >= 0"},
      {"reference: {x_m: .inf}", "bad.yaml:3: reference.x_m: expected a finite number, got '.inf'"},
      {"output: {trace_period_s: .inf}", "bad.yaml:3: output.trace_period_s: expected a finite number > 0"},
      {"duration_s: .nan", "bad.yaml:3: duration_s: expected a finite number in [0, 3600], got '.nan'"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string msg = error_of(head + yaml + "\n");
    EXPECT_NE(msg.find(expected), std::string::npos) << yaml << "\n  got: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // Documented infinities keep working: an unsaturated actuator and a term that lasts to the run's end.
  const sim::Scenario s = scenario_from(head +
                                        "control: {u_max: .inf}\n"
                                        "disturbances: [{type: sine, amplitude_N: 1, frequency_Hz: 1, end_s: .inf},\n"
                                        "  {type: stochastic, intensity_N2ps: 0.1, end_s: .inf}]\n");
  EXPECT_TRUE(std::isinf(s.u_max_N));
  ASSERT_EQ(s.disturbances.items().size(), 2u);
  EXPECT_TRUE(std::isinf(s.disturbances.items()[0].end_s));
  EXPECT_TRUE(std::isinf(s.disturbances.items()[1].end_s));
  EXPECT_TRUE(std::isfinite(s.disturbances.force_N(3.0)));
}

// The harness's memory for one run (trace and metrics, sim::run_memory_bytes) is sized when the scenario is loaded:
// over control.trace_memory_MiB is bad input, one line naming duration_s, plant.timestep_s and the limit with the
// numbers, not an allocation of gigabytes or a run that fails late as the controller's fault.
TEST(Scenario, ARunWhoseTraceOutgrowsTraceMemoryIsRefusedAtLoad) {
  const std::string yaml = "name: long\nduration_s: 1200\ncontrollers: {lqr: {}}\n";
  const sim::Scenario s = scenario_from(yaml, {}, "long.yaml");  // the default (2048 MiB) takes it
  EXPECT_DOUBLE_EQ(s.limits.trace_memory_MiB, 2048.0);
  EXPECT_DOUBLE_EQ(s.resolved["control"]["trace_memory_MiB"].as<double>(), 2048.0);
  EXPECT_EQ(sim::run_steps(s.duration_s, *s.plant.timestep_s), 1200000u);
  EXPECT_EQ(sim::run_memory_bytes(s), 3u * 1200000u * (10u + 6u) * 8u);  // 440 MiB
  const std::string expected =
      ": 1200 s at plant.timestep_s = 0.001 s is 1200000 trace rows; their trace and metrics need 440 MiB, "
      "over control.trace_memory_MiB = 256 MiB (shorten duration_s, raise plant.timestep_s or raise "
      "control.trace_memory_MiB)";
  // A lower limit refuses what the default takes, from the file or from --set.
  EXPECT_EQ(error_of("name: long\nduration_s: 1200\ncontrol: {trace_memory_MiB: 256}\ncontrollers: {lqr: {}}\n"),
            "bad.yaml:2: duration_s" + expected);
  sim::ScenarioOverrides o;
  o.set = {"control.trace_memory_MiB=256"};
  EXPECT_EQ(error_of(yaml, o), "bad.yaml:2: duration_s" + expected);
  o.set = {"duration_s=1200", "control.trace_memory_MiB=256"};
  EXPECT_EQ(error_of("name: long\ncontrollers: {lqr: {}}\n", o), "--set duration_s" + expected);
  // A physics step of 10 us over the longest duration: 360 million rows, refused by the default in milliseconds.
  const std::string fine = error_of("duration_s: 3600\nplant: {timestep_s: 1.0e-5}\ncontrollers: {lqr: {}}\n");
  EXPECT_EQ(fine.rfind("bad.yaml:1: duration_s: 3600 s at plant.timestep_s = 1e-05 s is 360000000 trace rows; ", 0), 0u)
      << fine;
  EXPECT_NE(fine.find("need 131836 MiB, over control.trace_memory_MiB = 2048 MiB"), std::string::npos) << fine;
  // Whatever runs at the default physics step fits the default: the longest duration with all four outputs.
  const sim::Scenario longest =
      scenario_from("duration_s: 3600\nsensors: {outputs: [x, x_dot, theta, theta_dot]}\ncontrollers: {lqr: {}}\n");
  EXPECT_LT(static_cast<double>(sim::run_memory_bytes(longest)) / 1048576.0, 2048.0);
  // The trace is kept at the physics rate: output.trace_period_s thins trace.csv, not the memory.
  const sim::Scenario thinned = scenario_from("duration_s: 1200\noutput: {trace_period_s: 1.0}\ncontrollers: {lqr: {}}\n");
  EXPECT_EQ(sim::run_memory_bytes(thinned), sim::run_memory_bytes(s));
  EXPECT_NE(error_of("control: {trace_memory_MiB: 0}\ncontrollers: {lqr: {}}\n").find("control.trace_memory_MiB: expected"),
            std::string::npos);
}

TEST(Scenario, MotorFactorsReachTheDesignModelAndNeedAMotor) {
  // The IP02 preset: the design model (a linearization of the loaded mjModel) sees the changed motor, B per volt
  // x c / f, as the motor's gain Kg Kt / (Rm r) says.
  auto design_B = [](const std::vector<std::string>& sets) {
    sim::ScenarioOverrides o;
    o.preset = "ip02";
    o.set = sets;
    return engine::Experiment::plant_only(scenario_from(ipbench::test::kImpulseYaml, o)).context().plant.B;
  };
  const Eigen::MatrixXd nominal = design_B({});
  const Eigen::MatrixXd changed = design_B({"plant.motor_resistance_factor=2", "plant.motor_constant_factor=1.5"});
  for (int i : {1, 3}) EXPECT_NEAR(changed(i, 0), nominal(i, 0) * 1.5 / 2.0, 1e-9 * std::abs(nominal(i, 0))) << i;
  sim::ScenarioOverrides echo;
  echo.preset = "ip02";
  echo.set = {"plant.motor_constant_factor=1.5"};
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, echo);
  EXPECT_EQ(s.resolved["plant"]["motor_constant_factor"].as<double>(), 1.5);
  EXPECT_EQ(s.resolved["plant"]["motor_resistance_factor"].as<double>(), 1.0);
  // Without plant.actuator there is no motor: refused with the file, line and key.
  EXPECT_EQ(error_of("name: t\nplant:\n  preset: paper\n  motor_resistance_factor: 2\ncontrollers: {lqr: {}}\n"),
            "bad.yaml:4: plant.motor_resistance_factor: expected 1 without plant.actuator: it scales the motor behind the "
            "actuator (e.g. plant.preset ip02), and u drives none here, got '2'");
  sim::ScenarioOverrides o;
  o.set = {"plant.motor_constant_factor=0.5"};
  EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\n", o).find("--set plant.motor_constant_factor: expected 1 without"),
            std::string::npos);
  for (const std::string bad : {"0", "-1", ".inf", "strong"}) {
    o.set = {"plant.motor_constant_factor=" + bad};
    o.preset = "ip02";
    EXPECT_NE(error_of("name: t\ncontrollers: {lqr: {}}\n", o).find("--set plant.motor_constant_factor: expected a"),
              std::string::npos)
        << bad;
  }
  // A force motor (dm_control's, no back-EMF) is not one: refused when the model is loaded, naming the key.
  sim::ScenarioOverrides dm;
  dm.controllers = {"lqr"};
  dm.set = {"plant.motor_resistance_factor=2"};
  try {
    (void)engine::Experiment::plant_only(
        sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/dm_control_cartpole.yaml", dm));
    ADD_FAILURE() << "a factor on a force motor was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dm_control_cartpole.yaml: plant: "), std::string::npos) << m;
    EXPECT_NE(m.find("plant.motor_resistance_factor = 2: needs plant.actuator 'slide' to be a DC motor"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}
