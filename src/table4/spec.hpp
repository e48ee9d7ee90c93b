#pragma once
// What Table 4 measures (scenarios/table4.yaml): the base scenario, noise levels, the bisections for the largest
// pulse and initial angle, the Monte Carlo plants and the figure forces. Every value is echoed in `resolved`.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ipbench::table4 {

struct Table4Spec {
  std::string file;                     ///< the spec's path as recorded in the outputs (the default: relative to the data folder)
  std::string base_scenario;            ///< scenario path to load, resolved against the spec's folder
  std::string base_scenario_shown;      ///< the same, as recorded in the outputs (relative like `file`)
  double stable_range_rad = 0.0;        ///< peak abs(theta) that counts as staying in the stable range
  std::vector<double> noise_levels;     ///< sensor noise sweep [%]
  double pulse_start_s = 0.0, pulse_duration_s = 0.0, pulse_noise_percent = 0.0, pulse_max_N = 0.0,
         pulse_tolerance = 0.0;         ///< largest-pulse bisection
  int mc_plants = 0;                    ///< Monte Carlo sample count
  std::uint64_t mc_seed = 0;
  double mc_uncertainty = 0.0;          ///< each parameter scaled by U(1 - u, 1 + u)
  double angle_max_rad = 0.0, angle_tolerance = 0.0, angle_duration_s = 0.0;  ///< initial-angle bisection
  std::vector<double> figure_forces;    ///< Fig. 7 pulse amplitudes [N]
  YAML::Node resolved;                  ///< the spec with every default filled in
};

/// The default spec, relative to the data folder (host::data_dir()).
inline constexpr const char* kDefaultTable4Spec = "scenarios/table4.yaml";

/// Reads and checks the spec at `path` (relative to the current folder; "" for the default spec of the data
/// folder, recorded as kDefaultTable4Spec); ConfigError "FILE:LINE: KEY: expected ..." on bad input.
Table4Spec load_table4_spec(const std::string& path);

}  // namespace ipbench::table4
