#include "table4/plan.hpp"

#include <filesystem>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "api/config.hpp"
#include "outputs/writers.hpp"
#include "engine/plant_samples.hpp"
#include "control/frequency.hpp"
#include "control/lti.hpp"

namespace ipbench::table4 {
using nlohmann::json;

namespace {

std::string num(double v) { return fmt::format("{:.17g}", v); }

// The paper's Table 4 columns, in its order.
const char* const kPaperOrder[] = {"pid", "fuzzy", "lqr", "hinf", "fsmc", "blqg", "kfmpc"};

// Largest value in (0, max] for which ok() holds, assuming ok is monotone: expand by doubling, then bisect.
// ok(v, fault) sets *fault for a run the controller itself failed (NaN, throw, ...): the answer then says so.
template <class Ok>
json bisect(Ok ok_with_fault, double first, double max, double tolerance) {
  json fault;
  auto ok = [&](double v) { return ok_with_fault(v, fault.is_null() ? &fault : nullptr); };
  double lo = 0.0, hi = first;
  int runs = 0;
  while (hi < max && (++runs, ok(hi))) {
    lo = hi;
    hi = std::min(2.0 * hi, max);
  }
  if (hi >= max && lo < max && (++runs, ok(max))) lo = hi = max;
  while (lo < hi && hi - lo > tolerance * std::max(lo, first * tolerance)) {
    const double mid = 0.5 * (lo + hi);
    ++runs;
    if (ok(mid)) lo = mid;
    else hi = mid;
  }
  json out = {{"largest_passing", lo}, {"first_failing", lo >= max ? json(nullptr) : json(hi)}, {"runs", runs},
              {"capped", lo >= max}};
  if (!fault.is_null()) {
    out["failed"] = true;
    out["failure_reason"] = fault["failure_reason"];
    out["failure_detail"] = fault["failure_detail"];
  }
  return out;
}

// Records the first run of a bisection that the controller failed.
void note_fault(const sim::RunResult& r, json* fault) {
  if (fault && sim::is_controller_fault(r.failure))
    *fault = {{"failure_reason", sim::failure_reason_name(r.failure)}, {"failure_detail", r.failure_detail}};
}

}  // namespace

const char* task_name(Task t) {
  switch (t) {
    case Task::nominal: return "nominal";
    case Task::noise: return "noise";
    case Task::pulse: return "pulse";
    case Task::angle: return "angle";
    case Task::monte_carlo: return "monte_carlo";
    case Task::linear: return "linear";
  }
  return "";
}

std::string Item::id() const { return fmt::format("{}/{}/{}/{}", preset, controller, task_name(task), index); }

std::vector<std::string> column_order(const engine::Catalog& catalog) {
  std::vector<std::string> out;
  auto listed = [&](const std::string& name) {
    return std::any_of(catalog.begin(), catalog.end(), [&](const ControllerFactory& f) { return f.name == name; });
  };
  for (const char* name : kPaperOrder)
    if (listed(name)) out.push_back(name);
  for (const auto& f : catalog)
    if (std::find(out.begin(), out.end(), f.name) == out.end()) out.push_back(f.name);
  return out;
}

Table4Plan make_plan(Table4Spec spec, engine::Catalog catalog, std::vector<std::string> presets,
                     std::vector<std::string> sets, const std::vector<std::string>& only) {
  Table4Plan p{std::move(spec), std::move(catalog), {}, std::move(presets), {}, std::move(sets), {}, {}};
  p.controllers = column_order(p.catalog);
  for (const auto& c : only)
    if (std::find(p.controllers.begin(), p.controllers.end(), c) == p.controllers.end())
      throw ConfigError("--controller " + c + ": not a registered controller; registered: " + json(p.controllers).dump());
  if (!only.empty())
    std::erase_if(p.controllers, [&](const std::string& c) { return std::find(only.begin(), only.end(), c) == only.end(); });
  for (const auto& a : p.sets) {
    if (a.rfind("controllers.", 0) != 0) continue;
    const std::string name = a.substr(12, a.find_first_of(".=", 12) - 12);
    if (std::find(p.controllers.begin(), p.controllers.end(), name) == p.controllers.end())
      throw ConfigError("--set " + a + ": '" + name + "' is not a controller of this table; its controllers: " +
                        json(p.controllers).dump());
  }
  for (const auto& preset : p.presets)
    for (const auto& c : p.controllers) {
      p.items.push_back({preset, c, Task::nominal, 0});
      for (size_t i = 0; i < p.spec.noise_levels.size(); ++i) p.items.push_back({preset, c, Task::noise, int(i)});
      p.items.push_back({preset, c, Task::pulse, 0});
      p.items.push_back({preset, c, Task::angle, 0});
      p.items.push_back({preset, c, Task::linear, 0});
      for (int k = 0; k < p.spec.mc_plants; ++k) p.items.push_back({preset, c, Task::monte_carlo, k});
    }
  return p;
}

json failed_item_json(const Item& it, const engine::WorkerFailure& f) {
  json j;
  switch (it.task) {
    case Task::nominal:
    case Task::noise:
    case Task::monte_carlo:
      j = outputs::metrics_json(engine::failed_run(f));
      if (it.task == Task::monte_carlo) j["within_stable_range"] = false;
      return j;
    case Task::pulse:
    case Task::angle:
      j = {{"largest_passing", nullptr}, {"first_failing", nullptr}, {"runs", 0}, {"capped", false}};
      break;
    case Task::linear:
      j = {{"linear", false}};
      break;
  }
  j["failed"] = true;
  j["failure_reason"] = sim::failure_reason_name(f.reason);
  j["failure_detail"] = f.detail;
  return j;
}

Table4Runner::Table4Runner(const Table4Plan& plan) : spec_(plan.spec) {
  for (const auto& a : plan.sets)
    if (a.rfind("controllers.", 0) != 0) sets_.push_back(a);
  for (const auto& preset : plan.presets) {
    // The controllers' blocks: the base scenario's, with --set controllers.NAME.KEY applied (its source records
    // those keys, so a bad value is reported as "--set controllers.NAME.KEY").
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.set = plan.sets;
    o.controllers = plan.controllers;
    o.require_controllers = false;
    if (const auto t = plan.tuned.find(preset); t != plan.tuned.end()) o.tuned = t->second;
    sim::Scenario base = sim::load_scenario(spec_.base_scenario, o);
    for (const auto& e : base.controllers) entries_[preset][e.name] = e;
    base.controllers.clear();  // items configure their own controllers
    presets_.emplace(preset, engine::Experiment(std::move(base), plan.catalog));
  }
}

const sim::ControllerEntry& Table4Runner::entry(const std::string& preset, const std::string& name) const {
  const auto& entries = entries_.at(preset);
  const auto it = entries.find(name);
  if (it == entries.end()) throw ConfigError("table4: controller " + name + " is not a column of this table");
  return it->second;
}

sim::Scenario Table4Runner::variant(const std::string& preset, std::vector<std::string> sets) const {
  sim::ScenarioOverrides o;
  o.preset = preset;
  // The command line's --set first, so the item's own assignments (noise level, pulse) win where both set a key.
  o.set = sets_;
  o.set.insert(o.set.end(), sets.begin(), sets.end());
  o.require_controllers = false;
  o.controllers = {"none"};
  sim::Scenario s = sim::load_scenario(spec_.base_scenario, o);
  s.controllers.clear();  // items configure their own controllers
  return s;
}

sim::RunResult Table4Runner::simulate(const std::string& preset, const std::string& name, const sim::Scenario& s,
                                      const plant::CartPoleModel* model) const {
  const engine::Experiment& ex = presets_.at(preset);
  engine::ConfiguredController cc = ex.configure(entry(preset, name));
  return engine::Experiment::run(*cc.controller, s, model ? *model : ex.model());
}

bool Table4Runner::pulse_ok(const std::string& preset, Controller& controller, double amplitude, json* fault) const {
  // A run whose abs(theta) leaves the stable range has its answer (not ok): it stops there, as a failure at that
  // limit, instead of simulating the rest of the episode. The verdict is the same, since ok needs both no failure
  // and max abs(theta) <= the range. (A controller fault that would have come later in such a run is not seen.)
  const double stop_rad = std::min(spec_.stable_range_rad, presets_.at(preset).scenario().failure.max_abs_theta_rad);
  const sim::Scenario s = variant(preset, {fmt::format("disturbances=[{{type: pulse, start_s: {}, duration_s: {}, "
                                                       "amplitude_N: {}}}]",
                                                       num(spec_.pulse_start_s), num(spec_.pulse_duration_s),
                                                       num(amplitude)),
                                           "sensors.noise_percent=" + num(spec_.pulse_noise_percent),
                                           "failure.max_abs_theta_rad=" + num(stop_rad)});
  const sim::RunResult r = engine::Experiment::run(controller, s, presets_.at(preset).model());
  note_fault(r, fault);
  return r.failure == sim::FailureReason::none && r.metrics.max_abs_theta_rad <= spec_.stable_range_rad;
}

bool Table4Runner::angle_ok(const std::string& preset, Controller& controller, double theta0, json* fault) const {
  const sim::Scenario s = variant(preset, {"disturbances=[]", "sensors.noise_percent=0",
                                           "plant.initial_state.theta=" + num(theta0),
                                           "duration_s=" + num(spec_.angle_duration_s),
                                           "failure.max_abs_theta_rad=" + num(std::max(1.5, 1.25 * spec_.angle_max_rad))});
  const sim::RunResult r = engine::Experiment::run(controller, s, presets_.at(preset).model());
  note_fault(r, fault);
  return r.failure == sim::FailureReason::none && r.metrics.settled;
}

json Table4Runner::linear_json(const std::string& preset, const std::string& name) const {
  const engine::Experiment& ex = presets_.at(preset);
  const DesignReport r = engine::watched_design_report(*ex.configure(entry(preset, name)).controller, ex.scenario());
  if (!r.state_space) return {{"linear", false}};
  const control::StateSpace plant = engine::plant_seen_by(ex.context(), r);
  // A discrete controller's loop is closed with the plant under a zero-order hold; its poles are reported as their
  // continuous equivalents ln(z) / T, so max_real_pole keeps its meaning. Margins are a continuous-time analysis.
  const engine::LoopPoles loop = engine::closed_loop_poles(ex.context(), r);
  const Eigen::VectorXcd& poles = loop.continuous_poles;
  double max_re = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < poles.size(); ++i) max_re = std::max(max_re, poles(i).real());
  const control::LoopMargins m =
      r.time_base.discrete ? control::LoopMargins{std::numeric_limits<double>::quiet_NaN(), 0.0,
                                                  std::numeric_limits<double>::quiet_NaN(), 0.0}
                           : control::loop_margins(plant, *r.state_space);
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"linear", true},
          {"max_real_pole", max_re},
          {"closed_loop_poles", outputs::complex_json(poles)},
          {"gain_margin_dB", finite(m.gain_margin_dB)},
          {"gain_margin_freq_rad_s", m.gain_margin_freq_rad_s},
          {"phase_margin_deg", finite(m.phase_margin_deg)},
          {"phase_margin_freq_rad_s", m.phase_margin_freq_rad_s}};
}

// The perturbed plant parameters of Monte Carlo sample k: one stream per sample, independent of sharding.
std::vector<std::string> Table4Runner::monte_carlo_sets(const std::string& preset, int k) const {
  return engine::perturbed_plant_sets(presets_.at(preset).model().parameters(), spec_.mc_seed, k, spec_.mc_uncertainty);
}

json Table4Runner::run(const Item& it, double* step_cost_ns) const {
  // Wall time (step cost) is not in the JSON: results stay deterministic.
  switch (it.task) {
    case Task::nominal: {
      const sim::RunResult r = simulate(it.preset, it.controller, presets_.at(it.preset).scenario());
      if (step_cost_ns) *step_cost_ns = r.metrics.step_cost_ns;
      return outputs::metrics_json(r);
    }
    case Task::noise: {
      const double level = spec_.noise_levels.at(static_cast<size_t>(it.index));
      return outputs::metrics_json(simulate(it.preset, it.controller, variant(it.preset, {"sensors.noise_percent=" + num(level)})));
    }
    case Task::pulse: {
      engine::ConfiguredController cc = presets_.at(it.preset).configure(entry(it.preset, it.controller));
      return bisect([&](double a, json* fault) { return pulse_ok(it.preset, *cc.controller, a, fault); }, 1.0,
                    spec_.pulse_max_N, spec_.pulse_tolerance);
    }
    case Task::angle: {
      engine::ConfiguredController cc = presets_.at(it.preset).configure(entry(it.preset, it.controller));
      return bisect([&](double a, json* fault) { return angle_ok(it.preset, *cc.controller, a, fault); }, 0.05,
                    spec_.angle_max_rad, spec_.angle_tolerance);
    }
    case Task::monte_carlo: {
      const sim::Scenario s = variant(it.preset, monte_carlo_sets(it.preset, it.index));
      const plant::CartPoleModel perturbed = sim::load_plant(s);
      json j = outputs::metrics_json(simulate(it.preset, it.controller, s, &perturbed));
      j["within_stable_range"] = !j["failed"].get<bool>() && j["max_abs_theta_rad"].get<double>() <= spec_.stable_range_rad;
      return j;
    }
    case Task::linear:
      return linear_json(it.preset, it.controller);
  }
  return {};
}

}  // namespace ipbench::table4
