#include "tune/tune_report.hpp"

#include <fmt/format.h>
#include <mgl2/mgl.h>

#include <pagmo/utils/multi_objective.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "outputs/writers.hpp"
#include "plot/plot.hpp"
#include "sim/metric_descriptors.hpp"

namespace ipbench::tune {
using nlohmann::json;
using sim::MetricId;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, const char* f = "{:.4g}") { return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "-"; }

// per_seed: also the raw row of every test episode (for the default and the tuned block; front points and level
// picks give their means only, their rows would be most of the file).
// A metric's key: in a test episode's row (tune.cpp's test_block) and in the summary of those rows, which holds
// the count (failed, settled) or the mean (the numbers) of that metric over the episodes.
std::string key(sim::MetricId id) { return std::string(sim::metric(id).name); }

json test_json(const TestSummary& t, bool per_seed = true) {
  return {{"episodes", t.episodes},
          {key(MetricId::failed), t.failed},
          {key(MetricId::settled), t.settled},
          {"cost", t.cost},
          {key(MetricId::max_abs_theta_rad), t.max_abs_theta_rad},
          {key(MetricId::settling_time_s), std::isfinite(t.settling_time_s) ? json(t.settling_time_s) : json(nullptr)},
          {key(MetricId::control_energy), t.control_energy},
          {key(MetricId::max_abs_u), t.max_abs_u},
          {"first_failure", t.first_failure},
          {"per_seed", per_seed ? t.per_seed : json(nullptr)}};
}

json values_json(const std::vector<Tunable>& tunables, const std::vector<double>& values) {
  json j = json::object();
  for (std::size_t i = 0; i < tunables.size() && i < values.size(); ++i) j[tunables[i].key] = values[i];
  return j;
}

std::string effort_name(const TuningSpec& spec, const std::string& input_unit) {
  return sim::metric_heading(sim::metric(spec.front.effort_is_energy ? MetricId::control_energy : MetricId::max_abs_u),
                             input_unit);
}

// "settling default [s]": the column of a metric's default-setting value, beside its "tuned" column.
std::string default_heading(MetricId id, const std::string& input_unit) {
  const sim::MetricDescriptor& d = sim::metric(id);
  const std::string unit = sim::metric_unit(d, input_unit);
  return std::string(d.heading) + " default" + (unit.empty() ? "" : " [" + unit + "]");
}

}  // namespace

TestSummary test_summary(const json& rows) {
  TestSummary t;
  t.per_seed = rows;
  if (!rows.is_array()) {  // the worker failed
    t.first_failure = rows.value("worker_failure", std::string("worker failed")) + ": " + rows.value("detail", std::string());
    t.failed = t.episodes = 1;
    t.max_abs_theta_rad = t.settling_time_s = t.control_energy = t.max_abs_u = t.cost = kNaN;
    return t;
  }
  double settling = 0.0;
  for (const json& r : rows) {
    ++t.episodes;
    const bool failed = r.value(key(MetricId::failed), false);
    if (failed) {
      if (t.failed++ == 0)
        t.first_failure = fmt::format("seed {}{}: {}", r["seed"].get<std::uint64_t>(),
                                      r.value("plant", -1) >= 0 ? fmt::format(", plant {}", r.value("plant", -1)) : "",
                                      r.value("reason", std::string()));
    }
    if (!r.contains(key(MetricId::max_abs_theta_rad))) {  // the design failed: no run
      t.cost = t.max_abs_theta_rad = t.control_energy = t.max_abs_u = kNaN;
      continue;
    }
    t.cost += r["cost"].get<double>();
    t.max_abs_theta_rad += r[key(MetricId::max_abs_theta_rad)].get<double>();
    t.control_energy += r[key(MetricId::control_energy)].get<double>();
    t.max_abs_u += r[key(MetricId::max_abs_u)].get<double>();
    if (r.value(key(MetricId::settled), false) && !failed) {
      ++t.settled;
      settling += r[key(MetricId::settling_time_s)].get<double>();
    }
  }
  const double n = std::max(1, t.episodes);
  t.cost /= n;
  t.max_abs_theta_rad /= n;
  t.control_energy /= n;
  t.max_abs_u /= n;
  t.settling_time_s = t.settled > 0 ? settling / t.settled : kNaN;
  return t;
}

void summarize(ControllerTuning& r, const TuningSpec& spec) {
  const int K = spec.episodes_per_candidate();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t restart = 0; restart < r.candidates.size(); ++restart) {
    const json& log = r.candidates[restart];
    for (std::size_t i = 0; i < log.size(); ++i) {
      const double c = log[i]["cost"].get<double>();
      if (restart == 0 && i == 0) r.default_cost = c;
      if (c < best) {
        best = c;
        r.best = BestCandidate{log[i]["values"].get<std::vector<double>>(), c, static_cast<int>(restart), static_cast<int>(i), {}};
      }
      for (int k = 0; k < K; ++k) r.history.push_back(best);
    }
  }
  // The front: the non-dominated candidates that failed no tuning episode, pooled from every run of this command
  // (the NSGA-II runs and the CMA-ES runs: the same episodes for every controller).
  std::vector<pagmo::vector_double> points;
  std::vector<const json*> source;
  if (!spec.front.enabled) return;
  std::vector<const json*> logs;
  for (const json& log : r.front_candidates) logs.push_back(&log);
  for (const json& log : r.candidates) logs.push_back(&log);
  for (const json* log : logs)
    for (const json& c : *log) {
      if (c["failed_episodes"].get<int>() > 0) continue;
      points.push_back({c["front_cost"].get<double>(), c["effort"].get<double>()});
      source.push_back(&c);
    }
  // The front table: for each level, the smallest peak and the shortest settling reachable within it, chosen on the
  // tuning seeds among every candidate (front or not), to be reported on the test seeds.
  for (double level : spec.front.levels) {
    LevelPicks l;
    l.level = level;
    for (const json* log : logs)
      for (const json& c : *log) {
        if (c["failed_episodes"].get<int>() > 0 || !(c["effort"].get<double>() <= level)) continue;
        const double peak = c.value("peak_rad", kNaN);
        if (std::isfinite(peak) && (!l.best_peak || peak < l.best_peak->tuning_value))
          l.best_peak = LevelPick{c["values"].get<std::vector<double>>(), c["effort"].get<double>(), peak, {}};
        if (c.contains("settling_s") && c["settling_s"].is_number()) {
          const double settling = c["settling_s"].get<double>();
          if (!l.best_settling || settling < l.best_settling->tuning_value)
            l.best_settling = LevelPick{c["values"].get<std::vector<double>>(), c["effort"].get<double>(), settling, {}};
        }
      }
    r.levels.push_back(std::move(l));
  }
  if (points.empty()) return;
  std::vector<std::size_t> front;
  for (auto i : pagmo::non_dominated_front_2d(points)) front.push_back(static_cast<std::size_t>(i));
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return points[a][1] != points[b][1] ? points[a][1] < points[b][1] : a < b;
  });
  // Equal objectives (the same candidate found twice) count once.
  front.erase(std::unique(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return points[a] == points[b]; }),
              front.end());
  std::vector<std::size_t> chosen;
  const std::size_t m = static_cast<std::size_t>(spec.front.max_points);
  if (front.size() <= m) {
    chosen = front;
  } else {  // evenly spread by rank in effort, both ends kept
    std::set<std::size_t> picks;
    for (std::size_t i = 0; i < m; ++i) picks.insert(front[(i * (front.size() - 1) + (m - 1) / 2) / (m - 1)]);
    chosen.assign(picks.begin(), picks.end());
    std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) { return points[a][1] < points[b][1]; });
  }
  for (std::size_t i : chosen)
    r.front.push_back({(*source[i])["values"].get<std::vector<double>>(), points[i][0], points[i][1], {}});
}

std::string tuned_summary_line(const ControllerTuning& r, const std::string& input_unit) {
  if (!r.best) return fmt::format("{}: not tuned: {}", r.name, r.failures.empty() ? "no candidate" : r.failures.front());
  const TestSummary& d = r.default_test;
  const TestSummary& t = r.best->test;
  return fmt::format("{}: cost {} -> {} (tuning seeds); test seeds: peak {} -> {} rad, settling {} -> {} s, "
                     "energy {} -> {} {}^2 s, failed {} -> {} of {}{}",
                     r.name, num(r.default_cost), num(r.best->cost), num(d.max_abs_theta_rad), num(t.max_abs_theta_rad),
                     num(d.settling_time_s), num(t.settling_time_s), num(d.control_energy), num(t.control_energy), input_unit,
                     d.failed, t.failed, t.episodes, r.failures.empty() ? "" : " (" + r.failures.front() + ")");
}

namespace {

std::string seeds_text(const std::vector<std::uint64_t>& seeds) {
  std::string s;
  for (auto v : seeds) s += (s.empty() ? "" : ", ") + std::to_string(v);
  return s;
}

std::string how_made(const TuneReportInputs& in) {
  const TuningSpec& spec = in.spec;
  return fmt::format(
      "Made by `ipbench tune {}` (preset {}, revision {}). Objective: J = mean over the tuning episodes of "
      "int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = {}, w_x = {}, w_u = {}, plus {} x (1 + the "
      "fraction of the run not reached) per failed episode. Budget: {} episodes per controller ({} used by each: "
      "{} tuning seeds [{}]{} x {} candidates x {} restarts; CMA-ES, population {}, optimizer seed {}). "
      "Reported on the held-out test seeds [{}]{}.",
      in.scenario.file, in.scenario.preset, in.provenance.value("git_revision", std::string("unknown")), spec.cost.theta_weight,
      spec.cost.x_weight, spec.cost.u_weight, spec.cost.failure_penalty, spec.budget_episodes, spec.episodes_used(),
      spec.seeds.size(), seeds_text(spec.seeds),
      spec.plants > 0 ? fmt::format(" x {} Monte Carlo plants (+/-{} %, seed {})", spec.plants, 100 * spec.plant_uncertainty,
                                    spec.plant_seed)
                      : "",
      spec.candidates_per_restart(), spec.restarts, spec.population, spec.seed, seeds_text(spec.test_seeds),
      spec.plants > 0 ? fmt::format(" on {} other plants (seed {})", spec.plants, spec.plant_seed + 1) : "");
}

std::string png(mglGraph& gr) { return plot::png_from_rgb(gr.GetRGB(), gr.GetWidth(), gr.GetHeight()); }

void write_convergence(const TuneReportInputs& in) {
  mglGraph gr(0, 1200, 700);
  std::vector<plot::Series> series;
  for (const ControllerTuning& r : in.results) {
    plot::Series s;
    s.label = r.name;
    for (std::size_t e = 0; e < r.history.size(); ++e) {
      s.x.push_back(static_cast<double>(e + 1));
      s.y.push_back(r.history[e]);
    }
    series.push_back(std::move(s));
  }
  plot::panel(gr, series, fmt::format("Tuning, preset {}", in.scenario.preset), "episodes (tuning seeds)",
                "best J so far", true, false, "", -1.4, true);
  in.out->write("convergence.png", png(gr));
}

void write_front_figure(const TuneReportInputs& in) {
  mglGraph gr(0, 1400, 650);
  const std::string ylabels[2] = {sim::metric_heading(sim::metric(MetricId::max_abs_theta_rad)),
                                  sim::metric_heading(sim::metric(MetricId::settling_time_s))};
  for (int panel = 0; panel < 2; ++panel) {
    std::vector<plot::Series> series;
    for (std::size_t c = 0; c < in.results.size(); ++c) {
      const ControllerTuning& r = in.results[c];
      const std::string color = plot::plot_color(c);
      auto effort = [&](const TestSummary& t) { return in.spec.front.effort_is_energy ? t.control_energy : t.max_abs_u; };
      auto metric = [&](const TestSummary& t) { return panel == 0 ? t.max_abs_theta_rad : t.settling_time_s; };
      plot::Series line;
      line.label = r.name;
      line.style = color + "-o";
      for (const FrontPoint& p : r.front) {
        if (p.test.failed > 0) continue;
        line.x.push_back(effort(p.test));
        line.y.push_back(metric(p.test));
      }
      series.push_back(std::move(line));
      plot::Series marker;  // the default, as a large marker of the same colour
      marker.style = color + " x";
      marker.x.push_back(effort(r.default_test));
      marker.y.push_back(metric(r.default_test));
      series.push_back(std::move(marker));
    }
    gr.SubPlot(2, 1, panel);
    plot::panel(gr, series, fmt::format("Fronts, {}", in.scenario.preset), effort_name(in.spec, in.scenario.input_unit) + ", x: default",
                  ylabels[panel], panel == 0, true, "", -1.2, true);
  }
  in.out->write("front.png", png(gr));
}

std::string tuned_table_md(const TuneReportInputs& in) {
  std::string md = fmt::format("# Tuned beside default: {} (preset {})\n\n{}\n\n", in.scenario.name, in.scenario.preset, how_made(in));
  md += "Test-seed means; settling over the settled seeds. `-`: not reached.\n\n";
  md += "| controller | J default | J tuned |";
  for (MetricId id : {MetricId::max_abs_theta_rad, MetricId::settling_time_s, MetricId::control_energy,
                      MetricId::max_abs_u, MetricId::failed})
    md += " " + default_heading(id, in.scenario.input_unit) + " | tuned |";
  md += "\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ControllerTuning& r : in.results) {
    const TestSummary& d = r.default_test;
    const TestSummary t = r.best ? r.best->test : TestSummary{};
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}/{} | {} |\n", r.name, num(d.cost),
                      r.best ? num(t.cost) : "not tuned", num(d.max_abs_theta_rad), num(t.max_abs_theta_rad),
                      num(d.settling_time_s), num(t.settling_time_s), num(d.control_energy), num(t.control_energy),
                      num(d.max_abs_u), num(t.max_abs_u), d.failed, d.episodes,
                      r.best ? fmt::format("{}/{}", t.failed, t.episodes) : "-");
  }
  bool any = false;
  for (const ControllerTuning& r : in.results)
    for (const std::string& f : r.failures) {
      if (!any) md += "\nTuning runs that failed (their worker died; the controller's other runs stand):\n\n";
      any = true;
      md += "- " + r.name + ": " + f + "\n";
    }
  return md;
}

std::string tuned_table_csv(const ControllerTuning& r, const std::string& which, const TestSummary& t, double tuning_cost) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.name, which, tuning_cost, t.cost, t.max_abs_theta_rad,
                     std::isfinite(t.settling_time_s) ? fmt::format("{}", t.settling_time_s) : "", t.settled,
                     t.control_energy, t.max_abs_u, t.failed, t.episodes);
}

std::string front_md(const TuneReportInputs& in) {
  std::string md = fmt::format(
      "# Fronts: {} (preset {})\n\n{}\n\nThe front runs NSGA-II on (state cost, {}) with the same budget again, "
      "so every controller has 2 x the episodes above. For each effort level the table gives the smallest peak "
      "abs(theta) and the shortest settling time any candidate reached within that effort. Both are chosen on "
      "the tuning seeds, among every candidate that failed no tuning episode, and reported on the test seeds "
      "(means; the effort column is the test-seed effort of that candidate). The two may be different "
      "candidates: the front between them is in front.png and front/<controller>.csv.\n\n",
      in.scenario.name, in.scenario.preset, how_made(in), effort_name(in.spec, in.scenario.input_unit));
  auto eff = [&](const TestSummary& t) { return in.spec.front.effort_is_energy ? t.control_energy : t.max_abs_u; };
  md += "| controller | default: effort | peak [rad] | settling [s] |";
  for (double l : in.spec.front.levels)
    md += fmt::format(" <= {}: best peak [rad] | its effort | best settling [s] | its effort |", l);
  md += "\n|---|---|---|---|";
  for (std::size_t i = 0; i < in.spec.front.levels.size(); ++i) md += "---|---|---|---|";
  md += "\n";
  auto failed = [](const TestSummary& t) { return t.failed ? fmt::format(" ({} of {} failed)", t.failed, t.episodes) : std::string(); };
  for (const ControllerTuning& r : in.results) {
    const TestSummary& d = r.default_test;
    md += fmt::format("| {} | {} | {} | {} |", r.name, num(eff(d)), num(d.max_abs_theta_rad), num(d.settling_time_s));
    for (const LevelPicks& l : r.levels) {
      if (l.best_peak)
        md += fmt::format(" {}{} | {} |", num(l.best_peak->test.max_abs_theta_rad), failed(l.best_peak->test), num(eff(l.best_peak->test)));
      else
        md += " none | |";
      if (l.best_settling)
        md += fmt::format(" {} ({} of {} settled){} | {} |", num(l.best_settling->test.settling_time_s), l.best_settling->test.settled,
                          l.best_settling->test.episodes, failed(l.best_settling->test), num(eff(l.best_settling->test)));
      else
        md += " none | |";
    }
    md += "\n";
  }
  return md;
}

std::string front_csv(const ControllerTuning& r) {
  std::string csv = "front_cost,effort";
  for (const Tunable& t : r.tunables) csv += "," + t.key;
  csv += ",test_cost,test_max_abs_theta_rad,test_settling_time_s,test_settled,test_control_energy,test_max_abs_u,"
         "test_failed,test_episodes\n";
  for (const FrontPoint& p : r.front) {
    csv += fmt::format("{},{}", p.front_cost, p.effort);
    for (double v : p.values) csv += fmt::format(",{}", v);
    csv += fmt::format(",{},{},{},{},{},{},{},{}\n", p.test.cost, p.test.max_abs_theta_rad,
                       std::isfinite(p.test.settling_time_s) ? fmt::format("{}", p.test.settling_time_s) : "", p.test.settled,
                       p.test.control_energy, p.test.max_abs_u, p.test.failed, p.test.episodes);
  }
  return csv;
}

}  // namespace

void write_tune_report(const TuneReportInputs& in) {
  const TuningSpec& spec = in.spec;
  json controllers = json::object();
  std::string csv = "controller,block,tuning_cost,test_cost,test_max_abs_theta_rad,test_settling_time_s,test_settled,"
                    "test_control_energy,test_max_abs_u,test_failed,test_episodes\n";
  for (const ControllerTuning& r : in.results) {
    json tunables = json::array();
    for (const Tunable& t : r.tunables) {
      json j = {{"key", t.key}, {"range", {t.min, t.max}}, {"scale", t.log_scale ? "log" : "linear"},
                {"type", t.integer ? "integer" : "real"}};
      if (!t.also_keys.empty()) j["also"] = t.also_keys;
      tunables.push_back(j);
    }
    json c = {{"type", r.type},
              {"tunables", tunables},
              {"episodes_used", static_cast<int>(r.history.size())},
              {"default", {{"values", values_json(r.tunables, r.default_values)}, {"tuning_cost", r.default_cost},
                           {"test", test_json(r.default_test)}}},
              {"best_cost_after_episode", r.history},
              {"failures", r.failures}};
    if (r.best)
      c["tuned"] = {{"values", values_json(r.tunables, r.best->values)}, {"tuning_cost", r.best->cost},
                    {"restart", r.best->restart}, {"candidate", r.best->index}, {"test", test_json(r.best->test)}};
    if (spec.front.enabled) {
      json f = json::array();
      for (const FrontPoint& p : r.front)
        f.push_back({{"values", values_json(r.tunables, p.values)}, {"front_cost", p.front_cost}, {"effort", p.effort},
                     {"test", test_json(p.test, false)}});
      c["front"] = f;
      json levels = json::array();
      for (const LevelPicks& l : r.levels) {
        auto pick = [&](const std::optional<LevelPick>& p) {
          return p ? json{{"values", values_json(r.tunables, p->values)}, {"tuning_effort", p->effort},
                          {"tuning_value", p->tuning_value}, {"test", test_json(p->test, false)}}
                   : json(nullptr);
        };
        levels.push_back({{"level", l.level}, {"best_peak", pick(l.best_peak)}, {"best_settling", pick(l.best_settling)}});
      }
      c["front_levels"] = levels;
    }
    controllers[r.name] = c;
    csv += tuned_table_csv(r, "default", r.default_test, r.default_cost);
    if (r.best) csv += tuned_table_csv(r, "tuned", r.best->test, r.best->cost);
    if (r.tuned_block && r.tuned_block.IsMap()) {
      YAML::Node block = YAML::Clone(r.tuned_block);
      block["type"] = r.type;
      in.out->write(r.name + ".yaml",
                    fmt::format("# Tuned block of controller {} ({}) for {} (preset {}): `ipbench run|table4|render ... "
                                "--tuned DIR` reads it.\n# {}\n",
                                r.name, r.type, in.scenario.file, in.scenario.preset, how_made(in)) +
                        outputs::yaml_text(block));
    }
    if (spec.front.enabled) in.out->write("front/" + r.name + ".csv", front_csv(r));
  }
  json j = {{"scenario", in.scenario.name},
            {"scenario_file", in.scenario.file},
            {"preset", in.scenario.preset},
            {"input_unit", in.scenario.input_unit},
            {"objective", outputs::yaml_json(spec.resolved)},
            {"budget_episodes", spec.budget_episodes},
            {"episodes_used_per_controller", spec.episodes_used()},
            {"tuning_seeds", spec.seeds},
            {"monte_carlo_plants", {{"plants", spec.plants}, {"uncertainty", spec.plant_uncertainty},
                                    {"tuning_plant_seed", spec.plant_seed}, {"test_plant_seed", spec.plant_seed + 1}}},
            {"episodes_per_candidate", spec.episodes_per_candidate()},
            {"test_seeds", spec.test_seeds},
            {"optimizer", {{"scalar", "pagmo cmaes (memory, force_bounds; one evolve per generation)"},
                           {"front", "pagmo nsga2"},
                           {"population", spec.population},
                           {"restarts", spec.restarts},
                           {"candidates_per_restart", spec.candidates_per_restart()}}},
            {"how_made", how_made(in)},
            {"controllers", controllers},
            {"provenance", in.provenance}};
  in.out->write("tuning.json", j.dump(2) + "\n");
  in.out->write("tuned.md", tuned_table_md(in));
  in.out->write("tuned.csv", csv);
  write_convergence(in);
  if (spec.front.enabled) {
    in.out->write("front.md", front_md(in));
    write_front_figure(in);
  }
  YAML::Node resolved = YAML::Clone(in.resolved_scenario);
  resolved["tuning"] = YAML::Clone(spec.resolved);
  in.out->write("resolved_scenario.yaml",
                "# Resolved from " + in.scenario.file + " by ipbench tune: every default filled in.\n" + outputs::yaml_text(resolved));
}

}  // namespace ipbench::tune
