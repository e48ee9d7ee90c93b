#pragma once
// The stress spec: effects, each a ladder of levels over scenario keys, the success criterion, the seeds and the
// rule that turns successes into verdicts. Read over src/stress/default.yaml (embedded), resolved for one preset.
// docs/stress.md.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ipbench::stress {

/// How a level becomes the value written into the effect's keys.
enum class Scale { absolute, relative, reciprocal };

/// One effect: a ladder of levels over one or more scenario keys, applied to the plant side of the loop only.
struct Effect {
  std::string name;
  std::string file;  ///< the spec, or src/stress/default.yaml, whichever declares it
  int line = 0;
  std::string category, label, unit;
  std::vector<std::string> keys;                  ///< KEY=value for each
  std::vector<std::string> set;                   ///< KEY=TEXT with {value}
  std::vector<std::pair<std::string, std::string>> append;  ///< list key, item text with {value}
  Scale scale = Scale::absolute;
  double factor = 1.0;
  std::optional<double> nominal;     ///< nullopt: from the base scenario (ladder.cpp: nominal_level)
  std::vector<double> levels;        ///< numeric ladder (empty for a ladder of words)
  std::vector<std::string> values;   ///< ladder of words: level k is values[k], nominal values[0]
  double quantum = 0.0;
  double refine = 0.0;
  bool words() const { return !values.empty(); }
};

/// What one run must do to count as a success.
struct SuccessCriterion {
  double max_abs_theta_rad = 0.05;
  bool settled = true;
  double max_abs_x_m = 0.0;  ///< inf: no limit
};

/// A parsed and checked stress spec for one preset.
struct StressSpec {
  std::string file;                  ///< --spec as given ("" = the defaults only)
  std::vector<std::string> controllers;
  std::uint64_t first_seed = 3001;
  int seed_count = 10;
  int batch = 5;
  SuccessCriterion success;
  double threshold = 0.9;
  bool adaptive = true;
  std::vector<std::string> categories;
  std::vector<Effect> effects;       ///< in spec order, those that apply to the preset
  std::string resolved_yaml;         ///< the spec with every default filled in, for this preset
  /// Successes a level of N seeds needs to pass: ceil(threshold N).
  int pass_need() const;
};

/// Reads the defaults and, over them, `path` ("" = none) for `preset`; `seeds` > 0 replaces seeds.count. Throws
/// ConfigError "FILE:LINE: KEY: expected ..." on bad input.
StressSpec load_stress_spec(const std::string& path, const std::string& preset, int seeds = 0);

/// The embedded src/stress/default.yaml.
const char* stress_default_text();

}  // namespace ipbench::stress
