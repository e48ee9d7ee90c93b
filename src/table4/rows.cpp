#include "table4/rows.hpp"

#include "study/record.hpp"

#include "stats/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "api/config.hpp"
#include "sim/metric_descriptors.hpp"

namespace ipbench::table4 {
using ipbench::stats::wilson_interval;
using nlohmann::json;
using sim::MetricId;

namespace {

Better better_of(sim::Better b) {
  switch (b) {
    case sim::Better::lower: return Better::lower;
    case sim::Better::higher: return Better::higher;
    case sim::Better::none: break;
  }
  return Better::none;
}

std::string name_of(MetricId id) { return std::string(sim::metric(id).name); }

const std::vector<std::pair<std::string, std::string>> kPaperColumns = {
    {"pid", "PID [5]"},   {"fuzzy", "Fuzzy [7]"}, {"lqr", "LQR [9]"},           {"hinf", "Hinf [15]"},
    {"fsmc", "FSM [18]"}, {"blqg", "BLQG [19]"},  {"kfmpc", "KFMPC (proposed)"}};

// The force the base scenario applies: the largest pulse, step or sine amplitude [N]; null when it has none.
json applied_force(const sim::Scenario& base) {
  double peak = 0.0;
  bool any = false;
  for (const auto& d : base.disturbances.items())
    if (d.type == sim::DisturbanceType::pulse || d.type == sim::DisturbanceType::step ||
        d.type == sim::DisturbanceType::sine) {
      peak = std::max(peak, std::abs(d.amplitude_N));
      any = true;
    }
  return any ? json(peak) : json(nullptr);
}

const char* state_unit(const std::string& state) {
  if (state == "theta") return "rad";
  if (state == "theta_dot") return "rad/s";
  if (state == "x_dot") return "m/s";
  return "m";
}

}  // namespace

const char* better_name(Better b) {
  switch (b) {
    case Better::lower: return "lower";
    case Better::higher: return "higher";
    case Better::none: break;
  }
  return "";
}

std::string paper_column(const std::string& controller) {
  for (const auto& [name, col] : kPaperColumns)
    if (name == controller) return col;
  return "";
}

std::string paper_value(const PaperValues& paper, const Row& row, const std::string& controller) {
  const std::string col = paper_column(controller);
  if (row.paper_key.empty() || col.empty()) return "";
  const auto r = paper.find(row.paper_key);
  if (r == paper.end()) return "";
  const auto c = r->second.find(col);
  return c == r->second.end() ? "" : c->second;
}

PaperValues load_paper_values(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the paper's Table 4 values");
  PaperValues out;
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

std::string table_caption(const sim::Scenario& base, const std::string& preset) {
  std::string scales;
  for (size_t i = 0; i < base.sensors.outputs.size() && i < base.sensors.full_scale.size(); ++i)
    scales += fmt::format("{}{} {:g} {}", scales.empty() ? "" : ", ", base.sensors.outputs[i],
                          base.sensors.full_scale[i], state_unit(base.sensors.outputs[i]));
  return fmt::format(
      "Plant: MuJoCo cart-pole, preset `{}`. Disturbance: {}. Sensor noise: {} (std = level/100 x full scale: {}), "
      "seed {}. Metrics on the true state: settling band max({:g} % of peak, {:g} rad); overshoot = largest "
      "abs(theta) on the side of the first excursion, undershoot = the other side; steady-state error = mean "
      "abs(theta) over the last {:g} s. Cells read paper / ours; '-' = not given or did not settle.",
      preset, base.disturbances.describe(),
      base.sensors.noise_percent ? fmt::format("{:g} %", *base.sensors.noise_percent) : std::string("absolute"), scales,
      base.seed, 100.0 * base.metrics.band_fraction, base.metrics.band_floor_rad, base.metrics.steady_window_s);
}

std::vector<Row> build_rows(const Table4Spec& spec, const sim::Scenario& base, const std::string& preset,
                            const std::vector<std::string>& controllers, const std::map<std::string, json>& results,
                            const json* stress) {
  auto get = [&](const std::string& c, Task t, int i) -> const json& {
    return results.at(Item{preset, c, t, i}.id());
  };
  std::vector<Row> rows;
  auto add = [&](std::string key, std::string label, std::string unit, std::string paper_key, auto fn) {
    Row r{std::move(key), std::move(label), std::move(unit), std::move(paper_key), {}, {}, Better::none};
    for (const auto& c : controllers) r.values[c] = fn(c);
    rows.push_back(std::move(r));
  };
  // The last row added gets its one-line definition and which way is better.
  auto define = [&](Better better, std::string definition) {
    rows.back().better = better;
    rows.back().definition = std::move(definition);
  };
  const std::string band = fmt::format("max({:g} % of the peak, {:g} rad)", 100.0 * base.metrics.band_fraction,
                                       base.metrics.band_floor_rad);
  auto metric = [&](Task t, int i, MetricId id) {
    return [&, t, i, id](const std::string& c) { return get(c, t, i)[name_of(id)]; };
  };
  // A row that is one metric of one item: the metric's unit and direction, its label unless `label` is given and
  // "base scenario: <its meaning>" as the definition unless `definition` is.
  auto add_metric = [&](std::string key, MetricId id, std::string paper_key, Task t, int i, std::string label = "",
                        std::string definition = "") {
    const sim::MetricDescriptor& d = sim::metric(id);
    add(std::move(key), label.empty() ? std::string(d.label) : std::move(label), sim::metric_unit(d, base.input_unit), std::move(paper_key),
        metric(t, i, id));
    define(better_of(d.better), definition.empty() ? "base scenario: " + std::string(d.meaning) : std::move(definition));
  };
  const std::string range = fmt::format("{:g} rad", spec.stable_range_rad);
  const json force = applied_force(base);
  add("applied_force_N", "applied force", "N", "applied_force_N", [&](const std::string&) { return force; });
  define(Better::none, "the largest pulse, step or sine amplitude among the base scenario's disturbances");
  add_metric(name_of(MetricId::settling_time_s), MetricId::settling_time_s, name_of(MetricId::settling_time_s),
             Task::nominal, 0, "",
             "base scenario: first time after which abs(theta) of the true state stays within " + band + " to the end; '-': never");
  add_metric("overshoot_peak_rad", MetricId::overshoot_rad, "overshoot_peak_rad", Task::nominal, 0);
  add_metric("undershoot_peak_rad", MetricId::undershoot_rad, "undershoot_peak_rad", Task::nominal, 0);
  add_metric(name_of(MetricId::steady_state_error_rad), MetricId::steady_state_error_rad, "steady_state_error_percent",
             Task::nominal, 0,
             fmt::format("{}, mean abs(theta) over the last {:g} s", sim::metric(MetricId::steady_state_error_rad).label,
                         base.metrics.steady_window_s),
             fmt::format("base scenario: mean abs(theta) over the last {:g} s (the paper gives a percentage, "
                         "undefined for a zero final value)", base.metrics.steady_window_s));
  add_metric(name_of(MetricId::failed), MetricId::failed, "", Task::nominal, 0, "",
             "the base scenario's run failed: theta limit, rail end, or a fault of the controller");
  // Why: the nominal run's reason, else the first fault of the controller's own (NaN, throw, crash, deadline,
  // memory) in any item; the count says how many of its items the controller itself failed.
  auto items_of = [&](const std::string& c) {
    std::vector<std::string> ids;
    ids.push_back(Item{preset, c, Task::nominal, 0}.id());
    for (size_t i = 0; i < spec.noise_levels.size(); ++i) ids.push_back(Item{preset, c, Task::noise, int(i)}.id());
    ids.push_back(Item{preset, c, Task::pulse, 0}.id());
    ids.push_back(Item{preset, c, Task::angle, 0}.id());
    ids.push_back(Item{preset, c, Task::linear, 0}.id());
    for (int k = 0; k < spec.mc_plants; ++k) ids.push_back(Item{preset, c, Task::monte_carlo, k}.id());
    return ids;
  };
  add(name_of(MetricId::failure_reason), "why it failed: the nominal run's reason, else the controller's first fault in any item", "", "",
      [&](const std::string& c) {
        const json& nominal = get(c, Task::nominal, 0);
        if (nominal.value(name_of(MetricId::failed), false)) return nominal[name_of(MetricId::failure_reason)];
        for (const auto& id : items_of(c))
          if (study::is_fault(results.at(id))) return results.at(id)[name_of(MetricId::failure_reason)];
        return json(nullptr);
      });
  define(Better::none, "the failure reason of the nominal run, else the first fault of the controller itself in any item of the table");
  add("faulty_items", "items the controller itself failed (NaN, throw, crash, deadline, memory)", "", "",
      [&](const std::string& c) {
        int n = 0;
        for (const auto& id : items_of(c)) n += study::is_fault(results.at(id));
        return json(n);
      });
  define(Better::lower, "how many of the table's runs the controller itself failed: NaN, exception, crash, deadline or memory");
  std::string levels;
  for (double l : spec.noise_levels) levels += fmt::format("{}{:g}", levels.empty() ? "" : " ", l);
  add("noise_percent", "sensor noise (paper: what its source used; ours: the sweep below)", "%", "noise_percent",
      [&](const std::string&) { return json(levels); });
  define(Better::none, "the paper's column: the noise each source paper used; ours: the levels of the sweep in the next rows");
  for (size_t i = 0; i < spec.noise_levels.size(); ++i) {
    const std::string lvl = fmt::format("{:g}", spec.noise_levels[i]);
    const sim::MetricDescriptor &peak = sim::metric(MetricId::max_abs_theta_rad), &settling = sim::metric(MetricId::settling_time_s);
    add_metric("peak_rad_noise_" + lvl, peak.id, "", Task::noise, static_cast<int>(i),
               std::string(peak.label) + " at " + lvl + " % noise",
               "the base scenario with " + lvl + " % sensor noise (std = level/100 x full scale): " + std::string(peak.label));
    add_metric(std::string(settling.name) + "_noise_" + lvl, settling.id, "", Task::noise, static_cast<int>(i),
               std::string(settling.label) + " at " + lvl + " % noise",
               "the base scenario with " + lvl + " % sensor noise: " + std::string(settling.label) + ", as in the settling row");
  }
  add("max_pulse_N", fmt::format("largest {:g} s pulse keeping abs(theta) <= {}", spec.pulse_duration_s, range), "N",
      "robustness", [&](const std::string& c) { return get(c, Task::pulse, 0)["largest_passing"]; });
  define(Better::higher, fmt::format("bisection on the amplitude of a {:g} s pulse, noise-free: the largest for which the run does not fail and abs(theta) stays within {}", spec.pulse_duration_s, range));
  add("mc_share_within",
      fmt::format("Monte Carlo: share of {} plants (+/-{:g} %) within {}", spec.mc_plants, 100 * spec.mc_uncertainty, range),
      "", "", [&](const std::string& c) {
        int ok = 0;
        for (int k = 0; k < spec.mc_plants; ++k) ok += get(c, Task::monte_carlo, k).value("within_stable_range", false);
        return json(static_cast<double>(ok) / spec.mc_plants);
      });
  define(Better::higher, fmt::format("{} plants with M, m, I, l, b each uniform in +/-{:g} %, the controller designed on the nominal plant: the share whose base-scenario run stays within {} without failing", spec.mc_plants, 100 * spec.mc_uncertainty, range));
  // How far the share of the sampled plants can be from the share of all plants: Wilson's 95 % score interval.
  auto mc_interval = [&](bool upper) {
    return [&, upper](const std::string& c) {
      int ok = 0;
      for (int k = 0; k < spec.mc_plants; ++k) ok += get(c, Task::monte_carlo, k).value("within_stable_range", false);
      const auto [lo, hi] = wilson_interval(ok, spec.mc_plants);
      return json(upper ? hi : lo);
    };
  };
  add("mc_share_within_wilson95_low", "Monte Carlo: share within, Wilson 95 % interval, lower end", "", "", mc_interval(false));
  define(Better::none, "lower end of the Wilson 95 % score interval of the share: how far the sampled share can be from the share of all plants");
  add("mc_share_within_wilson95_high", "Monte Carlo: share within, Wilson 95 % interval, upper end", "", "", mc_interval(true));
  define(Better::none, "upper end of the Wilson 95 % score interval of the share");
  const sim::MetricDescriptor& peak = sim::metric(MetricId::max_abs_theta_rad);
  add("mc_worst_peak_rad", "Monte Carlo: worst " + std::string(peak.label), std::string(peak.unit), "", [&](const std::string& c) {
    double worst = 0.0;
    bool any = false;
    for (int k = 0; k < spec.mc_plants; ++k) {
      const json& v = get(c, Task::monte_carlo, k)[name_of(MetricId::max_abs_theta_rad)];
      if (!v.is_number()) continue;  // a sample whose worker failed has no peak
      worst = std::max(worst, v.get<double>());
      any = true;
    }
    return any ? json(worst) : json(nullptr);
  });
  define(better_of(peak.better), "the largest " + std::string(peak.label) + " over the Monte Carlo plants");
  auto lin = [&](const char* k) {
    return [&, k](const std::string& c) {
      const json& j = get(c, Task::linear, 0);
      if (j.value(name_of(MetricId::failed), false)) return json("failed");
      return j["linear"].get<bool>() ? j[k] : json("n/a");
    };
  };
  add("max_real_pole", "largest real part of the linearized closed-loop poles", "1/s", "stability", lin("max_real_pole"));
  define(Better::lower, "largest real part of the closed-loop poles of the design model with the controller's LTI form; n/a for nonlinear controllers");
  add("gain_margin_dB", "gain margin at the plant input", "dB", "", lin("gain_margin_dB"));
  define(Better::none, "loop broken at the plant input, crossing nearest 0 dB; can be negative for this open-loop unstable plant, so no order is marked");
  add("phase_margin_deg", "phase margin at the plant input", "deg", "", lin("phase_margin_deg"));
  define(Better::higher, "loop broken at the plant input: the smallest distance of the phase from -180 deg at any gain crossover");
  add("max_initial_angle_rad", "largest initial angle brought back (nonlinear plant)", "rad", "",
      [&](const std::string& c) { return get(c, Task::angle, 0)["largest_passing"]; });
  define(Better::higher, "bisection on theta(0), no disturbance, no noise: the largest the nonlinear plant is brought back from (settled, within the rail)");
  add_metric(name_of(MetricId::control_energy), MetricId::control_energy, "", Task::nominal, 0);
  add_metric(name_of(MetricId::max_abs_u), MetricId::max_abs_u, "", Task::nominal, 0, "",
             "base scenario: the largest abs(u) the controller commanded");
  if (stress) {
    // From `ipbench stress` (its stress.json): a breaking point is the largest level of a ladder whose success share
    // stays >= the threshold there and at every level between it and nominal; ">= L": every level passed.
    const json& bp = stress->at("breaking_points");
    const std::string how = fmt::format("ipbench stress on {}: {} seeds a level, share >= {:g}", stress->value("scenario", std::string()),
                                        stress->at("seeds").at("count").get<int>(), stress->at("threshold").get<double>());
    auto breaking = [&](const std::string& effect, const std::string& side) {
      return [&, effect, side](const std::string& c) -> json {
        if (!bp.contains(c) || !bp[c].contains(effect) || !bp[c][effect].contains(side)) return nullptr;
        const json& b = bp[c][effect][side];
        if (!b.value("nominal_passed", false)) return "none";
        if (b.value("level_text", std::string()) == "nominal") return 0.0;
        if (b.value("every_level_passed", false)) return (side == "low" ? "<= " : ">= ") + b.value("level_text", std::string());
        return b.at("level");
      };
    };
    auto has_effect = [&](const std::string& effect) {
      for (const auto& e : stress->at("effects"))
        if (e.value("name", std::string()) == effect) return true;
      return false;
    };
    if (has_effect("input_delay")) {
      add("stress_breaking_input_delay_ms", "stress: breaking input delay", "ms", "", breaking("input_delay", "up"));
      define(Better::higher, "the largest input delay (ladder, then bisection on the 1 ms grid) at which the controller, designed without it, still succeeds (" + how + "); none: the nominal scenario fails the criterion");
    }
    for (const auto& [effect, name] : {std::pair<std::string, std::string>{"pole_mass", "pole mass"}, {"cart_mass", "cart mass"}}) {
      if (!has_effect(effect)) continue;
      add("stress_breaking_" + effect + "_low_percent", "stress: breaking " + name + " error, lighter", "%", "", breaking(effect, "low"));
      define(Better::lower, "the lightest " + name + " (error against the design's, ladder then bisection) the controller still succeeds with (" + how + ")");
      add("stress_breaking_" + effect + "_high_percent", "stress: breaking " + name + " error, heavier", "%", "", breaking(effect, "high"));
      define(Better::higher, "the heaviest " + name + " (error against the design's) the controller still succeeds with (" + how + ")");
    }
    const json& scores = stress->at("scores");
    auto score = [&](int which) {
      return [&, which](const std::string& c) -> json {
        if (!scores.contains(c)) return nullptr;
        return which < 0 ? scores[c].at("score") : scores[c].at("score_wilson95").at(static_cast<std::size_t>(which));
      };
    };
    add("stress_score", "stress: score (mean over categories of the success share)", "", "", score(-1));
    define(Better::higher, "double_pendulum's robustness score over every effect of the stress (" + how + "), a level beyond a breaking point counting as failed runs");
    add("stress_score_wilson95_low", "stress: score, 95 % interval, lower end", "", "", score(0));
    define(Better::none, "Wilson's interval at the stratified mean's effective sample size (docs/stress.md)");
    add("stress_score_wilson95_high", "stress: score, 95 % interval, upper end", "", "", score(1));
    define(Better::none, "upper end of the score's interval");
  }
  return rows;
}

std::string cell(const json& v, int digits) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return fmt::format("{:.{}g}", v.get<double>(), digits);
}

}  // namespace ipbench::table4
