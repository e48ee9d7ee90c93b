// The tunables of `ipbench tune`: parsing (one-line errors naming file and line), the unit-box maps, writing values
// into a block, and every built-in controller's declared space against its own defaults on both presets.
#include <gtest/gtest.h>

#include <cmath>

#include "host/catalog.hpp"
#include "engine/experiment.hpp"
#include "sim/scenario.hpp"
#include "tune/tunables.hpp"

using namespace ipbench;
using namespace ipbench::tune;

namespace {

std::vector<Tunable> parse(const std::string& text) {
  return parse_tunables(load_yaml_string(text, "t.yaml")["tunables"], "t.yaml");
}

std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Tunables, ParsesKeysRangesScalesAndAlso) {
  const auto t = parse(R"(
tunables:
  - {key: theta_loop.kp, range: [0.1, 1000], scale: log}
  - {key: laguerre.N, range: [2, 12], type: integer}
  - {key: poles.0.1, range: [0.01, 50], scale: log, also: [{key: poles.1.1, factor: -1}]}
)");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].path.size(), 2u);
  EXPECT_TRUE(t[0].log_scale);
  EXPECT_FALSE(t[1].log_scale);
  EXPECT_TRUE(t[1].integer);
  ASSERT_EQ(t[2].path.size(), 3u);
  EXPECT_EQ(t[2].path[1].index, 0);
  EXPECT_EQ(t[2].path[2].index, 1);
  ASSERT_EQ(t[2].also.size(), 1u);
  EXPECT_EQ(t[2].also[0].second, -1.0);
}

TEST(Tunables, BadEntriesAreOneLineErrorsWithFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"tunables:\n  - {key: a, range: [1, 0]}\n", "t.yaml:2: tunables: a.range: expected finite MIN < MAX"},
      {"tunables:\n  - {key: a, range: [-1, 1], scale: log}\n", "a log scale needs a range of one sign"},
      {"tunables:\n  - {key: a, range: [1, 2], scale: cubic}\n", "expected log or linear"},
      {"tunables:\n  - {key: a, range: [1, 2], type: complex}\n", "expected real or integer"},
      {"tunables:\n  - {key: a, range: [1, 2], step: 3}\n", "unknown key 'step'"},
      {"tunables:\n  - {key: a}\n", "expected {key: PATH, range: [MIN, MAX]"},
      {"tunables:\n  - {key: a, range: [1, x]}\n", "expected a number, got 'x'"},
      {"tunables:\n  - {key: a, range: [1, 2]}\n  - {key: a, range: [1, 3]}\n", "t.yaml:3: tunables: key 'a' is listed twice"},
      {"tunables: {key: a}\n", "expected a list"},
      {"tunables:\n  - {key: a..b, range: [1, 2]}\n", "expected dotted names"},
  };
  for (const auto& [text, want] : bad) {
    const std::string e = parse_error(text);
    EXPECT_NE(e.find(want), std::string::npos) << text << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(Tunables, UnitBoxMapsAreInverseAndLogarithmic) {
  Tunable lin{"a", {}, -2.0, 6.0, false, false, {}, {}};
  Tunable lg{"b", {}, 1e-3, 1e3, true, false, {}, {}};
  Tunable neg{"c", {}, -100.0, -0.1, true, false, {}, {}};
  Tunable integer{"d", {}, 2.0, 12.0, false, true, {}, {}};
  EXPECT_DOUBLE_EQ(from_unit(lin, 0.25), 0.0);
  EXPECT_NEAR(from_unit(lg, 0.5), 1.0, 1e-12);       // the geometric middle
  EXPECT_NEAR(from_unit(lg, 0.75), std::pow(10.0, 1.5), 1e-9);   // -3 + 0.75 x 6 decades
  EXPECT_NEAR(from_unit(neg, 0.0), -100.0, 1e-12);
  EXPECT_NEAR(from_unit(neg, 1.0), -0.1, 1e-12);
  EXPECT_NEAR(from_unit(neg, 0.5), -std::sqrt(10.0), 1e-12);  // log of the magnitude
  EXPECT_EQ(from_unit(integer, 0.33), 5.0);                   // 2 + 0.33 x 10 = 5.3, rounded
  for (double v : {-1.5, 0.0, 5.9}) EXPECT_NEAR(from_unit(lin, to_unit(lin, v)), v, 1e-12);
  for (double v : {2e-3, 0.7, 900.0}) EXPECT_NEAR(from_unit(lg, to_unit(lg, v)), v, 1e-9 * v);
  for (double v : {-50.0, -0.2}) EXPECT_NEAR(from_unit(neg, to_unit(neg, v)), v, 1e-9 * std::abs(v));
  // Out of range (a default of 0 on a log scale): clamped to the box.
  EXPECT_EQ(to_unit(lg, 0.0), 0.0);
  EXPECT_EQ(to_unit(lg, 1e9), 1.0);
}

TEST(Tunables, WithValuesWritesThePathAndItsAlsoKeysOnly) {
  const YAML::Node block = load_yaml_string("{Q: {diag: [1, 2, 3, 4]}, poles: [[-1, 2], [-1, -2]], R: 7, N: 4}", "b");
  const auto t = parse(R"(
tunables:
  - {key: Q.diag.2, range: [0.1, 10], scale: log}
  - {key: poles.0.1, range: [0.01, 50], scale: log, also: [{key: poles.1.1, factor: -1}]}
  - {key: N, range: [2, 12], type: integer}
)");
  EXPECT_EQ(read_value(block, t[0], "b"), 3.0);
  const YAML::Node out = with_values(block, t, {5.5, 3.0, 7.4});
  EXPECT_EQ(out["Q"]["diag"][2].as<double>(), 5.5);
  EXPECT_EQ(out["Q"]["diag"][0].as<double>(), 1.0);
  EXPECT_EQ(out["poles"][0][1].as<double>(), 3.0);
  EXPECT_EQ(out["poles"][1][1].as<double>(), -3.0);
  EXPECT_EQ(out["poles"][1][0].as<double>(), -1.0);
  EXPECT_EQ(out["N"].as<int>(), 7);
  EXPECT_EQ(out["R"].as<double>(), 7.0);
  EXPECT_EQ(block["Q"]["diag"][2].as<double>(), 3.0);  // the input block is untouched
  const auto missing = parse("tunables:\n  - {key: Q.offdiag.1, range: [1, 2]}\n");
  try {
    read_value(block, missing[0], "lqr.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lqr.yaml: tunables: Q.offdiag.1: no such number"), std::string::npos) << e.what();
  }
}

// Every built-in declares tunables that exist in its defaults on both presets, inside or (for weights that default
// to 0 on a log scale) below their range, and a block written back at the default values designs the same controller.
TEST(Tunables, EveryBuiltInDeclaresASpaceThatFitsItsDefaults) {
  const engine::Catalog catalog = host::controller_catalog({});
  for (const ControllerFactory& f : catalog) {
    const auto tunables = controller_tunables(f);
    EXPECT_GE(tunables.size(), 4u) << f.name;
    for (const std::string preset : {"paper", "ctms"}) {
      const YAML::Node defaults = engine::controller_defaults(f, preset);
      EXPECT_FALSE(defaults["tunables"]) << f.name << ": tunables must not reach the block";
      std::vector<double> values;
      for (const Tunable& t : tunables) {
        const double v = read_value(defaults, t, f.default_source);
        EXPECT_LE(v, t.max) << f.name << " " << t.key;
        EXPECT_TRUE(v >= t.min || (t.log_scale && v == 0.0)) << f.name << " " << t.key << " = " << v;
        values.push_back(v);
      }
      sim::ScenarioOverrides o;
      o.preset = preset;
      o.controllers = {f.name};
      const engine::Experiment ex = host::prepare_experiment(
          sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o), {},
          engine::ConfigureWhen::later);
      const engine::ConfiguredController a = ex.configure({f.name, f.name, YAML::Node()});
      const engine::ConfiguredController b = ex.configure({f.name, f.name, with_values(defaults, tunables, values)});
      const auto ga = a.controller->design_report().gains, gb = b.controller->design_report().gains;
      ASSERT_EQ(ga.size(), gb.size()) << f.name;
      for (std::size_t i = 0; i < ga.size(); ++i) EXPECT_TRUE(ga[i].second.isApprox(gb[i].second, 1e-12)) << f.name << " " << ga[i].first;
    }
  }
}
