#pragma once
// Typed, validated access to one YAML block of a scenario, with defaults and precise error messages.
// Every value read is echoed into resolved(), so each run can write the scenario it really used.
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/controller_types.hpp"

namespace ipbench {

/// Bounds on what ipbench reads from a YAML file or a --set value (docs/scenarios.md, "Limits").
namespace config_limits {
/// Nodes of one document once its aliases are expanded (a "billion laughs" file is refused, not expanded).
inline constexpr std::uint64_t kMaxYamlNodes = 1'000'000;
/// Bytes of a scenario, sweep, spec or tuning file (load_yaml_file).
inline constexpr std::size_t kMaxFileBytes = 1u << 20;
/// Elements of one list (disturbances, seeds, an axis's values, ...) and keys of one mapping.
inline constexpr std::size_t kMaxListLength = 10'000;
/// Bytes of one string (a description, a name, a path, a key).
inline constexpr std::size_t kMaxStringBytes = 4096;
/// Characters of a value echoed in a message ("got '...'"); longer ones are cut and end in "...".
inline constexpr std::size_t kMaxEchoChars = 80;
}  // namespace config_limits

/// A value as messages echo it: control characters escaped, cut to config_limits::kMaxEchoChars plus "...".
std::string clip_for_message(const std::string& value);

/// Bad input. what() is one line: "FILE:LINE: KEY: expected ..., got ...". Maps to exit code 2.
class ConfigError : public std::runtime_error {
 public:
  /// Reads file, line and key back out of the message (one grammar for every message, see location()).
  explicit ConfigError(const std::string& message);
  /// The file the message names ("" for a --set option or a message without one).
  const std::string& file() const { return file_; }
  /// Its 1-based line (0: none given).
  int line() const { return line_; }
  /// The dotted key ("controllers.lqr.Q", "" when the message names none).
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string key_;
};

/// Where the YAML of a block came from: a file (lines are meaningful) and the dotted keys set by --set.
struct ConfigSource {
  std::string file;
  std::set<std::string> overridden_keys;  ///< dotted paths replaced on the command line
};

// Range (the numeric range of a read) lives in api/controller_types.hpp, shared with the plugin SDK.

/// One mapping in a scenario (or a controller's block), looked up first in the user's YAML and then in
/// the component's defaults. finish() rejects keys that were never read. A null default (`key: ~`) marks a value
/// computed by the reader: the key counts as absent there, so the fallback argument of get_*() applies.
class ConfigBlock {
 public:
  /// node: the user's mapping (may be null/undefined = empty); path: dotted key of this block.
  ConfigBlock(YAML::Node node, std::shared_ptr<const ConfigSource> source, std::string path,
              YAML::Node defaults = YAML::Node(), std::shared_ptr<const ConfigSource> defaults_source = nullptr);

  bool has(const std::string& key) const;  ///< present in the user's YAML or the defaults
  bool user_has(const std::string& key) const;  ///< present in the user's YAML (or set with --set)
  /// Looks the keys read from now on up in `defaults` instead (those of the `type` just read, say).
  void use_defaults(YAML::Node defaults, std::shared_ptr<const ConfigSource> defaults_source);
  double get_double(const std::string& key, const Range& range = {});
  double get_double(const std::string& key, double fallback, const Range& range = {});
  int get_int(const std::string& key, const Range& range = {});
  int get_int(const std::string& key, int fallback, const Range& range = {});
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key, const std::vector<std::string>& allowed = {});
  std::string get_string(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed = {});
  std::vector<std::string> get_string_list(const std::string& key, const std::vector<std::string>& fallback,
                                           const std::vector<std::string>& allowed = {});
  /// A rows x cols matrix: nested lists, a flat list for a vector, a scalar for 1x1, or {diag: [...]} for square.
  Eigen::MatrixXd get_matrix(const std::string& key, int rows, int cols);
  Eigen::MatrixXd get_matrix(const std::string& key, const Eigen::MatrixXd& fallback);
  /// Sub-block (a mapping); absent means empty.
  ConfigBlock child(const std::string& key);
  /// Items of a sequence of mappings; absent means empty.
  std::vector<ConfigBlock> child_list(const std::string& key);
  /// The raw user node for a key (undefined if absent), marking it read.
  YAML::Node raw(const std::string& key);
  /// The user's value of a key, else the default's (undefined if neither), marked read and echoed into
  /// resolved(); for readers that type values themselves (Python controllers). Mappings: use child().
  YAML::Node value(const std::string& key);
  /// The keys the defaults declare, in their order.
  std::vector<std::string> default_keys() const;

  /// Throws ConfigError on the first key of the user's mapping that nothing read.
  void finish() const;
  /// Everything read (defaults included), as YAML.
  YAML::Node resolved() const { return resolved_; }
  /// The block as YAML text: the user's keys, then the defaults' keys the user did not set (null defaults left out).
  /// For plugins that parse their block themselves (the C plugin ABI hands it over next to the typed reads).
  std::string yaml_text() const;
  const std::string& path() const { return path_; }

  /// "FILE:LINE: PATH.KEY" for messages about this key (uses the user's node, else the defaults').
  std::string where(const std::string& key) const;
  /// Throws ConfigError "WHERE: expected WHAT, got VALUE".
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

 private:
  YAML::Node lookup(const std::string& key, bool* from_defaults) const;
  std::string full_key(const std::string& key) const;
  std::string describe_value(const std::string& key) const;
  // element: the element of the key's value n is (".diag[1]", "[0][2]"), named in messages; "" for the value itself.
  double parse_double(const std::string& key, const YAML::Node& n, const Range& range,
                      const std::string& element = "") const;

  YAML::Node node_, defaults_;
  std::shared_ptr<const ConfigSource> source_, defaults_source_;
  std::string path_;
  std::set<std::string> read_;
  YAML::Node resolved_;
};

/// Loads a YAML file of at most config_limits::kMaxFileBytes whose lists, mappings and strings keep within
/// config_limits; throws ConfigError "FILE: cannot read", "FILE:LINE: YAML syntax error: ..." or
/// "FILE:LINE: KEY: duplicate key (first at line N)".
YAML::Node load_yaml_file(const std::string& path);
/// Parses YAML text (embedded defaults); name is used in messages. Rejects duplicate keys like load_yaml_file, and
/// aliases that expand past config_limits::kMaxYamlNodes; with input_limits also lists, mappings and strings over
/// their limits (what load_yaml_file and apply_override check).
YAML::Node load_yaml_string(const std::string& text, const std::string& name, bool input_limits = false);
/// Applies "a.b.c=VALUE" (VALUE parsed as YAML) to root, recording the key in source.
void apply_override(YAML::Node& root, const std::string& assignment, ConfigSource& source);

/// Merges `over` into `base` (mappings key by key, recursively; other values replace). A mapping whose keys are all
/// element indices of a list in `base` sets those elements ({2: 500} over [1, 2, 3, 4]): what --set KEY.2=500 makes
/// below a list the scenario leaves to the defaults, the dotted form `tunables:` uses.
void deep_merge_yaml(YAML::Node base, const YAML::Node& over);

}  // namespace ipbench
