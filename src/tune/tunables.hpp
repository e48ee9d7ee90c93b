#pragma once
// What `ipbench tune` may change in a controller's block: the `tunables:` list of the controller's default.yaml
// (built-ins and plugins alike). Each tunable is a key path into the block, a range, a scale (log or linear) and a
// type (real or integer); `also` writes the same value, times a factor, to more keys (a complex pole pair's
// imaginary parts, say). The optimizer works on the unit box: u in [0, 1] per tunable maps onto the range, in log
// space for log tunables (a range of one sign: log of the magnitude).
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "api/controller.hpp"

namespace ipbench::tune {

/// One path segment: a mapping key, or an index into a sequence.
struct KeySegment {
  std::string key;
  int index = -1;  ///< >= 0: a sequence index (the segment was a number)
};

struct Tunable {
  std::string key;                      ///< as written: "theta_loop.kp", "Q.diag.0", "sliding_poles.0.1"
  std::vector<KeySegment> path;
  double min = 0.0, max = 0.0;          ///< range; for log scale both of one sign, non-zero
  bool log_scale = false;
  bool integer = false;
  std::vector<std::pair<std::vector<KeySegment>, double>> also;  ///< more keys that get value x factor
  std::vector<std::string> also_keys;   ///< the same, as written
};

/// The tunables section of a controller type's default YAML (empty when it declares none). Throws ConfigError
/// naming the default file, line and key on a malformed entry.
std::vector<Tunable> controller_tunables(const ControllerFactory& factory);
/// Parses a `tunables:` list; `where` names the file for messages.
std::vector<Tunable> parse_tunables(const YAML::Node& list, const std::string& where);

/// The value at a tunable's key in a resolved block; throws ConfigError when the key is not a number there.
double read_value(const YAML::Node& block, const Tunable& t, const std::string& where);
/// A copy of block with each tunable (and its `also` keys) set to values[i] (rounded for integer tunables).
YAML::Node with_values(const YAML::Node& block, const std::vector<Tunable>& tunables, const std::vector<double>& values);

/// Unit-box coordinate in [0, 1] of a value (clamped into the range) and back.
double to_unit(const Tunable& t, double value);
double from_unit(const Tunable& t, double unit);

}  // namespace ipbench::tune
