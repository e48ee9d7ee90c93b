#include "report/table4.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "control/frequency.hpp"
#include "control/lti.hpp"
#include "report/figures.hpp"
#include "sim/app.hpp"
#include "sim/outputs.hpp"
#include "sim/plugin_loader.hpp"

namespace ipbench::report {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---------------------------------------------------------------------------------------------------------
// The specification (scenarios/table4.yaml).

struct Spec {
  std::string file;
  std::string base_scenario;
  double stable_range_rad = 0.05;
  std::vector<double> noise_levels;
  double pulse_start_s = 1.0, pulse_duration_s = 0.1, pulse_noise_percent = 0.0, pulse_max_N = 200.0,
         pulse_tolerance = 0.01;
  int mc_plants = 200;
  std::uint64_t mc_seed = 2020;
  double mc_uncertainty = 0.3;
  double angle_max_rad = 1.2, angle_tolerance = 0.01, angle_duration_s = 6.0;
  std::vector<double> figure_forces;
  YAML::Node resolved;
};

Spec load_spec(const std::string& path) {
  auto src = std::make_shared<ConfigSource>();
  src->file = path;
  ConfigBlock top(load_yaml_file(path), src, "");
  Spec s;
  s.file = path;
  const std::string base = top.get_string("base_scenario");
  s.base_scenario = (fs::path(path).parent_path() / base).lexically_normal().string();
  if (!fs::exists(s.base_scenario)) top.fail("base_scenario", "an existing scenario file relative to " + path);
  s.stable_range_rad = top.get_double("stable_range_rad", 0.05, Range::positive());
  const YAML::Node levels = top.raw("noise_levels_percent");
  if (!levels.IsDefined() || !levels.IsSequence() || levels.size() == 0)
    top.fail("noise_levels_percent", "a list of noise levels in %");
  for (const auto& v : levels) {
    if (!v.IsScalar()) top.fail("noise_levels_percent", "a list of numbers");
    s.noise_levels.push_back(v.as<double>());
  }
  ConfigBlock pb = top.child("pulse_bisection");
  s.pulse_start_s = pb.get_double("start_s", 1.0, Range::non_negative());
  s.pulse_duration_s = pb.get_double("duration_s", 0.1, Range::positive());
  s.pulse_noise_percent = pb.get_double("noise_percent", 0.0, Range::non_negative());
  s.pulse_max_N = pb.get_double("max_N", 200.0, Range::positive());
  s.pulse_tolerance = pb.get_double("relative_tolerance", 0.01, Range{0.0, 0.5, true});
  pb.finish();
  ConfigBlock mc = top.child("monte_carlo");
  s.mc_plants = mc.get_int("plants", 200, Range::closed(1, 100000));
  s.mc_seed = static_cast<std::uint64_t>(mc.get_int("seed", 2020, Range::non_negative()));
  s.mc_uncertainty = mc.get_double("uncertainty", 0.3, Range{0.0, 0.95, false});
  mc.finish();
  ConfigBlock ab = top.child("initial_angle_bisection");
  s.angle_max_rad = ab.get_double("max_rad", 1.2, Range{0.0, 3.0, true});
  s.angle_tolerance = ab.get_double("relative_tolerance", 0.01, Range{0.0, 0.5, true});
  s.angle_duration_s = ab.get_double("duration_s", 6.0, Range::positive());
  ab.finish();
  const YAML::Node forces = top.raw("figure_forces_N");
  if (forces.IsDefined()) {
    if (!forces.IsSequence()) top.fail("figure_forces_N", "a list of forces [N]");
    for (const auto& f : forces) s.figure_forces.push_back(f.as<double>());
  }
  top.finish();
  s.resolved = top.resolved();
  return s;
}

std::string num(double v) { return fmt::format("{:.17g}", v); }

// ---------------------------------------------------------------------------------------------------------
// Work items.

enum class Task { nominal, noise, pulse, angle, monte_carlo, linear };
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

struct Item {
  std::string preset;
  std::string controller;
  Task task;
  int index = 0;  // noise level or Monte Carlo plant
  std::string id() const { return fmt::format("{}/{}/{}/{}", preset, controller, task_name(task), index); }
};

// Shared, read-only inputs of one preset.
struct PresetContext {
  std::string preset;
  sim::Scenario base;
  std::unique_ptr<plant::CartPoleModel> model;
  ControllerContext design_context;
};

struct Runner {
  const Spec& spec;
  const std::vector<ControllerFactory>& catalog;
  std::map<std::string, PresetContext> presets;

  sim::Scenario variant(const std::string& preset, std::vector<std::string> sets) const {
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.set = std::move(sets);
    o.require_controllers = false;
    o.controllers = {"none"};
    return sim::load_scenario(spec.base_scenario, o);
  }

  sim::ConfiguredController make(const PresetContext& pc, const std::string& name) const {
    return sim::configure_controller(pc.base, sim::ControllerEntry{name, name, YAML::Node()}, catalog,
                                     pc.design_context);
  }

  sim::RunResult simulate(const PresetContext& pc, const std::string& name, const sim::Scenario& s,
                          const plant::CartPoleModel* model = nullptr) const {
    sim::ConfiguredController cc = make(pc, name);
    sim::ClosedLoop loop(model ? *model : *pc.model, s, *cc.controller);
    return loop.run();
  }

  static json run_json(const sim::RunResult& r) {
    return sim::metrics_json(r);  // wall time (step cost) is not in it: results stay deterministic
  }

  bool pulse_ok(const PresetContext& pc, const std::string& name, double amplitude) const {
    const sim::Scenario s = variant(pc.preset, {fmt::format("disturbances=[{{type: pulse, start_s: {}, duration_s: {}, "
                                                            "amplitude_N: {}}}]",
                                                            num(spec.pulse_start_s), num(spec.pulse_duration_s),
                                                            num(amplitude)),
                                                "sensors.noise_percent=" + num(spec.pulse_noise_percent)});
    const sim::RunResult r = simulate(pc, name, s);
    return r.failure == sim::FailureReason::none && r.metrics.max_abs_theta_rad <= spec.stable_range_rad;
  }

  bool angle_ok(const PresetContext& pc, const std::string& name, double theta0) const {
    const sim::Scenario s = variant(pc.preset, {"disturbances=[]", "sensors.noise_percent=0",
                                                "plant.initial_state.theta=" + num(theta0),
                                                "duration_s=" + num(spec.angle_duration_s),
                                                "failure.max_abs_theta_rad=" + num(std::max(1.5, 1.25 * spec.angle_max_rad))});
    const sim::RunResult r = simulate(pc, name, s);
    return r.failure == sim::FailureReason::none && r.metrics.settled;
  }

  // Largest value in (0, max] for which ok() holds, assuming ok is monotone: expand by doubling, then bisect.
  template <class Ok>
  static json bisect(Ok ok, double first, double max, double tolerance) {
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
    return {{"largest_passing", lo}, {"first_failing", lo >= max ? json(nullptr) : json(hi)}, {"runs", runs},
            {"capped", lo >= max}};
  }

  json linear_json(const PresetContext& pc, const std::string& name) const {
    sim::ConfiguredController cc = make(pc, name);
    const DesignReport r = cc.controller->design_report();
    if (!r.state_space) return {{"linear", false}};
    const control::StateSpace plant = sim::plant_seen_by(pc.design_context, r);
    const Eigen::VectorXcd poles = control::sorted_eigenvalues(control::closed_loop_matrix(plant, *r.state_space));
    double max_re = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < poles.size(); ++i) max_re = std::max(max_re, poles(i).real());
    const control::LoopMargins m = control::loop_margins(plant, *r.state_space);
    auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    return {{"linear", true},
            {"max_real_pole", max_re},
            {"closed_loop_poles", sim::complex_json(poles)},
            {"gain_margin_dB", finite(m.gain_margin_dB)},
            {"gain_margin_freq_rad_s", m.gain_margin_freq_rad_s},
            {"phase_margin_deg", finite(m.phase_margin_deg)},
            {"phase_margin_freq_rad_s", m.phase_margin_freq_rad_s}};
  }

  // The perturbed plant parameters of Monte Carlo sample k: one stream per sample, independent of sharding.
  std::vector<std::string> mc_sets(const PresetContext& pc, int k) const {
    std::mt19937_64 rng(spec.mc_seed * 1000003ULL + static_cast<std::uint64_t>(k));
    std::uniform_real_distribution<double> u(1.0 - spec.mc_uncertainty, 1.0 + spec.mc_uncertainty);
    const control::CartPoleParameters p = pc.model->parameters();
    const double factors[5] = {u(rng), u(rng), u(rng), u(rng), u(rng)};
    return {"plant.cart_mass_kg=" + num(p.cart_mass_kg * factors[0]),
            "plant.pole_mass_kg=" + num(p.pole_mass_kg * factors[1]),
            "plant.pole_inertia_kgm2=" + num(p.pole_inertia_kgm2 * factors[2]),
            "plant.pole_com_length_m=" + num(p.pole_com_length_m * factors[3]),
            "plant.cart_damping_Nspm=" + num(p.cart_damping_Nspm * factors[4])};
  }

  json run(const Item& it, double* step_cost_ns) const {
    const PresetContext& pc = presets.at(it.preset);
    switch (it.task) {
      case Task::nominal: {
        sim::ConfiguredController cc = make(pc, it.controller);
        sim::ClosedLoop loop(*pc.model, pc.base, *cc.controller);
        const sim::RunResult r = loop.run();
        if (step_cost_ns) *step_cost_ns = r.metrics.step_cost_ns;
        return run_json(r);
      }
      case Task::noise: {
        const double level = spec.noise_levels.at(static_cast<size_t>(it.index));
        return run_json(simulate(pc, it.controller, variant(it.preset, {"sensors.noise_percent=" + num(level)})));
      }
      case Task::pulse:
        return bisect([&](double a) { return pulse_ok(pc, it.controller, a); }, 1.0, spec.pulse_max_N,
                      spec.pulse_tolerance);
      case Task::angle:
        return bisect([&](double a) { return angle_ok(pc, it.controller, a); }, 0.05, spec.angle_max_rad,
                      spec.angle_tolerance);
      case Task::monte_carlo: {
        const sim::Scenario s = variant(it.preset, mc_sets(pc, it.index));
        const plant::CartPoleModel perturbed = sim::load_plant(s);
        json j = run_json(simulate(pc, it.controller, s, &perturbed));
        j["within_stable_range"] = !j["failed"].get<bool>() && j["max_abs_theta_rad"].get<double>() <= spec.stable_range_rad;
        return j;
      }
      case Task::linear:
        return linear_json(pc, it.controller);
    }
    return {};
  }
};

// ---------------------------------------------------------------------------------------------------------
// Columns and paper values.

// The paper's column order, then everything else in registry order.
const std::vector<std::pair<std::string, std::string>> kPaperColumns = {
    {"pid", "PID [5]"},   {"fuzzy", "Fuzzy [7]"}, {"lqr", "LQR [9]"},           {"hinf", "Hinf [15]"},
    {"fsmc", "FSM [18]"}, {"blqg", "BLQG [19]"},  {"kfmpc", "KFMPC (proposed)"}};

std::vector<std::string> column_order(const std::vector<ControllerFactory>& catalog) {
  std::vector<std::string> out;
  for (const auto& [name, _] : kPaperColumns)
    if (std::any_of(catalog.begin(), catalog.end(), [&](const ControllerFactory& f) { return f.name == name; }))
      out.push_back(name);
  for (const auto& f : catalog)
    if (std::find(out.begin(), out.end(), f.name) == out.end()) out.push_back(f.name);
  return out;
}

std::string paper_column(const std::string& controller) {
  for (const auto& [name, col] : kPaperColumns)
    if (name == controller) return col;
  return "";
}

// data/table4_paper.csv: metric -> paper column -> text.
std::map<std::string, std::map<std::string, std::string>> load_paper_values(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the paper's Table 4 values");
  std::map<std::string, std::map<std::string, std::string>> out;
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    return cells;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    if (cells.empty()) continue;
    for (size_t i = 1; i < cells.size() && i < header.size(); ++i) out[cells[0]][header[i]] = cells[i];
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Aggregation into rows.

struct Row {
  std::string key, label, unit, paper_key;  // paper_key: row of table4_paper.csv ("" if none)
  std::map<std::string, json> values;       // controller -> value (number, bool, string or null)
};

std::vector<Row> build_rows(const Spec& spec, const std::string& preset, const std::vector<std::string>& controllers,
                            const std::map<std::string, json>& results) {
  auto get = [&](const std::string& c, Task t, int i) -> const json& {
    return results.at(Item{preset, c, t, i}.id());
  };
  std::vector<Row> rows;
  auto add = [&](std::string key, std::string label, std::string unit, std::string paper_key, auto fn) {
    Row r{std::move(key), std::move(label), std::move(unit), std::move(paper_key), {}};
    for (const auto& c : controllers) r.values[c] = fn(c);
    rows.push_back(std::move(r));
  };
  auto metric = [&](Task t, int i, const char* k) { return [&, t, i, k](const std::string& c) { return get(c, t, i)[k]; }; };
  add("applied_force_N", "applied force", "N", "applied_force_N", [](const std::string&) { return json(1.0); });
  add("settling_time_s", "settling time", "s", "settling_time_s", metric(Task::nominal, 0, "settling_time_s"));
  add("overshoot_peak_rad", "overshoot peak", "rad", "overshoot_peak_rad", metric(Task::nominal, 0, "overshoot_rad"));
  add("undershoot_peak_rad", "undershoot peak", "rad", "undershoot_peak_rad", metric(Task::nominal, 0, "undershoot_rad"));
  add("steady_state_error_rad", "steady-state error, mean abs(theta) over the last 1 s", "rad",
      "steady_state_error_percent", metric(Task::nominal, 0, "steady_state_error_rad"));
  add("failed", "failed", "", "", metric(Task::nominal, 0, "failed"));
  std::string levels;
  for (double l : spec.noise_levels) levels += (levels.empty() ? "" : " ") + fmt::format("{:g}", l);
  add("noise_percent", "sensor noise (paper: what its source used; ours: the sweep below)", "%", "noise_percent",
      [&](const std::string&) { return json(levels); });
  for (size_t i = 0; i < spec.noise_levels.size(); ++i) {
    const std::string lvl = fmt::format("{:g}", spec.noise_levels[i]);
    add("peak_rad_noise_" + lvl, "peak abs(theta) at " + lvl + " % noise", "rad", "",
        metric(Task::noise, static_cast<int>(i), "max_abs_theta_rad"));
    add("settling_time_s_noise_" + lvl, "settling time at " + lvl + " % noise", "s", "",
        metric(Task::noise, static_cast<int>(i), "settling_time_s"));
  }
  add("max_pulse_N", "largest 0.1 s pulse keeping abs(theta) <= 0.05 rad", "N", "robustness",
      [&](const std::string& c) { return get(c, Task::pulse, 0)["largest_passing"]; });
  add("mc_share_within", fmt::format("Monte Carlo: share of {} plants (+/-{:g} %) within 0.05 rad", spec.mc_plants,
                                     100 * spec.mc_uncertainty),
      "", "", [&](const std::string& c) {
        int ok = 0;
        for (int k = 0; k < spec.mc_plants; ++k) ok += get(c, Task::monte_carlo, k)["within_stable_range"].get<bool>();
        return json(static_cast<double>(ok) / spec.mc_plants);
      });
  add("mc_worst_peak_rad", "Monte Carlo: worst peak abs(theta)", "rad", "", [&](const std::string& c) {
    double worst = 0.0;
    for (int k = 0; k < spec.mc_plants; ++k)
      worst = std::max(worst, get(c, Task::monte_carlo, k)["max_abs_theta_rad"].get<double>());
    return json(worst);
  });
  auto lin = [&](const char* k) {
    return [&, k](const std::string& c) {
      const json& j = get(c, Task::linear, 0);
      return j["linear"].get<bool>() ? j[k] : json("n/a");
    };
  };
  add("max_real_pole", "largest real part of the linearized closed-loop poles", "1/s", "stability", lin("max_real_pole"));
  add("gain_margin_dB", "gain margin at the plant input", "dB", "", lin("gain_margin_dB"));
  add("phase_margin_deg", "phase margin at the plant input", "deg", "", lin("phase_margin_deg"));
  add("max_initial_angle_rad", "largest initial angle brought back (nonlinear plant)", "rad", "",
      [&](const std::string& c) { return get(c, Task::angle, 0)["largest_passing"]; });
  add("control_energy_N2s", "control effort, integral of u^2", "N^2 s", "", metric(Task::nominal, 0, "control_energy_N2s"));
  add("max_abs_u_N", "peak abs(u)", "N", "", metric(Task::nominal, 0, "max_abs_u_N"));
  return rows;
}

std::string cell(const json& v, int digits = 4) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return fmt::format("{:.{}g}", v.get<double>(), digits);
}

// ---------------------------------------------------------------------------------------------------------
// Writers.

std::string yaml_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return std::string(e.c_str()) + "\n";
}

void write_preset(const Spec& spec, const PresetContext& pc, const std::vector<std::string>& controllers,
                  const std::map<std::string, json>& results, const std::map<std::string, double>& timing,
                  const std::map<std::string, std::map<std::string, std::string>>& paper, const fs::path& dir,
                  const Runner& runner, bool figures, std::ostream& log) {
  const std::vector<Row> rows = build_rows(spec, pc.preset, controllers, results);
  const std::string disturbance = pc.base.disturbances.describe();
  const std::string caption = fmt::format(
      "Plant: MuJoCo cart-pole, preset `{}`. Disturbance: {}. Sensor noise: {} (std = level/100 x full scale: "
      "theta 0.05 rad, x 0.1 m), seed {}. Metrics on the true state: settling band max(2 % of peak, {:g} rad); "
      "overshoot = largest abs(theta) on the side of the first excursion, undershoot = the other side; steady-state "
      "error = mean abs(theta) over the last {:g} s. Cells read paper / ours; '-' = not given or did not settle.",
      pc.preset, disturbance,
      pc.base.sensors.noise_percent ? fmt::format("{:g} %", *pc.base.sensors.noise_percent) : std::string("absolute"),
      pc.base.seed, pc.base.metrics.band_floor_rad, pc.base.metrics.steady_window_s);
  // Markdown.
  std::string md = fmt::format("# Table 4 regenerated, preset `{}`\n\n{}\n\n", pc.preset, caption);
  md += "| metric | unit |";
  for (const auto& c : controllers) md += " " + (paper_column(c).empty() ? c : paper_column(c) + " `" + c + "`") + " |";
  md += "\n|---|---|";
  for (size_t i = 0; i < controllers.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& r : rows) {
    md += "| " + r.label + " | " + r.unit + " |";
    for (const auto& c : controllers) {
      std::string p;
      const std::string pc_col = paper_column(c);
      if (!r.paper_key.empty() && !pc_col.empty() && paper.count(r.paper_key) && paper.at(r.paper_key).count(pc_col))
        p = paper.at(r.paper_key).at(pc_col);
      md += " " + (p.empty() ? cell(r.values.at(c)) : p + " / " + cell(r.values.at(c))) + " |";
    }
    md += "\n";
  }
  md += "\nPaper values are copied from `data/table4_paper.csv` (the paper took them from other papers with other "
        "plants; its steady-state error is in %, its noise column is the noise each source used, its robustness and "
        "stability rows are words). Definitions of every row: docs/table4.md. Controller compute time per step is "
        "wall time and machine-dependent, so it is in `timing.csv`, not here.\n";
  // CSV (long form) and JSON.
  std::string csv = "metric,unit,controller,paper,ours\n";
  json jrows = json::array();
  for (const auto& r : rows) {
    json jr = {{"metric", r.key}, {"label", r.label}, {"unit", r.unit}, {"values", json::object()}};
    for (const auto& c : controllers) {
      std::string p;
      const std::string pc_col = paper_column(c);
      if (!r.paper_key.empty() && !pc_col.empty() && paper.count(r.paper_key) && paper.at(r.paper_key).count(pc_col))
        p = paper.at(r.paper_key).at(pc_col);
      const json& v = r.values.at(c);
      const std::string ours = v.is_number() ? fmt::format("{:.9g}", v.get<double>()) : cell(v);
      csv += fmt::format("{},{},{},{},{}\n", r.key, r.unit, c, p.find(',') == std::string::npos ? p : "\"" + p + "\"", ours);
      jr["values"][c] = {{"paper", p.empty() ? json(nullptr) : json(p)}, {"ours", v}};
    }
    jrows.push_back(jr);
  }
  json provenance = sim::provenance_json();
  provenance["spec"] = spec.file;
  provenance["base_scenario"] = spec.base_scenario;
  provenance["seed"] = pc.base.seed;
  provenance["monte_carlo_seed"] = spec.mc_seed;
  provenance["date_is"] = "commit date of git_revision, not the clock, so reruns of the same code write the same bytes";
  const json table = {{"preset", pc.preset}, {"caption", caption}, {"controllers", controllers}, {"rows", jrows},
                      {"provenance", provenance}};
  std::string timing_csv = "controller,step_cost_ns_median\n";
  for (const auto& c : controllers) {
    const auto it = timing.find(Item{pc.preset, c, Task::nominal, 0}.id());
    timing_csv += fmt::format("{},{}\n", c, it == timing.end() ? std::string("") : fmt::format("{:.0f}", it->second));
  }
  // Resolved scenario: the base with every controller's resolved block.
  YAML::Node resolved = YAML::Clone(pc.base.resolved);
  for (const auto& c : controllers) {
    const sim::ConfiguredController cc = runner.make(pc, c);
    resolved["controllers"][c] = cc.resolved_block;
  }
  sim::write_file_atomic((dir / "table4.md").string(), md);
  sim::write_file_atomic((dir / "table4.csv").string(), csv);
  sim::write_file_atomic((dir / "table4.json").string(), table.dump(2) + "\n");
  sim::write_file_atomic((dir / "resolved_scenario.yaml").string(),
                         "# Resolved from " + spec.base_scenario + " for preset " + pc.preset + " by ipbench table4.\n" +
                             yaml_text(resolved));
  sim::write_file_atomic((dir / "resolved_table4_spec.yaml").string(), yaml_text(spec.resolved));
  sim::write_file_atomic((dir / "provenance.json").string(), provenance.dump(2) + "\n");
  if (!timing.empty()) sim::write_file_atomic((dir / "timing.csv").string(), timing_csv);
  if (figures) {
    FigureInputs in;
    in.preset = pc.preset;
    in.controllers = controllers;
    in.forces_N = spec.figure_forces;
    in.out_dir = (dir / "figures").string();
    in.simulate = [&](const std::string& c, const std::vector<std::string>& sets) {
      const sim::Scenario s = runner.variant(pc.preset, sets);
      return runner.simulate(pc, c, s);
    };
    in.simulate_open_loop = [&](const std::vector<std::string>& sets) {
      const sim::Scenario s = runner.variant(pc.preset, sets);
      struct Zero : Controller {
        void configure(ConfigBlock&, const ControllerContext&) override {}
        void reset() override {}
        StepStatus compute(const StepInput&, double& u) override {
          u = 0;
          return StepStatus::ok;
        }
        DesignReport design_report() const override { return {}; }
      } zero;
      sim::ClosedLoop loop(*pc.model, s, zero);
      return loop.run();
    };
    in.context = pc.design_context;
    in.design = [&](const std::string& c) { return runner.make(pc, c).controller->design_report(); };
    write_figures(in, log);
  }
  log << "wrote " << (dir / "table4.md").string() << "\n";
}

// ---------------------------------------------------------------------------------------------------------

struct Plan {
  Spec spec;
  std::vector<ControllerFactory> catalog;
  std::vector<std::string> controllers;
  std::vector<Item> items;
};

Plan make_plan(const Table4Options& o) {
  Plan p{load_spec(o.spec_path), sim::controller_catalog(o.plugins), {}, {}};
  p.controllers = column_order(p.catalog);
  for (const auto& preset : o.presets)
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

void prepare_presets(Runner& r, const std::vector<std::string>& presets) {
  for (const auto& preset : presets) {
    PresetContext pc;
    pc.preset = preset;
    pc.base = r.variant(preset, {});
    pc.model = std::make_unique<plant::CartPoleModel>(sim::load_plant(pc.base));
    pc.design_context = sim::make_context(pc.base, *pc.model);
    r.presets.emplace(preset, std::move(pc));
  }
}

// Runs the selected items on a pool of workers; results by item id.
void run_items(const Runner& runner, const std::vector<const Item*>& todo, int jobs, std::map<std::string, json>& results,
               std::map<std::string, double>& timing, std::ostream& log) {
  std::vector<json> out(todo.size());
  std::vector<double> cost(todo.size(), -1.0);
  std::atomic<size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      try {
        double c = -1.0;
        out[i] = runner.run(*todo[i], todo[i]->task == Task::nominal ? &c : nullptr);
        cost[i] = c;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = todo[i]->id() + ": " + e.what();
        next = todo.size();
      }
      done.fetch_add(1);
    }
  };
  const bool tty = ::isatty(STDERR_FILENO);
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  size_t last_reported = 0;
  const auto start = std::chrono::steady_clock::now();
  while (done.load() < todo.size() && first_error.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 100 : 250));
    const size_t d = done.load();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (tty) {
      const int width = 40, filled = static_cast<int>(width * d / std::max<size_t>(todo.size(), 1));
      log << fmt::format("\r[{}{}] {}/{} items, {:.0f} s", std::string(filled, '#'), std::string(width - filled, ' '), d,
                         todo.size(), secs)
          << std::flush;
    } else if (d * 10 / std::max<size_t>(todo.size(), 1) > last_reported * 10 / std::max<size_t>(todo.size(), 1)) {
      log << fmt::format("progress: {}/{} items, {:.0f} s\n", d, todo.size(), secs) << std::flush;
      last_reported = d;
    }
  }
  for (auto& t : pool) t.join();
  if (tty) log << "\n";
  if (!first_error.empty()) throw ConfigError(first_error);
  for (size_t i = 0; i < todo.size(); ++i) {
    results[todo[i]->id()] = out[i];
    if (cost[i] >= 0) timing[todo[i]->id()] = cost[i];
  }
}

int write_all(const Plan& plan, const Table4Options& o, Runner& runner, const std::map<std::string, json>& results,
              const std::map<std::string, double>& timing, std::ostream& log) {
  const auto paper = load_paper_values(std::string(IPBENCH_SOURCE_DIR) + "/data/table4_paper.csv");
  for (const auto& preset : o.presets)
    write_preset(plan.spec, runner.presets.at(preset), plan.controllers, results, timing, paper,
                 fs::path(o.out_dir) / preset, runner, o.figures, log);
  return 0;
}

int jobs_of(const Table4Options& o) {
  if (o.jobs > 0) return o.jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 2;
}

}  // namespace

int command_table4(const Table4Options& o, std::ostream& log) {
  const Plan plan = make_plan(o);
  Runner runner{plan.spec, plan.catalog, {}};
  prepare_presets(runner, o.presets);
  std::vector<const Item*> todo;
  for (size_t i = 0; i < plan.items.size(); ++i)
    if (o.shard_count == 0 || static_cast<int>(i % static_cast<size_t>(o.shard_count)) == o.shard_index - 1)
      todo.push_back(&plan.items[i]);
  log << fmt::format("table4: {} controllers x {} presets, {} of {} items, {} workers\n", plan.controllers.size(),
                     o.presets.size(), todo.size(), plan.items.size(), jobs_of(o));
  std::map<std::string, json> results;
  std::map<std::string, double> timing;
  run_items(runner, todo, jobs_of(o), results, timing, log);
  if (o.shard_count > 0) {
    json shard = {{"shard", o.shard_index}, {"of", o.shard_count}, {"presets", o.presets},
                  {"controllers", plan.controllers}, {"items", results}, {"timing_ns", timing}};
    const fs::path file = fs::path(o.out_dir) / fmt::format("shard-{}-of-{}.json", o.shard_index, o.shard_count);
    sim::write_file_atomic(file.string(), shard.dump(1) + "\n");
    log << "wrote " << file.string() << "\n";
    return 0;
  }
  return write_all(plan, o, runner, results, timing, log);
}

int command_merge(const std::vector<std::string>& dirs, const Table4Options& o_in, std::ostream& log) {
  std::map<std::string, json> results;
  std::map<std::string, double> timing;
  std::vector<std::string> presets, controllers;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) throw ConfigError(d + ": not a folder with shard-K-of-N.json files");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind("shard-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw ConfigError(d + ": no shard-K-of-N.json files in this folder");
    for (const auto& f : files) {
      std::ifstream in(f);
      json j;
      try {
        j = json::parse(in);
      } catch (const std::exception& e) {
        throw ConfigError(f.string() + ": not a shard file: " + e.what());
      }
      const auto p = j.at("presets").get<std::vector<std::string>>();
      const auto c = j.at("controllers").get<std::vector<std::string>>();
      if (presets.empty()) {
        presets = p;
        controllers = c;
      } else if (p != presets || c != controllers) {
        throw ConfigError(f.string() + ": shard of a different run (presets or controllers differ)");
      }
      for (const auto& [k, v] : j.at("items").items()) results[k] = v;
      for (const auto& [k, v] : j.at("timing_ns").items()) timing[k] = v.get<double>();
    }
  }
  Table4Options o = o_in;
  o.presets = presets;
  const Plan plan = make_plan(o);
  if (plan.controllers != controllers)
    throw ConfigError("merge: the shards ran controllers " + json(controllers).dump() + " but this ipbench has " +
                      json(plan.controllers).dump() + " (pass the same --plugin options)");
  for (const auto& it : plan.items)
    if (!results.count(it.id())) throw ConfigError("merge: missing result for item " + it.id() + " (a shard is missing)");
  Runner runner{plan.spec, plan.catalog, {}};
  prepare_presets(runner, o.presets);
  log << fmt::format("merge: {} items from {} folders\n", results.size(), dirs.size());
  return write_all(plan, o, runner, results, timing, log);
}

}  // namespace ipbench::report
