#include "stress/spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "api/config.hpp"
#include "outputs/writers.hpp"
#include "stress_default_yaml.hpp"

namespace ipbench::stress {

namespace {

constexpr const char* kDefaultsName = "src/stress/default.yaml";

// Fields of `over` replace those of `base` (one level: an effect's fields are replaced whole).
YAML::Node overlay(const YAML::Node& base, const YAML::Node& over) {
  YAML::Node out(YAML::NodeType::Map);
  if (base.IsMap())
    for (const auto& kv : base) out[kv.first.Scalar()] = kv.second;
  if (over.IsMap())
    for (const auto& kv : over) out[kv.first.Scalar()] = kv.second;
  return out;
}

// The effect's node with its by_preset entry for `preset` laid over it (by_preset itself removed).
YAML::Node for_preset(const YAML::Node& effect, const std::string& preset, const std::string& where) {
  if (!effect.IsMap()) return effect;
  YAML::Node plain(YAML::NodeType::Map);
  YAML::Node by;
  for (const auto& kv : effect) {
    if (kv.first.Scalar() == "by_preset") by = kv.second;
    else plain[kv.first.Scalar()] = kv.second;
  }
  if (by.IsDefined() && !by.IsNull()) {
    if (!by.IsMap()) throw ConfigError(where + ".by_preset: expected a mapping PRESET: {FIELD: VALUE}");
    for (const auto& kv : by)
      if (kv.first.Scalar() == preset) {
        if (!kv.second.IsMap()) throw ConfigError(where + ".by_preset." + preset + ": expected a mapping of fields");
        if (kv.second["by_preset"]) throw ConfigError(where + ".by_preset." + preset + ": by_preset cannot nest");
        plain = overlay(plain, kv.second);
      }
  }
  return plain;
}

std::vector<double> number_list(ConfigBlock& b, const std::string& key) {
  const YAML::Node n = b.value(key);
  std::vector<double> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) b.fail(key, "a list of numbers");
  for (const auto& v : n) {
    double x = std::nan("");
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (std::isnan(x)) b.fail(key, "a list of numbers");
    out.push_back(x);
  }
  return out;
}

Effect parse_effect(const std::string& name, int line, ConfigBlock& b, const std::vector<std::string>& categories,
                    const std::string& preset, bool* applies) {
  Effect e;
  e.name = name;
  e.line = line;
  if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    throw ConfigError(b.where("category") + ": effect name '" + name + "': expected lower-case letters, digits and _");
  if (!b.has("category") || b.value("category").IsNull()) b.fail("category", "one of the categories " + fmt::format("[{}]", fmt::join(categories, ", ")));
  e.category = b.get_string("category", categories);
  const YAML::Node label = b.value("label");
  e.label = label.IsDefined() && !label.IsNull() ? b.get_string("label") : name;
  e.unit = b.get_string("unit");
  e.keys = b.get_string_list("keys", {});
  e.set = b.get_string_list("set", {});
  for (const auto& s : e.set)
    if (s.find('=') == std::string::npos || s.find("{value}") == std::string::npos)
      b.fail("set", "KEY=TEXT assignments whose TEXT holds {value}");
  const YAML::Node append = b.value("append");
  if (append.IsDefined() && !append.IsNull()) {
    if (!append.IsMap()) b.fail("append", "a mapping LIST_KEY: ITEM (YAML text with {value})");
    for (const auto& kv : append) {
      if (!kv.second.IsScalar() || kv.second.Scalar().find("{value}") == std::string::npos)
        b.fail("append", "a mapping LIST_KEY: ITEM whose ITEM is YAML text holding {value}");
      e.append.emplace_back(kv.first.Scalar(), kv.second.Scalar());
    }
  }
  if (e.keys.empty() && e.set.empty() && e.append.empty()) b.fail("keys", "at least one of keys, set or append");
  const std::string scale = b.get_string("scale", {"absolute", "relative", "reciprocal"});
  e.scale = scale == "relative" ? Scale::relative : scale == "reciprocal" ? Scale::reciprocal : Scale::absolute;
  e.factor = b.get_double("factor", Range::positive().finite());
  if (e.scale == Scale::relative && e.keys.empty()) b.fail("scale", "absolute or reciprocal (a relative scale needs keys whose base value it scales)");
  const YAML::Node nominal = b.value("nominal");
  if (nominal.IsDefined() && !nominal.IsNull()) e.nominal = b.get_double("nominal", Range{}.allowing_infinity());
  e.levels = number_list(b, "levels");
  const YAML::Node values = b.value("values");
  if (values.IsDefined() && values.IsSequence())
    for (const auto& v : values) e.values.push_back(v.IsScalar() ? v.Scalar() : outputs::yaml_text(v));
  else if (values.IsDefined() && !values.IsNull())
    b.fail("values", "a list of values, the first the base scenario's");
  if (e.levels.empty() == e.values.empty()) b.fail("levels", "a list of levels, or `values:` (words), but not both");
  if (e.words() && e.values.size() < 2) b.fail("values", "at least two values, the first the base scenario's");
  if (e.words() && (e.scale != Scale::absolute || e.nominal)) b.fail("values", "no scale or nominal with a ladder of words");
  std::set<double> seen;
  for (double l : e.levels) {
    if (!std::isfinite(l)) b.fail("levels", "finite levels");
    if (!seen.insert(l).second) b.fail("levels", fmt::format("distinct levels ({} repeats)", l));
    if (e.scale == Scale::reciprocal && l <= 0) b.fail("levels", "positive levels with a reciprocal scale");
    if (e.scale == Scale::relative && 1 + l * e.factor <= 0)
      b.fail("levels", fmt::format("levels above {} (a relative scale must keep the value positive)", -1 / e.factor));
  }
  e.quantum = b.get_double("quantum", Range::non_negative().finite());
  if (e.quantum > 0)
    for (double l : e.levels)
      if (std::abs(l / e.quantum - std::round(l / e.quantum)) > 1e-9)
        b.fail("levels", fmt::format("whole multiples of quantum {} ({} is not)", e.quantum, l));
  e.refine = b.get_double("refine", Range::non_negative().finite());
  if (e.refine > 0 && e.words()) b.fail("refine", "0 for a ladder of words");
  if (e.refine > 0 && e.quantum > 0 && e.refine < e.quantum) b.fail("refine", fmt::format("at least quantum ({})", e.quantum));
  const std::vector<std::string> presets = b.get_string_list("presets", {});
  *applies = presets.empty() || std::find(presets.begin(), presets.end(), preset) != presets.end();
  (void)b.value("by_preset");  // laid over the fields already (for_preset); echoed as the defaults' {}
  b.finish();
  return e;
}

}  // namespace

const char* stress_default_text() { return stress_default_yaml; }

int StressSpec::pass_need() const {
  return static_cast<int>(std::ceil(threshold * seed_count - 1e-9));
}

StressSpec load_stress_spec(const std::string& path, const std::string& preset, int seeds) {
  StressSpec s;
  s.file = path;
  auto dsource = std::make_shared<ConfigSource>();
  dsource->file = kDefaultsName;
  const YAML::Node defaults = load_yaml_string(stress_default_yaml, kDefaultsName);
  YAML::Node root(YAML::NodeType::Map);
  auto source = std::make_shared<ConfigSource>();
  source->file = path.empty() ? std::string(kDefaultsName) : path;
  if (!path.empty()) {
    root = load_yaml_file(path);
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw ConfigError(path + ":1: expected a mapping (seeds, success, effects, ...)");
  }
  // effects and effect are read by hand below (merged by name); the rest through one block over the defaults.
  YAML::Node top(YAML::NodeType::Map), top_defaults(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (kv.first.Scalar() != "effects") top[kv.first.Scalar()] = kv.second;
  for (const auto& kv : defaults)
    if (kv.first.Scalar() != "effects") top_defaults[kv.first.Scalar()] = kv.second;
  ConfigBlock b(top, source, "", top_defaults, dsource);
  s.controllers = b.get_string_list("controllers", {});
  ConfigBlock sd = b.child("seeds");
  s.first_seed = static_cast<std::uint64_t>(sd.get_int("first", Range::closed(0, 2147483647)));
  s.seed_count = sd.get_int("count", Range::closed(1, 100000));
  if (seeds > 0) {
    s.seed_count = seeds;
    sd.resolved()["count"] = seeds;
  }
  s.batch = sd.get_int("batch", Range::closed(1, 100000));
  sd.finish();
  ConfigBlock su = b.child("success");
  s.success.max_abs_theta_rad = su.get_double("max_abs_theta_rad", Range::positive());
  s.success.settled = su.get_bool("settled", true);
  s.success.max_abs_x_m = su.get_double("max_abs_x_m", Range::positive().allowing_infinity());
  su.finish();
  s.threshold = b.get_double("threshold", Range{0.0, 1.0, false});
  if (!(s.threshold > 0)) b.fail("threshold", "a share in (0, 1]");
  s.adaptive = b.get_bool("adaptive", true);
  const std::vector<std::string> only = b.get_string_list("only", {});
  s.categories = b.get_string_list("categories", {});
  if (s.categories.empty()) b.fail("categories", "a list of at least one category");
  const YAML::Node field_defaults = b.value("effect");
  if (!field_defaults.IsMap()) b.fail("effect", "a mapping of the defaults of an effect");
  b.finish();

  // Effects: the defaults' in their order, then the spec's new ones in its order; the spec's fields replace the
  // defaults' field by field, `NAME: ~` drops one.
  const YAML::Node user_effects = static_cast<const YAML::Node&>(root)["effects"];
  if (user_effects && !user_effects.IsNull() && !user_effects.IsMap())
    throw ConfigError(source->file + ":" + std::to_string(user_effects.Mark().line + 1) + ": effects: expected a mapping NAME: {category, keys, levels, ...}");
  std::vector<std::string> names;
  for (const auto& kv : defaults["effects"]) names.push_back(kv.first.Scalar());
  if (user_effects && user_effects.IsMap())
    for (const auto& kv : user_effects)
      if (std::find(names.begin(), names.end(), kv.first.Scalar()) == names.end()) names.push_back(kv.first.Scalar());
  YAML::Node resolved = YAML::Clone(b.resolved());
  YAML::Node resolved_effects(YAML::NodeType::Map);
  for (const auto& name : only)
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw ConfigError(b.where("only") + ": '" + name + "' is not an effect of the spec or the defaults");
  for (const auto& name : names) {
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    const YAML::Node d = static_cast<const YAML::Node&>(defaults)["effects"][name];
    const YAML::Node u = user_effects && user_effects.IsMap() ? static_cast<const YAML::Node&>(user_effects)[name]
                                                               : YAML::Node(YAML::NodeType::Undefined);
    if (u.IsDefined() && u.IsNull()) continue;  // dropped
    if (u.IsDefined() && !u.IsMap())
      throw ConfigError(source->file + ":" + std::to_string(u.Mark().line + 1) + ": effects." + name +
                        ": expected a mapping of fields (category, keys, levels, ...) or ~ to drop it");
    const std::string where = (u.IsDefined() ? source->file + ":" + std::to_string(u.Mark().line + 1)
                                             : std::string(kDefaultsName) + ":" + std::to_string(d.Mark().line + 1)) +
                              ": effects." + name;
    const YAML::Node dnode = overlay(field_defaults, d.IsDefined() ? for_preset(d, preset, where) : YAML::Node());
    std::optional<ConfigBlock> eb;
    if (u.IsDefined()) eb.emplace(for_preset(u, preset, where), source, "effects." + name, dnode, dsource);
    else eb.emplace(dnode, dsource, "effects." + name, YAML::Node(), dsource);
    bool applies = true;
    Effect e = parse_effect(name, (u.IsDefined() ? u : d).Mark().line + 1, *eb, s.categories, preset, &applies);
    e.file = u.IsDefined() ? source->file : std::string(kDefaultsName);
    if (!applies) continue;
    resolved_effects[name] = eb->resolved();
    s.effects.push_back(std::move(e));
  }
  if (s.effects.empty()) throw ConfigError(source->file + ": effects: no effect applies to preset " + preset);
  for (const auto& c : s.categories)
    if (std::none_of(s.effects.begin(), s.effects.end(), [&](const Effect& e) { return e.category == c; }))
      throw ConfigError(source->file + ": categories: '" + c + "' has no effect for preset " + preset +
                        " (drop it from categories, or add an effect)");
  resolved["effects"] = resolved_effects;
  resolved["preset"] = preset;
  s.resolved_yaml = outputs::yaml_text(resolved);
  return s;
}

}  // namespace ipbench::stress
