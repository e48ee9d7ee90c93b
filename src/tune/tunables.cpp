#include "tune/tunables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "api/config.hpp"

namespace ipbench::tune {
namespace {

std::string at_line(const std::string& where, const YAML::Node& n) {
  return where + ":" + std::to_string(n.Mark().line + 1);
}

std::vector<KeySegment> parse_path(const std::string& key, const std::string& where) {
  std::vector<KeySegment> path;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw ConfigError(where + ": key '" + key + "': expected dotted names such as theta_loop.kp");
    KeySegment s;
    if (std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      s.index = std::stoi(part);
    else
      s.key = part;
    path.push_back(s);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return path;
}

// The node at a path (undefined when absent); yaml-cpp nodes are handles, so writing through it writes the block.
// reset() rebinds the handle: operator= would assign the child's value to the parent.
YAML::Node node_at(YAML::Node root, const std::vector<KeySegment>& path) {
  YAML::Node n;
  n.reset(root);
  for (const auto& s : path) {
    const YAML::Node& cn = n;
    if (s.index >= 0) {
      if (!cn.IsSequence() || s.index >= static_cast<int>(cn.size())) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(n[s.index]);
    } else {
      if (!cn.IsMap() || !cn[s.key]) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(n[s.key]);
    }
  }
  return n;
}

double number(const YAML::Node& n, const std::string& where, const std::string& key) {
  try {
    return n.as<double>();
  } catch (const std::exception&) {
    throw ConfigError(at_line(where, n) + ": tunables: " + key + ": expected a number, got '" +
                      clip_for_message(n.IsScalar() ? n.Scalar() : std::string("a non-scalar")) + "'");
  }
}

}  // namespace

std::vector<Tunable> parse_tunables(const YAML::Node& list, const std::string& where) {
  std::vector<Tunable> out;
  if (!list.IsDefined() || list.IsNull()) return out;
  if (!list.IsSequence())
    throw ConfigError(at_line(where, list) + ": tunables: expected a list of {key, range, scale, type} entries");
  for (const YAML::Node& e : list) {
    const std::string here = at_line(where, e);
    if (!e.IsMap() || !e["key"] || !e["range"])
      throw ConfigError(here + ": tunables: expected {key: PATH, range: [MIN, MAX], scale: log|linear, type: real|integer}");
    for (const auto& kv : e) {
      const std::string k = kv.first.as<std::string>();
      if (k != "key" && k != "range" && k != "scale" && k != "type" && k != "also")
        throw ConfigError(here + ": tunables: unknown key '" + k + "'; expected key, range, scale, type, also");
    }
    Tunable t;
    t.key = e["key"].as<std::string>();
    t.path = parse_path(t.key, here);
    const YAML::Node r = e["range"];
    if (!r.IsSequence() || r.size() != 2) throw ConfigError(here + ": tunables: " + t.key + ".range: expected [MIN, MAX]");
    t.min = number(r[0], where, t.key + ".range");
    t.max = number(r[1], where, t.key + ".range");
    const std::string scale = e["scale"] ? e["scale"].as<std::string>() : "linear";
    if (scale != "log" && scale != "linear")
      throw ConfigError(here + ": tunables: " + t.key + ".scale: expected log or linear, got '" + clip_for_message(scale) + "'");
    t.log_scale = scale == "log";
    const std::string type = e["type"] ? e["type"].as<std::string>() : "real";
    if (type != "real" && type != "integer")
      throw ConfigError(here + ": tunables: " + t.key + ".type: expected real or integer, got '" + clip_for_message(type) + "'");
    t.integer = type == "integer";
    if (!(std::isfinite(t.min) && std::isfinite(t.max) && t.min < t.max))
      throw ConfigError(fmt::format("{}: tunables: {}.range: expected finite MIN < MAX, got [{}, {}]", here, t.key, t.min, t.max));
    if (t.log_scale && !(t.min * t.max > 0.0))
      throw ConfigError(fmt::format("{}: tunables: {}.range: a log scale needs a range of one sign without 0, got [{}, {}]",
                                    here, t.key, t.min, t.max));
    if (e["also"]) {
      if (!e["also"].IsSequence())
        throw ConfigError(here + ": tunables: " + t.key + ".also: expected a list of {key: PATH, factor: NUMBER}");
      for (const YAML::Node& a : e["also"]) {
        if (!a.IsMap() || !a["key"])
          throw ConfigError(at_line(where, a) + ": tunables: " + t.key + ".also: expected {key: PATH, factor: NUMBER}");
        const std::string k = a["key"].as<std::string>();
        t.also.emplace_back(parse_path(k, here), a["factor"] ? number(a["factor"], where, t.key + ".also.factor") : 1.0);
        t.also_keys.push_back(k);
      }
    }
    for (const auto& prev : out)
      if (prev.key == t.key) throw ConfigError(here + ": tunables: key '" + t.key + "' is listed twice");
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Tunable> controller_tunables(const ControllerFactory& factory) {
  const YAML::Node defaults = load_yaml_string(factory.default_yaml, factory.default_source);
  if (!defaults.IsMap()) return {};
  return parse_tunables(defaults["tunables"], factory.default_source);
}

double read_value(const YAML::Node& block, const Tunable& t, const std::string& where) {
  const YAML::Node n = node_at(YAML::Clone(block), t.path);
  if (!n.IsDefined() || !n.IsScalar())
    throw ConfigError(where + ": tunables: " + t.key + ": no such number in the controller's resolved block");
  try {
    return n.as<double>();
  } catch (const std::exception&) {
    throw ConfigError(where + ": tunables: " + t.key + ": expected a number in the block, got '" + clip_for_message(n.Scalar()) + "'");
  }
}

YAML::Node with_values(const YAML::Node& block, const std::vector<Tunable>& tunables, const std::vector<double>& values) {
  YAML::Node out = YAML::Clone(block);
  for (std::size_t i = 0; i < tunables.size(); ++i) {
    const Tunable& t = tunables[i];
    const double v = t.integer ? std::round(values[i]) : values[i];
    auto put = [&](const std::vector<KeySegment>& path, double value) {
      YAML::Node n = node_at(out, path);
      if (!n.IsDefined()) throw ConfigError("tunables: " + t.key + ": the key is not in the controller's block");
      if (t.integer)
        n = static_cast<long long>(value);
      else
        n = value;
    };
    put(t.path, v);
    for (const auto& [path, factor] : t.also) put(path, v * factor);
  }
  return out;
}

double to_unit(const Tunable& t, double value) {
  const double v = std::clamp(value, t.min, t.max);
  double u;
  if (t.log_scale)
    u = (std::log(std::abs(v)) - std::log(std::abs(t.min))) / (std::log(std::abs(t.max)) - std::log(std::abs(t.min)));
  else
    u = (v - t.min) / (t.max - t.min);
  return std::clamp(u, 0.0, 1.0);
}

double from_unit(const Tunable& t, double unit) {
  const double u = std::clamp(unit, 0.0, 1.0);
  double v;
  if (t.log_scale) {
    const double a = std::log(std::abs(t.min)), b = std::log(std::abs(t.max));
    v = std::copysign(std::exp(a + u * (b - a)), t.min);
  } else {
    v = t.min + u * (t.max - t.min);
  }
  v = std::clamp(v, std::min(t.min, t.max), std::max(t.min, t.max));
  return t.integer ? std::round(v) : v;
}

}  // namespace ipbench::tune
