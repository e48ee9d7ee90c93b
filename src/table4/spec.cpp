#include "table4/spec.hpp"

#include <cmath>
#include <filesystem>

#include "api/config.hpp"
#include "host/data_files.hpp"

namespace ipbench::table4 {
namespace fs = std::filesystem;

namespace {

// A list of numbers under `key`; ConfigError naming the key otherwise. Echoed into the resolved spec.
std::vector<double> number_list(ConfigBlock& top, const std::string& key, const std::string& expected, bool required) {
  const YAML::Node list = top.raw(key);
  std::vector<double> out;
  if (!list.IsDefined() || list.IsNull()) {
    if (required) top.fail(key, expected);
    return out;
  }
  if (!list.IsSequence() || (required && list.size() == 0)) top.fail(key, expected);
  for (const auto& v : list) {
    if (!v.IsScalar()) top.fail(key, expected);
    double x = 0.0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      top.fail(key, expected);
    }
    if (!std::isfinite(x)) top.fail(key, expected + " (finite)");
    out.push_back(x);
  }
  return out;
}

YAML::Node flow_list(const std::vector<double>& values) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double v : values) n.push_back(v);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

Table4Spec load_table4_spec(const std::string& given) {
  // The default is found in the data folder, from any working folder, and recorded by its relative name so
  // the outputs do not depend on where ipbench is installed.
  const std::string path = given.empty() ? host::data_file(kDefaultTable4Spec) : given;
  const std::string shown = given.empty() ? std::string(kDefaultTable4Spec) : given;
  auto src = std::make_shared<ConfigSource>();
  src->file = path;
  ConfigBlock top(load_yaml_file(path), src, "");
  Table4Spec s;
  s.file = shown;
  const std::string base = top.get_string("base_scenario");
  s.base_scenario = (fs::path(path).parent_path() / base).lexically_normal().string();
  s.base_scenario_shown = (fs::path(shown).parent_path() / base).lexically_normal().string();
  if (!fs::exists(s.base_scenario)) top.fail("base_scenario", "an existing scenario file relative to " + path);
  s.stable_range_rad = top.get_double("stable_range_rad", 0.05, Range::positive().finite());
  s.noise_levels = number_list(top, "noise_levels_percent", "a non-empty list of noise levels in %", true);
  ConfigBlock pb = top.child("pulse_bisection");
  s.pulse_start_s = pb.get_double("start_s", 1.0, Range::non_negative().finite());
  s.pulse_duration_s = pb.get_double("duration_s", 0.1, Range::positive().finite());
  s.pulse_noise_percent = pb.get_double("noise_percent", 0.0, Range::non_negative().finite());
  s.pulse_max_N = pb.get_double("max_N", 200.0, Range::positive().finite());
  s.pulse_tolerance = pb.get_double("relative_tolerance", 0.01, Range{0.0, 0.5, true});
  pb.finish();
  ConfigBlock mc = top.child("monte_carlo");
  s.mc_plants = mc.get_int("plants", 200, Range::closed(1, 100000));
  s.mc_seed = static_cast<std::uint64_t>(mc.get_int("seed", 2020, Range::non_negative().finite()));
  s.mc_uncertainty = mc.get_double("uncertainty", 0.3, Range{0.0, 0.95, false});
  mc.finish();
  ConfigBlock ab = top.child("initial_angle_bisection");
  s.angle_max_rad = ab.get_double("max_rad", 1.2, Range{0.0, 3.0, true});
  s.angle_tolerance = ab.get_double("relative_tolerance", 0.01, Range{0.0, 0.5, true});
  s.angle_duration_s = ab.get_double("duration_s", 6.0, Range::positive().finite());
  ab.finish();
  s.figure_forces = number_list(top, "figure_forces_N", "a list of forces [N]", false);
  top.finish();
  s.resolved = top.resolved();
  // raw() keys are not echoed by ConfigBlock: add them so the resolved spec holds every value the run used.
  s.resolved["noise_levels_percent"] = flow_list(s.noise_levels);
  s.resolved["figure_forces_N"] = flow_list(s.figure_forces);
  return s;
}

}  // namespace ipbench::table4
