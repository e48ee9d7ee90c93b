#include "stress/stress.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "api/config.hpp"
#include "engine/controller_runs.hpp"
#include "engine/experiment.hpp"
#include "host/catalog.hpp"
#include "outputs/writers.hpp"
#include "plant/cartpole_plant.hpp"
#include "plot/plot.hpp"
#include "sim/metric_descriptors.hpp"
#include "stats/stats.hpp"
#include "study/record.hpp"

namespace ipbench::stress {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{:.12g}", v);
}

// The base scenario's value of a dotted key (list elements by index); nullopt when it is not a number there. Const
// nodes and recursion throughout: assigning to a yaml-cpp handle would overwrite the node it points to.
std::optional<double> resolved_number(const YAML::Node& node, const std::string& key) {
  if (!node.IsDefined()) return std::nullopt;
  if (key.empty()) {
    if (!node.IsScalar()) return std::nullopt;
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      return std::nullopt;
    }
  }
  const auto dot = key.find('.');
  const std::string part = key.substr(0, dot), rest = dot == std::string::npos ? std::string() : key.substr(dot + 1);
  if (node.IsSequence()) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    const std::size_t i = std::stoul(part);
    if (i >= node.size()) return std::nullopt;
    return resolved_number(node[i], rest);
  }
  if (!node.IsMap()) return std::nullopt;
  return resolved_number(node[part], rest);
}

// The keys whose resolved value is ~ ("the MJCF's"): their value in the loaded model.
std::optional<double> model_value(const plant::CartPoleModel& m, const std::string& key) {
  const mjModel* mj = m.mj();
  if (key == "plant.hinge_damping_Nmsprad") return mj->dof_damping[m.hinge_dof()];
  if (key == "plant.cart_friction_N") return mj->dof_frictionloss[m.slide_dof()];
  if (key == "plant.hinge_friction_Nm") return mj->dof_frictionloss[m.hinge_dof()];
  return std::nullopt;
}

std::string replace_value(std::string text, const std::string& value) {
  for (std::size_t p = text.find("{value}"); p != std::string::npos; p = text.find("{value}", p + value.size()))
    text.replace(p, 7, value);
  return text;
}

sim::ScenarioOverrides base_overrides(const StressOptions& o, const std::vector<std::string>& controllers) {
  sim::ScenarioOverrides ov;
  ov.preset = o.preset;
  ov.set = o.sets;
  ov.controllers = controllers;
  ov.require_controllers = !controllers.empty();
  ov.tuned = o.tuned;
  return ov;
}

// A level's scenario without controllers (they are configured on the nominal base): the overrides of `sets`.
sim::ScenarioOverrides level_overrides(const std::optional<std::string>& preset, std::vector<std::string> sets) {
  sim::ScenarioOverrides ov;
  ov.preset = preset;
  ov.set = std::move(sets);
  ov.controllers = {"none"};
  ov.require_controllers = false;
  return ov;
}

}  // namespace

std::string StressPlan::level_text(int effect, double level) const {
  if (effect < 0) return "-";
  const Effect& e = spec.effects.at(static_cast<std::size_t>(effect));
  if (e.words()) return e.values.at(static_cast<std::size_t>(level));
  return fmt::format("{}", level);
}

double StressPlan::value_of(int effect, double level) const {
  const Effect& e = spec.effects.at(static_cast<std::size_t>(effect));
  switch (e.scale) {
    case Scale::absolute: return level * e.factor;
    case Scale::relative: return base_values.at(static_cast<std::size_t>(effect)).at(0) * (1 + level * e.factor);
    case Scale::reciprocal: return std::isinf(level) ? 0.0 : e.factor / level;
  }
  return level;
}

std::vector<std::string> StressPlan::level_sets(const LevelRef& at) const {
  std::vector<std::string> sets = options.sets;
  if (at.effect < 0) return sets;
  const std::size_t ei = static_cast<std::size_t>(at.effect);
  const Effect& e = spec.effects.at(ei);
  const std::string value = e.words() ? e.values.at(static_cast<std::size_t>(at.level)) : num(value_of(at.effect, at.level));
  for (std::size_t k = 0; k < e.keys.size(); ++k) {
    const std::string v = e.scale == Scale::relative ? num(base_values[ei][k] * (1 + at.level * e.factor)) : value;
    sets.push_back(e.keys[k] + "=" + v);
  }
  for (const auto& s : e.set) sets.push_back(replace_value(s, value));
  for (std::size_t k = 0; k < e.append.size(); ++k) {
    std::string list = e.append[k].first + "=[";
    list += base_lists[ei][k];
    sets.push_back(list + replace_value(e.append[k].second, value) + "]");
  }
  return sets;
}

std::string StressPlan::id(const Item& it) const {
  const std::string effect = it.at.effect < 0 ? "nominal" : spec.effects.at(static_cast<std::size_t>(it.at.effect)).name;
  return fmt::format("{}/{}/{}/{}", it.controller, effect, level_text(it.at.effect, it.at.level), seed(it.seed_index));
}

StressPlan make_plan(const StressOptions& o) {
  StressPlan p;
  p.options = o;
  const sim::Scenario first = sim::load_scenario(o.scenario_path, base_overrides(o, {}));
  p.preset = first.resolved["plant"]["preset"] ? first.resolved["plant"]["preset"].as<std::string>("none") : "none";
  p.spec = load_stress_spec(o.spec_path, p.preset, o.seeds);
  if (o.tuned && o.tuned->preset != p.preset)
    throw ConfigError("--tuned " + o.tuned->dir + ": blocks tuned on preset " + o.tuned->preset + ", not on " + p.preset +
                      " (the preset this stress runs)");
  p.controllers = !o.controllers.empty() ? o.controllers : p.spec.controllers;
  if (p.controllers.empty())
    for (const auto& c : first.controllers) p.controllers.push_back(c.name);
  if (p.controllers.empty()) throw ConfigError(o.scenario_path + ": controllers: the scenario names none; pass --controller NAME");
  const sim::Scenario base = sim::load_scenario(o.scenario_path, base_overrides(o, p.controllers));
  p.scenario_name = base.name;
  p.input_unit = base.input_unit;
  p.resolved_scenario_yaml = outputs::yaml_text(base.resolved);
  if (p.spec.success.max_abs_theta_rad < base.failure.max_abs_theta_rad) p.stop_theta_rad = p.spec.success.max_abs_theta_rad;
  const plant::CartPoleModel model = sim::load_plant(base);
  for (std::size_t ei = 0; ei < p.spec.effects.size(); ++ei) {
    const Effect& e = p.spec.effects[ei];
    const std::string where = e.file + ":" + std::to_string(e.line) + ": effects." + e.name;
    std::vector<double> values;
    for (const auto& k : e.keys) {
      std::optional<double> v = resolved_number(base.resolved, k);
      if (!v) v = model_value(model, k);
      if (!v && (e.scale == Scale::relative || (k == e.keys.front() && !e.nominal && !e.words())))
        throw ConfigError(where + ".keys: " + k + " has no number in the base scenario " + o.scenario_path +
                          " to start the ladder from; give the effect a nominal level");
      values.push_back(v.value_or(std::nan("")));
    }
    double nominal = 0.0;
    if (e.words()) nominal = 0.0;
    else if (e.nominal) nominal = *e.nominal;
    else if (e.scale == Scale::relative) nominal = 0.0;
    else if (e.scale == Scale::reciprocal) nominal = values.at(0) == 0 ? INFINITY : e.factor / values.at(0);
    else if (!e.keys.empty()) nominal = values.at(0) / e.factor;
    if (e.scale == Scale::relative && nominal != 0.0)
      throw ConfigError(where + ".nominal: expected 0 (or ~) with a relative scale, the base scenario's own value");
    std::vector<std::string> lists;
    for (const auto& [key, item] : e.append) {
      (void)item;
      const YAML::Node list = base.resolved[key];
      if (list.IsDefined() && !list.IsNull() && !list.IsSequence())
        throw ConfigError(where + ".append: " + key + " is not a list in the base scenario");
      std::string items;
      if (list.IsSequence())
        for (const auto& n : list) {
          YAML::Emitter em;
          em << YAML::Flow << n;
          items += std::string(em.c_str()) + ", ";
        }
      lists.push_back(items);
    }
    p.base_values.push_back(std::move(values));
    p.base_lists.push_back(std::move(lists));
    p.nominal_levels.push_back(nominal);
    p.sides.push_back(sides_of(e, nominal));
    if (p.sides.back().empty())
      throw ConfigError(where + ".levels: every level equals the nominal one (" + num(nominal) + "); the ladder is empty");
  }
  return p;
}

std::vector<YAML::Node> check_plan(const StressPlan& p) {
  auto load = [&](const LevelRef& at, const std::string& what) {
    std::vector<std::string> sets = p.level_sets(at);
    sets.push_back("seed=" + std::to_string(p.seed(0)));
    try {
      const sim::Scenario s = sim::load_scenario(p.options.scenario_path, level_overrides(p.options.preset, sets));
      (void)sim::load_plant(s);
    } catch (const std::exception& e) {
      const Effect& eff = p.spec.effects.at(static_cast<std::size_t>(at.effect));
      throw ConfigError(eff.file + ":" + std::to_string(eff.line) + ": effects." + eff.name + " at " + what + " " +
                        p.level_text(at.effect, at.level) + ": " + e.what());
    }
  };
  for (std::size_t ei = 0; ei < p.spec.effects.size(); ++ei)
    for (const Side& side : p.sides[ei]) {
      load({static_cast<int>(ei), side.levels.front()}, "level");
      if (side.levels.size() > 1) load({static_cast<int>(ei), side.levels.back()}, "level");
      const Effect& e = p.spec.effects[ei];
      if (e.refine > 0) load({static_cast<int>(ei), on_grid(side.levels.front() - (side.levels.front() - p.nominal_levels[ei]) / 2, e.quantum)}, "refined level");
    }
  // The controllers, configured on the nominal base in workers: a bad key is exit 2 here, a crash costs its runs.
  const engine::Experiment ex = host::load_experiment(p.options.scenario_path, base_overrides(p.options, p.controllers),
                                                      p.options.plugins, engine::ConfigureWhen::later);
  const std::vector<engine::ConfigureOutcome> outcomes = engine::configure_contained(
      ex, ex.scenario().controllers, {.jobs = p.options.jobs}, engine::isolation_for(ex.scenario(), p.options.isolation));
  std::vector<YAML::Node> blocks;
  for (const auto& oc : outcomes) blocks.push_back(oc.resolved_block);
  return blocks;
}

namespace {

// A worker's nominal experiment and configured controllers, kept between its items.
struct Prepared {
  const StressPlan* plan = nullptr;
  std::unique_ptr<engine::Experiment> nominal;
  std::map<std::string, engine::ConfiguredController> controllers;
};
thread_local Prepared t_prepared;

// The scenario and plant of the level a worker ran last.
struct LevelCache {
  std::string key;
  std::unique_ptr<sim::Scenario> scenario;
  std::unique_ptr<plant::CartPoleModel> plant;
};
thread_local LevelCache t_level;

json failed_record(const std::string& reason, const std::string& detail) {
  return {{"failed", true}, {"failure_reason", reason}, {"failure_detail", detail}};
}

}  // namespace

json run_item(const StressPlan& p, const Item& it) {
  try {
    Prepared& pr = t_prepared;
    if (pr.plan != &p || !pr.nominal) {
      pr.controllers.clear();
      pr.nominal.reset();
      pr.plan = nullptr;
      pr.nominal = std::make_unique<engine::Experiment>(host::load_experiment(
          p.options.scenario_path, base_overrides(p.options, p.controllers), p.options.plugins, engine::ConfigureWhen::later));
      pr.plan = &p;
    }
    engine::Experiment& ex = *pr.nominal;
    auto c = pr.controllers.find(it.controller);
    if (c == pr.controllers.end()) {
      const auto& entries = ex.scenario().controllers;
      const auto e = std::find_if(entries.begin(), entries.end(), [&](const sim::ControllerEntry& x) { return x.name == it.controller; });
      if (e == entries.end()) throw ConfigError("stress: controller " + it.controller + " is not in the scenario");
      try {
        c = pr.controllers.emplace(it.controller, ex.configure(*e)).first;
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception& err) {
        return failed_record("design_failed", err.what());
      }
    }
    // The level's scenario and plant, loaded once per level in this worker (its seeds come one after another):
    // a seed changes only the scenario's seed and the disturbances drawn from it, as `--set seed=S` does at load.
    LevelCache& lc = t_level;
    std::vector<std::string> sets = p.level_sets(it.at);
    if (p.stop_theta_rad) sets.push_back("failure.max_abs_theta_rad=" + num(*p.stop_theta_rad));
    std::string key = std::to_string(reinterpret_cast<std::uintptr_t>(&p));
    for (const auto& a : sets) key += "\n" + a;
    if (lc.key != key || !lc.scenario) {
      lc.key.clear();
      lc.scenario.reset();
      lc.plant.reset();
      lc.scenario = std::make_unique<sim::Scenario>(sim::load_scenario(p.options.scenario_path, level_overrides(p.options.preset, sets)));
      lc.scenario->controllers.clear();
      if (it.at.effect >= 0) lc.plant = std::make_unique<plant::CartPoleModel>(sim::load_plant(*lc.scenario));
      lc.key = key;
    }
    sim::Scenario s = *lc.scenario;
    s.seed = p.seed(it.seed_index);
    s.disturbances.prepare(s.seed, s.duration_s);
    // A run whose abs(theta) leaves the success limit has failed: it stops there (the failure limit above).
    const sim::RunResult r =
        engine::Experiment::run(*c->second.controller, s, lc.plant ? *lc.plant : ex.model());  // nominal: the nominal plant
    return outputs::controller_metrics_json(r, c->second.entry.type);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return failed_record("invalid_point", e.what());
  }
}

bool success(const StressSpec& spec, const json& m) {
  if (m.value("failed", true)) return false;
  const json theta = m.value("max_abs_theta_rad", json());
  if (!theta.is_number() || theta.get<double>() > spec.success.max_abs_theta_rad) return false;
  if (spec.success.settled && !m.value("settled", false)) return false;
  if (std::isfinite(spec.success.max_abs_x_m)) {
    const json x = m.value("max_abs_x_m", json());
    if (!x.is_number() || x.get<double>() > spec.success.max_abs_x_m) return false;
  }
  return true;
}

Conclusions conclude(const StressPlan& p, const study::Records& records,
                     const std::function<bool(std::size_t, std::size_t)>& only) {
  Conclusions c;
  std::set<std::string> requested, used;
  for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
    const std::string& name = p.controllers[ci];
    const Outcome outcome = [&](const LevelRef& at, int k) {
      const std::string id = p.id({name, at, k});
      const auto r = records.find(id);
      if (r == records.end()) return -1;
      used.insert(id);
      return success(p.spec, r->second) ? 1 : 0;
    };
    std::vector<std::vector<SideResult>> walks(p.spec.effects.size());
    bool complete = true;
    for (std::size_t ei = 0; ei < p.spec.effects.size(); ++ei) {
      if (only && !only(ci, ei)) continue;
      for (const Side& side : p.sides[ei]) {
        SideResult w = walk_side(p.spec, static_cast<int>(ei), p.nominal_levels[ei], side, outcome);
        for (const auto& [at, seeds] : w.requests)
          for (int k : seeds) {
            const Item item{name, at, k};
            if (requested.insert(p.id(item)).second) c.requests.push_back(item);
          }
        complete = complete && w.done;
        walks[ei].push_back(std::move(w));
      }
    }
    c.scores.push_back(complete && !only ? score_of(p.spec, p.sides, walks) : Score{});
    c.walks.push_back(std::move(walks));
  }
  c.episodes = used.size();
  // The full grid: every level of every side (and, with refine, every step of the refinement grid between the
  // last passing and first failing level), N seeds each, the nominal once per controller.
  std::size_t levels = 1;
  for (std::size_t ei = 0; ei < p.spec.effects.size(); ++ei)
    for (const Side& side : p.sides[ei]) levels += side.levels.size();
  c.full_grid = levels * static_cast<std::size_t>(p.spec.seed_count) * p.controllers.size();
  for (const auto& walks : c.walks)
    for (std::size_t ei = 0; ei < walks.size(); ++ei)
      for (const SideResult& w : walks[ei])
        if (w.done && p.spec.effects[ei].refine > 0 && w.breaking && w.first_failing)
          c.full_grid += static_cast<std::size_t>(p.spec.seed_count) *
                         static_cast<std::size_t>(std::max(0.0, std::ceil(std::abs(*w.first_failing - *w.breaking) / p.spec.effects[ei].refine - 1e-9) - 1));
  return c;
}

study::StudyKey study_key(const StressPlan& p) {
  study::StudyKey key;
  key.kind = "stress";
  key.spec = {{"stress", p.spec.resolved_yaml}, {"scenario", p.resolved_scenario_yaml}};
  json tuned = json::object();
  if (p.options.tuned)
    for (const auto& [name, block] : p.options.tuned->blocks) tuned[name] = outputs::yaml_text(block);
  key.overrides = {{"preset", p.preset},   {"controllers", p.controllers}, {"set", p.options.sets},
                   {"tuned", tuned},       {"plugins", p.options.plugins}, {"figures", p.options.figures},
                   {"seeds", p.spec.seed_count}};
  key.plugins = host::plugin_fingerprints(host::scenario_catalog(
      sim::load_scenario(p.options.scenario_path, base_overrides(p.options, p.controllers)), p.options.plugins));
  key.source = {{"scenario_file", fs::absolute(p.options.scenario_path).lexically_normal().string()},
                {"spec_file", p.options.spec_path.empty() ? std::string() : fs::absolute(p.options.spec_path).lexically_normal().string()},
                {"tuned_dir", p.options.tuned_dir},
                {"preset", p.options.preset.value_or("")},
                {"seeds", p.options.seeds}};
  return key;
}

std::string default_out(const StressPlan& p) {
  if (!p.options.out_dir.empty()) return p.options.out_dir;
  return (fs::path("results") / (p.options.tuned ? "stress_tuned" : "stress") / p.scenario_name / p.preset).string();
}

}  // namespace ipbench::stress
