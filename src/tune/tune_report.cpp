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
          {"sd_max_abs_theta_rad", t.sd_theta_rad},
          {"sd_settling_time_s", t.sd_settling_s},
          {"slowest_settling_time_s", std::isfinite(t.max_settling_s) ? json(t.max_settling_s) : json(nullptr)},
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

namespace {

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

double cost_sd(const TestSummary& t) {
  std::vector<double> v;
  if (t.per_seed.is_array())
    for (const json& r : t.per_seed)
      if (r.contains("cost") && r["cost"].is_number()) v.push_back(r["cost"].get<double>());
  return sample_sd(v);
}

double summary_effort(const TestSummary& t, const TuningSpec& spec) {
  return spec.front.effort_is_energy ? t.control_energy : t.max_abs_u;
}

TestSummary test_summary(const json& rows) {
  TestSummary t;
  t.per_seed = rows;
  if (!rows.is_array()) {  // the worker failed
    t.first_failure = rows.value("worker_failure", std::string("worker failed")) + ": " + rows.value("detail", std::string());
    t.failed = t.episodes = 1;
    t.max_abs_theta_rad = t.settling_time_s = t.max_settling_s = t.control_energy = t.max_abs_u = t.cost = kNaN;
    return t;
  }
  double settling = 0.0;
  std::vector<double> peaks, settlings;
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
    peaks.push_back(r[key(MetricId::max_abs_theta_rad)].get<double>());
    t.control_energy += r[key(MetricId::control_energy)].get<double>();
    t.max_abs_u += r[key(MetricId::max_abs_u)].get<double>();
    if (r.value(key(MetricId::settled), false) && !failed) {
      ++t.settled;
      settling += r[key(MetricId::settling_time_s)].get<double>();
      settlings.push_back(r[key(MetricId::settling_time_s)].get<double>());
    }
  }
  t.sd_theta_rad = sample_sd(peaks);
  t.max_settling_s = settlings.empty() ? kNaN : *std::max_element(settlings.begin(), settlings.end());
  t.sd_settling_s = sample_sd(settlings);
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
  // Budget points: each restart's run is a prefix of a longer one (one evolve() per generation, nothing depends on
  // the total), so the best of the first candidates_per_restart(B) of every restart is what budget B would choose.
  if (r.candidates.size() == static_cast<std::size_t>(spec.restarts))
    for (int b : spec.budget_curve) {
      const std::size_t n = static_cast<std::size_t>(spec.candidates_per_restart(b));
      BudgetPoint p;
      p.budget = b;
      p.episodes_used = static_cast<int>(n) * spec.restarts * K;
      p.tuning_cost = std::numeric_limits<double>::infinity();
      for (const json& log : r.candidates)
        for (std::size_t i = 0; i < n && i < log.size(); ++i)
          if (log[i]["cost"].get<double>() < p.tuning_cost) {
            p.tuning_cost = log[i]["cost"].get<double>();
            p.values = log[i]["values"].get<std::vector<double>>();
          }
      if (!p.values.empty()) r.budget_points.push_back(std::move(p));
    }
  if (!spec.front.enabled) return;
  // The pool: every candidate of this command (the NSGA-II runs and the CMA-ES runs: the same episodes for every
  // controller) that failed no tuning episode, each distinct point once.
  std::vector<const json*> pool;
  {
    std::set<std::vector<double>> seen;
    std::vector<const json*> logs;
    for (const json& log : r.front_candidates) logs.push_back(&log);
    for (const json& log : r.candidates) logs.push_back(&log);
    for (const json* log : logs)
      for (const json& c : *log)
        if (c["failed_episodes"].get<int>() == 0 && seen.insert(c["values"].get<std::vector<double>>()).second)
          pool.push_back(&c);
  }
  auto objectives_of = [&](const json& c) {
    std::vector<double> f;
    for (FrontObjective o : spec.front.objectives)
      f.push_back(o == FrontObjective::settling ? c.value("settling_worst", kNaN)
                  : o == FrontObjective::peak   ? c.value("peak_rad", kNaN)
                                                : c["front_cost"].get<double>());
    return f;
  };
  // Finalists: for each level and each of peak and settling, the pool ranked on the tuning seeds (settling by the
  // worst episode: a pick must settle on every validation seed); taken in turn,
  // rank by rank, until `finalists` distinct candidates are chosen.
  std::vector<std::vector<const json*>> ranked;
  for (double level : spec.front.levels)
    for (int metric = 0; metric < 2; ++metric) {
      std::vector<const json*> list;
      for (const json* c : pool) {
        // Within the level less the margin on the tuning seeds: the best-ranked candidates crowd the level's edge,
        // and new seeds move the effort by a few per cent either way.
        if (!((*c)["effort"].get<double>() <= level * (1.0 - spec.front.effort_margin))) continue;
        if (metric == 1 && !(*c)["settling_s"].is_number()) continue;
        list.push_back(c);
      }
      auto value = [&](const json* c) {
        return metric == 0 ? (*c)["peak_rad"].get<double>() : c->value("settling_worst", (*c)["settling_s"].get<double>());
      };
      std::stable_sort(list.begin(), list.end(), [&](const json* a, const json* b) { return value(a) < value(b); });
      ranked.push_back(std::move(list));
    }
  std::set<const json*> chosen_finalists;
  for (std::size_t rank = 0; chosen_finalists.size() < static_cast<std::size_t>(spec.front.finalists); ++rank) {
    bool any = false;
    for (const auto& list : ranked) {
      if (rank >= list.size()) continue;
      any = true;
      if (chosen_finalists.size() < static_cast<std::size_t>(spec.front.finalists) && chosen_finalists.insert(list[rank]).second)
        r.finalists.push_back({(*list[rank])["values"].get<std::vector<double>>(), (*list[rank])["effort"].get<double>(),
                               (*list[rank])["peak_rad"].get<double>(),
                               (*list[rank])["settling_s"].is_number() ? (*list[rank])["settling_s"].get<double>() : kNaN, {}});
    }
    if (!any) break;
  }
  // The front: the pool's non-dominated set in (objectives..., effort).
  if (pool.empty()) return;
  std::vector<pagmo::vector_double> points;
  for (const json* c : pool) {
    pagmo::vector_double f = objectives_of(*c);
    f.push_back((*c)["effort"].get<double>());
    for (double& v : f)
      if (!std::isfinite(v)) v = std::numeric_limits<double>::max();
    points.push_back(std::move(f));
  }
  std::vector<std::size_t> front;
  if (points.size() == 1) {
    front.push_back(0);
  } else {
    const auto fronts = std::get<0>(pagmo::fast_non_dominated_sorting(points));
    for (auto i : fronts.front()) front.push_back(static_cast<std::size_t>(i));
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return points[a].back() != points[b].back() ? points[a].back() < points[b].back() : a < b;
  });
  std::vector<std::size_t> chosen;
  const std::size_t m = static_cast<std::size_t>(spec.front.max_points);
  if (front.size() <= m) {
    chosen = front;
  } else {  // evenly spread by rank in effort, both ends kept
    std::set<std::size_t> picks;
    for (std::size_t i = 0; i < m; ++i) picks.insert(front[(i * (front.size() - 1) + (m - 1) / 2) / (m - 1)]);
    chosen.assign(picks.begin(), picks.end());
    std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
      return points[a].back() != points[b].back() ? points[a].back() < points[b].back() : a < b;
    });
  }
  for (std::size_t i : chosen) {
    std::vector<double> objectives(points[i].begin(), points[i].end() - 1);
    r.front.push_back({(*pool[i])["values"].get<std::vector<double>>(), objectives, points[i].back(), {}});
  }
}

void pick_levels(ControllerTuning& r, const TuningSpec& spec) {
  r.levels.clear();
  if (!spec.front.enabled) return;
  for (double level : spec.front.levels) {
    LevelPicks l;
    l.level = level;
    for (std::size_t i = 0; i < r.finalists.size(); ++i) {
      const TestSummary& v = r.finalists[i].validation;
      const double effort = summary_effort(v, spec);
      if (v.failed > 0 || !(effort <= level)) continue;
      if (std::isfinite(v.max_abs_theta_rad) && (!l.best_peak || v.max_abs_theta_rad < l.best_peak->validation_value))
        l.best_peak = LevelPick{i, r.finalists[i].values, effort, v.max_abs_theta_rad, {}};
      // Settling by the slowest validation episode: a noise-driven late exit from the band's floor on one seed in
      // a few is what makes a mean over six seeds a lucky number, and a pick should settle fast on every seed.
      if (v.settled == v.episodes && std::isfinite(v.max_settling_s) &&
          (!l.best_settling || v.max_settling_s < l.best_settling->validation_value))
        l.best_settling = LevelPick{i, r.finalists[i].values, effort, v.max_settling_s, {}};
    }
    r.levels.push_back(std::move(l));
  }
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

std::string variants_text(const TuningSpec& spec);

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
      spec.plants > 0 ? fmt::format(" on {} other plants (seed {})", spec.plants, spec.plant_seed + 1) : "") +
         variants_text(spec);
}

// The variants of a robust tuning, as a sentence ("" when there are none).
std::string variants_text(const TuningSpec& spec) {
  if (spec.variants.empty()) return "";
  std::string v;
  for (const auto& sets : spec.variants) {
    std::string one;
    for (const auto& a : sets) one += (one.empty() ? "" : ", ") + a;
    v += (v.empty() ? "" : "; ") + (one.empty() ? std::string("the scenario alone") : one);
  }
  return fmt::format(" Robust tuning: every candidate, validation and test runs each of {} variants ({}).",
                     spec.variants.size(), v);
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

json front_objective_words(const TuningSpec& spec) {
  json j = json::array();
  for (FrontObjective o : spec.front.objectives) j.push_back(front_objective_name(o));
  j.push_back(spec.front.effort_is_energy ? "energy" : "max_u");
  return j;
}

std::string objectives_text(const TuningSpec& spec, const std::string& effort) {
  std::string t;
  for (FrontObjective o : spec.front.objectives)
    t += std::string(o == FrontObjective::settling ? "settling (the slowest tuning episode's time from the onset to "
                                                     "the last exit from the band, defined for unsettled runs too)"
                     : o == FrontObjective::peak   ? "peak abs(theta)"
                                                   : "state cost") +
         ", ";
  return t + effort;
}

// How the front was searched, as a sentence.
std::string front_search_text(const TuningSpec& spec, const std::string& effort) {
  if (spec.front.method == FrontMethod::nsga2)
    return fmt::format("The front runs NSGA-II on ({}), all minimized, each with the failure penalty: {} episodes per "
                       "controller ({} candidates x {} restarts).",
                       objectives_text(spec, effort), spec.front_episodes_used(), spec.front_candidates_per_run(), spec.restarts);
  std::string levels;
  for (double l : spec.front.levels) levels += (levels.empty() ? "" : ", ") + fmt::format("{:g}", l);
  return fmt::format(
      "The front runs CMA-ES once per effort level ({}) and reported metric: the mean peak abs(theta), and the mean "
      "time from the onset to the last exit from the settling band (the settling time where settled, defined for "
      "unsettled runs too), each with the failure penalty, multiplied up when the mean {} exceeds the level x (1 - "
      "{:g}). That is {} runs x {} candidates x {} restarts = {} episodes per controller, every run starting from the "
      "defaults.",
      levels, effort, spec.front.effort_margin, spec.front_runs(), spec.front_candidates_per_run(), spec.restarts,
      spec.front_episodes_used());
}

// "0.1712 +- 0.0213": a test-seed mean with its sample standard deviation over the seeds.
std::string mean_sd(double mean, double sd) { return std::isfinite(mean) ? fmt::format("{:.4g} ± {:.2g}", mean, sd) : "-"; }

std::string front_md(const TuneReportInputs& in) {
  const TuningSpec& spec = in.spec;
  const int validation_episodes = spec.front.finalists * spec.episodes_per_validation();
  std::string md = fmt::format(
      "# Fronts: {} (preset {})\n\n{}\n\n"
      "{} Every candidate of the scalar and the front runs that failed no tuning episode is pooled. From the pool, up to {} "
      "finalists per controller (within each effort level less {:g} %, the best-ranked on the tuning seeds by peak and by "
      "slowest settling, taken in turn) run again on the validation seeds [{}]: at most {} more episodes per controller, so at most "
      "{} in all, the same for every controller.\n\n"
      "For each effort level the table gives, among the finalists that failed no validation episode and whose mean "
      "validation effort is within the level, the one of smallest mean peak abs(theta) and the one whose slowest "
      "validation episode settles first (settled on every validation episode). Both picks are made on the validation seeds, "
      "which neither the optimizer nor the report sees, and reported on the test seeds: mean ± sample standard "
      "deviation over the test episodes, the effort column the test-seed effort. A larger level's pool holds every "
      "smaller level's, so its picks are never worse on the validation seeds (monotone by construction). The two "
      "picks may be different candidates: the front between them is in front.png and front/<controller>.csv.\n\n",
      in.scenario.name, in.scenario.preset, how_made(in), front_search_text(spec, effort_name(spec, in.scenario.input_unit)),
      spec.front.finalists, 100 * spec.front.effort_margin, seeds_text(spec.validation_seeds), validation_episodes,
      spec.episodes_used() + spec.front_episodes_used() + validation_episodes);
  auto eff = [&](const TestSummary& t) { return summary_effort(t, spec); };
  md += "| controller | default: effort | peak [rad] | settling [s] |";
  for (double l : spec.front.levels)
    md += fmt::format(" <= {}: best peak [rad] | its effort | best settling [s] | its effort |", l);
  md += "\n|---|---|---|---|";
  for (std::size_t i = 0; i < spec.front.levels.size(); ++i) md += "---|---|---|---|";
  md += "\n";
  auto failed = [](const TestSummary& t) { return t.failed ? fmt::format(" ({} of {} failed)", t.failed, t.episodes) : std::string(); };
  int test_inversions = 0, comparisons = 0;
  for (const ControllerTuning& r : in.results) {
    const TestSummary& d = r.default_test;
    md += fmt::format("| {} | {} | {} | {} |", r.name, num(eff(d)), num(d.max_abs_theta_rad), num(d.settling_time_s));
    for (std::size_t i = 0; i < r.levels.size(); ++i) {
      const LevelPicks& l = r.levels[i];
      if (l.best_peak)
        md += fmt::format(" {}{} | {} |", mean_sd(l.best_peak->test.max_abs_theta_rad, l.best_peak->test.sd_theta_rad),
                          failed(l.best_peak->test), num(eff(l.best_peak->test)));
      else
        md += " none | |";
      if (l.best_settling)
        md += fmt::format(" {} ({} of {} settled){} | {} |",
                          mean_sd(l.best_settling->test.settling_time_s, l.best_settling->test.sd_settling_s),
                          l.best_settling->test.settled, l.best_settling->test.episodes, failed(l.best_settling->test),
                          num(eff(l.best_settling->test)));
      else
        md += " none | |";
      if (i > 0) {
        const LevelPicks& prev = r.levels[i - 1];
        if (l.best_peak && prev.best_peak) {
          ++comparisons;
          test_inversions += l.best_peak->test.max_abs_theta_rad > prev.best_peak->test.max_abs_theta_rad;
        }
        if (l.best_settling && prev.best_settling) {
          // Fewer settled test episodes is worse whatever the mean over the settled ones.
          const TestSummary &a = l.best_settling->test, &b = prev.best_settling->test;
          ++comparisons;
          test_inversions += std::make_pair(a.episodes - a.settled, a.settling_time_s) >
                             std::make_pair(b.episodes - b.settled, b.settling_time_s);
        }
      }
    }
    md += "\n";
  }
  md += fmt::format(
      "\nOn the test seeds, {} of {} steps from one level to the next are worse than the smaller level's pick (fewer "
      "settled episodes, or a larger mean: a validation choice that did not hold on new seeds; by construction none "
      "is worse on the validation seeds).\n",
      test_inversions, comparisons);
  return md;
}

std::string front_csv(const ControllerTuning& r, const TuningSpec& spec) {
  std::string csv;
  for (FrontObjective o : spec.front.objectives) csv += std::string("tuning_") + front_objective_name(o) + ",";
  csv += "tuning_effort";
  for (const Tunable& t : r.tunables) csv += "," + t.key;
  csv += ",test_cost,test_max_abs_theta_rad,test_settling_time_s,test_settled,test_control_energy,test_max_abs_u,"
         "test_failed,test_episodes\n";
  for (const FrontPoint& p : r.front) {
    for (double v : p.objectives) csv += fmt::format("{},", v);
    csv += fmt::format("{}", p.effort);
    for (double v : p.values) csv += fmt::format(",{}", v);
    csv += fmt::format(",{},{},{},{},{},{},{},{}\n", p.test.cost, p.test.max_abs_theta_rad,
                       std::isfinite(p.test.settling_time_s) ? fmt::format("{}", p.test.settling_time_s) : "", p.test.settled,
                       p.test.control_energy, p.test.max_abs_u, p.test.failed, p.test.episodes);
  }
  return csv;
}

std::string budget_md(const TuneReportInputs& in) {
  std::string md = fmt::format(
      "# Best cost against budget: {} (preset {})\n\n{}\n\n"
      "For each budget B, the scalar run's best candidate (by J on the tuning episodes) among the first B episodes: "
      "exactly what `ipbench tune --budget B` with the same seed would choose, because each restart evolves one "
      "generation at a time and nothing depends on the total. Its J is reported on the tuning episodes and on the "
      "held-out test seeds (mean ± sample standard deviation over the test episodes). A controller whose test J "
      "still falls at the largest budget was still improving when the budget ran out.\n\n| controller |",
      in.scenario.name, in.scenario.preset, how_made(in));
  std::vector<int> budgets = in.spec.budget_curve;
  for (int b : budgets) md += fmt::format(" B = {}: J tuning | J test |", b);
  md += "\n|---|";
  for (std::size_t i = 0; i < budgets.size(); ++i) md += "---|---|";
  md += "\n";
  for (const ControllerTuning& r : in.results) {
    md += "| " + r.name + " |";
    for (int b : budgets) {
      const auto it = std::find_if(r.budget_points.begin(), r.budget_points.end(), [&](const BudgetPoint& p) { return p.budget == b; });
      if (it == r.budget_points.end()) {
        md += " - | - |";
        continue;
      }
      md += fmt::format(" {} | {}{} |", num(it->tuning_cost), mean_sd(it->test.cost, cost_sd(it->test)),
                        it->test.failed ? fmt::format(" ({} failed)", it->test.failed) : "");
    }
    md += "\n";
  }
  return md;
}

std::string budget_csv(const TuneReportInputs& in) {
  std::string csv = "controller,budget,episodes_used,tuning_cost,test_cost,test_cost_sd,test_max_abs_theta_rad,"
                    "test_settling_time_s,test_settled,test_control_energy,test_failed,test_episodes\n";
  for (const ControllerTuning& r : in.results)
    for (const BudgetPoint& p : r.budget_points)
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", r.name, p.budget, p.episodes_used, p.tuning_cost,
                         p.test.cost, cost_sd(p.test), p.test.max_abs_theta_rad,
                         std::isfinite(p.test.settling_time_s) ? fmt::format("{}", p.test.settling_time_s) : "",
                         p.test.settled, p.test.control_energy, p.test.failed, p.test.episodes);
  return csv;
}

void write_budget_figure(const TuneReportInputs& in) {
  mglGraph gr(0, 1200, 700);
  std::vector<plot::Series> series;
  for (std::size_t c = 0; c < in.results.size(); ++c) {
    const ControllerTuning& r = in.results[c];
    plot::Series s;
    s.label = r.name;
    s.style = std::string(plot::plot_color(c)) + "-o";
    for (const BudgetPoint& p : r.budget_points)
      if (std::isfinite(p.test.cost)) {
        s.x.push_back(static_cast<double>(p.episodes_used));
        s.y.push_back(p.test.cost);
      }
    series.push_back(std::move(s));
  }
  plot::panel(gr, series, fmt::format("Best J against budget, preset {}", in.scenario.preset),
              "budget [episodes per controller]", "J of the best candidate, test seeds", true, true, "", -1.4, true);
  in.out->write("budget.png", png(gr));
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
      for (const FrontPoint& p : r.front) {
        json objectives = json::object();
        for (std::size_t k = 0; k < spec.front.objectives.size() && k < p.objectives.size(); ++k)
          objectives[front_objective_name(spec.front.objectives[k])] = p.objectives[k];
        f.push_back({{"values", values_json(r.tunables, p.values)}, {"tuning_objectives", objectives},
                     {"tuning_effort", p.effort}, {"test", test_json(p.test, false)}});
      }
      c["front"] = f;
      json finalists = json::array();
      for (const Finalist& fi : r.finalists)
        finalists.push_back({{"values", values_json(r.tunables, fi.values)},
                             {"tuning_effort", fi.tuning_effort},
                             {"tuning_peak_rad", fi.tuning_peak_rad},
                             {"tuning_settling_s", std::isfinite(fi.tuning_settling_s) ? json(fi.tuning_settling_s) : json(nullptr)},
                             {"validation", test_json(fi.validation, false)}});
      c["finalists"] = finalists;
      c["validation_episodes_used"] = static_cast<int>(r.finalists.size()) * spec.episodes_per_validation();
      json levels = json::array();
      for (const LevelPicks& l : r.levels) {
        auto pick = [&](const std::optional<LevelPick>& p) {
          return p ? json{{"values", values_json(r.tunables, p->values)}, {"finalist", p->finalist},
                          {"validation_effort", p->validation_effort}, {"validation_value", p->validation_value},
                          {"validation", test_json(r.finalists[p->finalist].validation, false)},
                          {"test", test_json(p->test, false)}}
                   : json(nullptr);
        };
        levels.push_back({{"level", l.level}, {"best_peak", pick(l.best_peak)}, {"best_settling", pick(l.best_settling)}});
      }
      c["front_levels"] = levels;
    }
    if (!r.budget_points.empty()) {
      json b = json::array();
      for (const BudgetPoint& p : r.budget_points)
        b.push_back({{"budget", p.budget}, {"episodes_used", p.episodes_used}, {"values", values_json(r.tunables, p.values)},
                     {"tuning_cost", p.tuning_cost}, {"test", test_json(p.test, false)}, {"test_cost_sd", cost_sd(p.test)}});
      c["budget_curve"] = b;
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
    if (spec.front.enabled) in.out->write("front/" + r.name + ".csv", front_csv(r, spec));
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
            {"validation_seeds", spec.validation_seeds},
            {"episodes_per_validation", spec.episodes_per_validation()},
            {"variants", spec.variants},
            {"test_seeds", spec.test_seeds},
            {"optimizer", {{"scalar", "pagmo cmaes (memory, force_bounds; one evolve per generation)"},
                           {"front", "pagmo nsga2"},
                           {"front_objectives", front_objective_words(spec)},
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
  if (!spec.budget_curve.empty()) {
    in.out->write("budget.md", budget_md(in));
    in.out->write("budget.csv", budget_csv(in));
    write_budget_figure(in);
  }
  YAML::Node resolved = YAML::Clone(in.resolved_scenario);
  resolved["tuning"] = YAML::Clone(spec.resolved);
  in.out->write("resolved_scenario.yaml",
                "# Resolved from " + in.scenario.file + " by ipbench tune: every default filled in.\n" + outputs::yaml_text(resolved));
}

}  // namespace ipbench::tune
