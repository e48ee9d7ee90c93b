// The metric descriptors (src/sim/metric_descriptors.hpp): each reads the field it names, metrics.json holds
// exactly them, and docs/metrics.md lists exactly them (between its "metric-descriptors" markers; on a mismatch the
// test prints the table as it should read).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "outputs/writers.hpp"
#include "sim/metric_descriptors.hpp"

using namespace ipbench;
using sim::MetricId;
using sim::MetricValue;

namespace {

// A run whose every field has its own value, so a descriptor reading the wrong field is seen.
sim::RunResult hand_built_run() {
  sim::RunResult r;
  r.rows = 10;
  sim::Metrics& m = r.metrics;
  m.settled = true;
  m.settling_time_s = 1.25;
  m.settling_band_rad = 0.002;
  m.overshoot_rad = 0.031;
  m.undershoot_rad = 0.012;
  m.steady_state_error_rad = 4e-4;
  m.steady_state_error_x_m = 5e-3;
  m.max_abs_theta_rad = 0.032;
  m.max_abs_x_m = 0.07;
  m.max_abs_u = 2.5;
  m.control_energy = 0.9;
  m.total_variation_u = 11.0;
  m.step_cost_ns = 123.0;
  r.failure = sim::FailureReason::rail_end;
  r.failure_time_s = 4.5;
  r.failure_detail = "x = 0.3 m";
  return r;
}

// What each metric of hand_built_run() must read, written out here by hand.
std::map<std::string, MetricValue> expected_values() {
  return {{"settled", true},
          {"settling_time_s", 1.25},
          {"settling_band_rad", 0.002},
          {"overshoot_rad", 0.031},
          {"undershoot_rad", 0.012},
          {"steady_state_error_rad", 4e-4},
          {"steady_state_error_x_m", 5e-3},
          {"max_abs_theta_rad", 0.032},
          {"max_abs_x_m", 0.07},
          {"max_abs_u", 2.5},
          {"control_energy", 0.9},
          {"total_variation_u", 11.0},
          {"failed", true},
          {"failure_reason", std::string("rail_end")},
          {"failure_time_s", 4.5},
          {"failure_detail", std::string("x = 0.3 m")}};
}

std::string shown(const MetricValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "null";
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) return std::to_string(*d);
  return "\"" + std::get<std::string>(v) + "\"";
}

std::string docs_table() {
  std::string t = "| key in metrics.json | unit | meaning |\n|---|---|---|\n";
  for (const auto& d : sim::metric_descriptors())
    t += "| `" + std::string(d.name) + "` | " +
         (d.unit.empty() ? std::string("-")
                         : d.input_power ? sim::metric_unit(d, "N") + " or " + sim::metric_unit(d, "V") : std::string(d.unit)) +
         " | " +
         std::string(d.meaning) + " |\n";
  return t;
}

// The lines between <!-- metric-descriptors:begin --> and <!-- metric-descriptors:end --> of docs/metrics.md.
std::string documented_table(bool* found) {
  std::ifstream in(std::string(IPBENCH_SOURCE_DIR) + "/docs/metrics.md");
  std::string out;
  bool inside = false;
  *found = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- metric-descriptors:end") != std::string::npos) inside = false;
    if (inside) out += line + "\n";
    if (line.find("<!-- metric-descriptors:begin") != std::string::npos) inside = *found = true;
  }
  return out;
}

}  // namespace

TEST(MetricDescriptors, EachReadsTheFieldItNames) {
  const sim::RunResult r = hand_built_run();
  const auto expected = expected_values();
  ASSERT_EQ(sim::metric_descriptors().size(), expected.size());
  for (const auto& d : sim::metric_descriptors()) {
    const auto it = expected.find(std::string(d.name));
    ASSERT_NE(it, expected.end()) << d.name << ": a descriptor this test does not know";
    EXPECT_EQ(d.value(r), it->second) << d.name << ": reads " << shown(d.value(r)) << ", expected " << shown(it->second);
  }
}

TEST(MetricDescriptors, NoValueWhereTheRunHasNone) {
  sim::RunResult r = hand_built_run();
  r.failure = sim::FailureReason::none;
  r.metrics.settled = false;
  r.metrics.settling_time_s = std::numeric_limits<double>::quiet_NaN();
  r.metrics.max_abs_theta_rad = std::numeric_limits<double>::infinity();
  auto value = [&](MetricId id) { return sim::metric(id).value(r); };
  EXPECT_EQ(value(MetricId::settling_time_s), MetricValue());
  EXPECT_EQ(value(MetricId::max_abs_theta_rad), MetricValue());
  EXPECT_EQ(value(MetricId::settled), MetricValue(false));
  EXPECT_EQ(value(MetricId::failed), MetricValue(false));
  EXPECT_EQ(value(MetricId::failure_reason), MetricValue(std::string()));
  EXPECT_EQ(value(MetricId::failure_time_s), MetricValue());  // 4.5 s is set, but the run did not fail
  EXPECT_EQ(value(MetricId::failure_detail), MetricValue());
  r.failure = sim::FailureReason::controller_crashed;
  r.failure_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(value(MetricId::failure_time_s), MetricValue());
  EXPECT_EQ(value(MetricId::failure_reason), MetricValue(std::string("controller_crashed")));
}

TEST(MetricDescriptors, InIdOrderWithUniqueNamesAndAMeaning) {
  std::set<std::string> names;
  std::size_t i = 0;
  for (const auto& d : sim::metric_descriptors()) {
    EXPECT_EQ(static_cast<std::size_t>(d.id), i++) << d.name;
    EXPECT_EQ(&sim::metric(d.id), &d) << d.name;
    EXPECT_EQ(sim::find_metric(d.name), &d) << d.name;
    EXPECT_TRUE(names.insert(std::string(d.name)).second) << d.name << " twice";
    EXPECT_FALSE(d.label.empty()) << d.name;
    EXPECT_FALSE(d.heading.empty()) << d.name;
    EXPECT_FALSE(d.meaning.empty()) << d.name;
    EXPECT_EQ(d.meaning.find('|'), std::string_view::npos) << d.name << ": a '|' breaks the docs' table";
    EXPECT_EQ(d.meaning.find('\n'), std::string_view::npos) << d.name << ": one line";
    // The name ends in its unit where it has one; a metric of u has u's unit (N or V), so its name has none.
    if (d.input_power != 0) {
      EXPECT_FALSE(d.name.ends_with("_N")) << d.name << ": its unit is the input's, N or V";
    } else if (!d.unit.empty()) {
      EXPECT_TRUE(d.name.ends_with("_" + std::string(d.unit))) << d.name << " [" << d.unit << "]";
    }
  }
  EXPECT_EQ(sim::find_metric("step_cost_ns"), nullptr);  // timing.csv, not a metric of metrics.json
  EXPECT_EQ(sim::find_metric(""), nullptr);
}

TEST(MetricDescriptors, MetricsOfUCarryTheInputsUnit) {
  using sim::MetricId;
  EXPECT_EQ(sim::metric_unit(sim::metric(MetricId::control_energy), "V"), "V^2 s");
  EXPECT_EQ(sim::metric_unit(sim::metric(MetricId::control_energy)), "N^2 s");
  EXPECT_EQ(sim::metric_heading(sim::metric(MetricId::max_abs_u), "V"), "max abs(u) [V]");
  EXPECT_EQ(sim::metric_unit(sim::metric(MetricId::total_variation_u), "V"), "V");
  EXPECT_EQ(sim::metric_unit(sim::metric(MetricId::settling_time_s), "V"), "s");
}

TEST(MetricDescriptors, HeadingCarriesTheUnit) {
  EXPECT_EQ(sim::metric_heading(sim::metric(MetricId::settling_time_s)), "settling [s]");
  EXPECT_EQ(sim::metric_heading(sim::metric(MetricId::control_energy)), "energy [N^2 s]");
  EXPECT_EQ(sim::metric_heading(sim::metric(MetricId::failed)), "failed");
}

TEST(MetricDescriptors, MetricsJsonHoldsExactlyTheDescriptors) {
  const nlohmann::json j = outputs::metrics_json(hand_built_run());
  std::set<std::string> keys, names;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  for (const auto& d : sim::metric_descriptors()) names.insert(std::string(d.name));
  EXPECT_EQ(keys, names);
  // Values as the descriptors read them: numbers, flags, texts.
  EXPECT_EQ(j["settling_time_s"], 1.25);
  EXPECT_EQ(j["settled"], true);
  EXPECT_EQ(j["failure_reason"], "rail_end");
  EXPECT_EQ(j["failure_detail"], "x = 0.3 m");
  EXPECT_EQ(j["failure_time_s"], 4.5);
  // A run without a trace (its worker died) has no metric number, not even 0; flags and the failure fields stay.
  sim::RunResult untraced = hand_built_run();
  untraced.rows = 0;
  const nlohmann::json u = outputs::metrics_json(untraced);
  for (const auto& d : sim::metric_descriptors()) {
    const nlohmann::json& v = u[std::string(d.name)];
    if (d.from_trace && j[std::string(d.name)].is_number())
      EXPECT_TRUE(v.is_null()) << d.name;
    else
      EXPECT_EQ(v, j[std::string(d.name)]) << d.name;
  }
}

TEST(MetricDescriptors, DocsListExactlyTheDescriptors) {
  bool found = false;
  const std::string documented = documented_table(&found);
  ASSERT_TRUE(found) << "docs/metrics.md has no <!-- metric-descriptors:begin --> marker";
  EXPECT_EQ(documented, docs_table()) << "docs/metrics.md's table between the metric-descriptors markers should read:\n"
                                      << docs_table();
}
