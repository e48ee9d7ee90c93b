// The outputs of a stress study: every run, every level's verdict, the breaking points and scores, the figures.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "outputs/writers.hpp"
#include "plot/plot.hpp"
#include "stats/stats.hpp"
#include "stress/stress.hpp"

namespace ipbench::stress {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string g(double v) { return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : fmt::format("{:.6g}", v); }

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  if (v.is_number()) return v.dump();
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

const char* verdict_name(LevelVerdict::State s) {
  switch (s) {
    case LevelVerdict::State::pass: return "pass";
    case LevelVerdict::State::fail: return "fail";
    case LevelVerdict::State::open: return "open";
  }
  return "";
}

json interval_json(int successes, int runs) {
  const auto [lo, hi] = stats::wilson_interval(successes, runs);
  return json::array({lo, hi});
}

// The verdict of the level a side's breaking point is at (the nominal one when only it passed).
const LevelVerdict* verdict_at(const SideResult& w, double level, bool nominal) {
  if (nominal) return &w.levels.front();
  for (const auto* list : {&w.refined, &w.levels})
    for (const LevelVerdict& v : *list)
      if (v.at.effect >= 0 && v.at.level == level) return &v;
  return nullptr;
}

std::string plain(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string png(mglGraph& gr) { return plot::png_from_rgb(gr.GetRGB(), gr.GetWidth(), gr.GetHeight()); }

// A breaking point in a cell: the level, "*" when every level of the ladder passed, "none" when nominal failed.
std::string cell(const StressPlan& p, std::size_t ei, const SideResult& w) {
  if (!w.nominal_passed || !w.breaking) return "none";
  const bool nominal = *w.breaking == p.nominal_levels[ei];
  const std::string s = p.level_text(static_cast<int>(ei), *w.breaking) + (nominal ? " (nominal)" : "");
  return s + (w.censored ? "*" : "");
}

}  // namespace

void write_outputs(const StressPlan& p, const study::Records& records, const Conclusions& c,
                   const std::vector<YAML::Node>& resolved_blocks, outputs::OutputFolder& folder, std::ostream& log) {
  const StressSpec& spec = p.spec;
  // Every run the walks used, in walk order: nominal first, then each effect's sides and levels.
  std::string csv = "controller,effect,category,side,level,value,seed,success,failed,failure_reason,max_abs_theta_rad,"
                    "settling_time_s,settled,max_abs_x_m,max_abs_u,control_energy\n";
  // Every run goes to stress.csv only: stress.json holds the verdicts (a few hundred levels, not thousands of runs).
  json levels = json::array(), breaking = json::object(), scores = json::object();
  std::string bp_csv = "controller,effect,side,breaking_level,every_level_passed,successes,runs,share,share_wilson95_low,"
                       "share_wilson95_high,first_failing_level\n";
  auto add_runs = [&](const std::string& controller, const LevelVerdict& v, const std::string& side) {
    const std::string effect = v.at.effect < 0 ? "nominal" : spec.effects[static_cast<std::size_t>(v.at.effect)].name;
    const std::string category = v.at.effect < 0 ? "" : spec.effects[static_cast<std::size_t>(v.at.effect)].category;
    const std::string value = v.at.effect < 0 || spec.effects[static_cast<std::size_t>(v.at.effect)].words()
                                  ? std::string()
                                  : fmt::format("{}", p.value_of(v.at.effect, v.at.level));
    for (int k = 0; k < spec.seed_count; ++k) {
      const auto r = records.find(p.id({controller, v.at, k}));
      if (r == records.end()) continue;
      const json& m = r->second;
      const bool ok = success(spec, m);
      csv += fmt::format("{},{},{},{},{},{},{},{}", controller, effect, category, side, csv_cell(p.level_text(v.at.effect, v.at.level)),
                         value, p.seed(k), ok ? "true" : "false");
      for (const char* key : {"failed", "failure_reason", "max_abs_theta_rad", "settling_time_s", "settled", "max_abs_x_m",
                              "max_abs_u", "control_energy"})
        csv += "," + csv_cell(m.contains(key) ? m[key] : json(nullptr));
      csv += "\n";
    }
    levels.push_back({{"controller", controller}, {"effect", effect}, {"side", side},
                      {"level", v.at.effect < 0 ? json(nullptr) : finite_or_null(v.at.level)},
                      {"level_text", p.level_text(v.at.effect, v.at.level)}, {"successes", v.successes}, {"runs", v.runs},
                      {"share", v.runs ? json(static_cast<double>(v.successes) / v.runs) : json(nullptr)},
                      {"share_wilson95", interval_json(v.successes, v.runs)}, {"verdict", verdict_name(v.state)}});
  };
  for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
    const std::string& name = p.controllers[ci];
    const auto& walks = c.walks[ci];
    if (!walks.empty() && !walks.front().empty()) add_runs(name, walks.front().front().levels.front(), "");
    json per = json::object();
    for (std::size_t ei = 0; ei < walks.size(); ++ei) {
      const Effect& e = spec.effects[ei];
      json sides = json::object();
      for (const SideResult& w : walks[ei]) {
        for (std::size_t j = 1; j < w.levels.size(); ++j) add_runs(name, w.levels[j], w.side);
        for (const LevelVerdict& v : w.refined) add_runs(name, v, w.side);
        json b = {{"nominal_passed", w.nominal_passed}, {"every_level_passed", w.censored}};
        const LevelVerdict* at = nullptr;
        if (w.breaking) {
          const bool nominal = *w.breaking == p.nominal_levels[ei];
          at = verdict_at(w, *w.breaking, nominal);
          b["level"] = e.words() ? json(p.level_text(static_cast<int>(ei), *w.breaking)) : finite_or_null(*w.breaking);
          b["level_text"] = nominal && !e.words() ? std::string("nominal") : p.level_text(static_cast<int>(ei), *w.breaking);
        } else {
          b["level"] = nullptr;
        }
        b["first_failing_level"] = w.first_failing ? json(p.level_text(static_cast<int>(ei), *w.first_failing)) : json(nullptr);
        if (at) {
          b["successes"] = at->successes;
          b["runs"] = at->runs;
          b["share"] = at->runs ? static_cast<double>(at->successes) / at->runs : 0.0;
          b["share_wilson95"] = interval_json(at->successes, at->runs);
        }
        sides[w.side.empty() ? std::string("up") : w.side] = b;
        bp_csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", name, e.name, w.side,
                              b["level"].is_null() ? "" : csv_cell(b["level_text"].is_string() && b["level_text"] == "nominal"
                                                                       ? json(p.level_text(static_cast<int>(ei), p.nominal_levels[ei]))
                                                                       : b["level"]),
                              w.censored ? "true" : "false", at ? std::to_string(at->successes) : "",
                              at ? std::to_string(at->runs) : "", at ? csv_cell(b["share"]) : "",
                              at ? csv_cell(b["share_wilson95"][0]) : "", at ? csv_cell(b["share_wilson95"][1]) : "",
                              csv_cell(b["first_failing_level"]));
      }
      per[e.name] = sides;
    }
    breaking[name] = per;
    const Score& s = c.scores[ci];
    json cats = json::object();
    for (const auto& [cat, sr] : s.categories)
      cats[cat] = {{"successes", sr.first}, {"runs", sr.second},
                   {"share", sr.second ? static_cast<double>(sr.first) / sr.second : 0.0}};
    scores[name] = {{"score", s.score}, {"score_wilson95", {s.low, s.high}}, {"categories", cats}};
  }

  json effects = json::array();
  for (std::size_t ei = 0; ei < spec.effects.size(); ++ei) {
    const Effect& e = spec.effects[ei];
    json sides = json::array();
    for (const Side& s : p.sides[ei]) sides.push_back({{"side", s.name}, {"levels", s.levels}});
    effects.push_back({{"name", e.name}, {"label", e.label}, {"unit", e.unit}, {"category", e.category},
                       {"nominal_level", finite_or_null(p.nominal_levels[ei])}, {"keys", e.keys}, {"words", e.values},
                       {"refine", e.refine}, {"sides", sides}});
  }
  std::vector<std::string> words{"ipbench", "stress", p.options.scenario_path};
  if (!p.options.spec_path.empty()) words.insert(words.end(), {"--spec", p.options.spec_path});
  if (p.options.preset) words.insert(words.end(), {"--preset", *p.options.preset});
  for (const auto& ctl : p.options.controllers) words.insert(words.end(), {"--controller", ctl});
  for (const auto& s : p.options.sets) words.insert(words.end(), {"--set", s});
  if (!p.options.tuned_dir.empty()) words.insert(words.end(), {"--tuned", p.options.tuned_dir});
  if (p.options.seeds > 0) words.insert(words.end(), {"--seeds", std::to_string(p.options.seeds)});
  for (const auto& pl : p.options.plugins) words.insert(words.end(), {"--plugin", pl});
  json provenance = outputs::provenance_json();
  provenance["command"] = outputs::shell_line(words);
  provenance["plugins"] = study_key(p).plugins;
  const json doc = {{"scenario", p.scenario_name},
                    {"preset", p.preset},
                    {"input_unit", p.input_unit},
                    {"controllers", p.controllers},
                    {"tuned", !p.options.tuned_dir.empty()},
                    {"stress", outputs::yaml_json(YAML::Load(spec.resolved_yaml))},
                    {"seeds", {{"first", spec.first_seed}, {"count", spec.seed_count}}},
                    {"threshold", spec.threshold},
                    {"pass_need", spec.pass_need()},
                    {"adaptive", spec.adaptive},
                    {"effects", effects},
                    {"episodes", {{"run", c.episodes}, {"full_grid", c.full_grid}}},
                    {"breaking_points", breaking},
                    {"scores", scores},
                    {"levels", levels},
                    {"runs_file", "stress.csv"},
                    {"provenance", provenance}};

  // summary.md: one row per controller, one column per effect (both sides in one cell), then the scores.
  std::string md = fmt::format("# Stress: {} on the {} preset{}\n\n", p.scenario_name, p.preset,
                               p.options.tuned_dir.empty() ? "" : ", tuned controllers (" + p.options.tuned_dir + ")");
  md += fmt::format(
      "Written by `{}` (ipbench {}). A run succeeds when it does not fail, keeps abs(theta) <= {} rad{}{}. A level passes "
      "when at least {} of its {} seeds ({}, ..., {}) succeed (share >= {}). The **breaking point** of a side is the largest "
      "level that passes with every level between it and nominal; `*`: every level of the ladder passed (the breaking point "
      "lies beyond), `none`: the nominal scenario itself fails. Every controller was configured on the nominal scenario; "
      "the effect changes only the plant side. {} episodes ran; the full grid would need {}. docs/stress.md.\n\n",
      provenance["command"].get<std::string>(), provenance.value("git_revision", std::string("?")), g(spec.success.max_abs_theta_rad),
      spec.success.settled ? " and is settled by the end" : "",
      std::isfinite(spec.success.max_abs_x_m) ? fmt::format(" and abs(x) <= {} m", g(spec.success.max_abs_x_m)) : "",
      spec.pass_need(), spec.seed_count, spec.first_seed, p.seed(spec.seed_count - 1), g(spec.threshold), c.episodes, c.full_grid);
  md += "| controller | score [95 % interval] |";
  std::string rule = "|---|---|";
  for (const Effect& e : spec.effects) {
    md += " " + e.label + (e.unit.empty() ? "" : " [" + e.unit + "]") + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
    const Score& s = c.scores[ci];
    md += fmt::format("| {} | {:.3f} [{:.3f}, {:.3f}] |", p.controllers[ci], s.score, s.low, s.high);
    for (std::size_t ei = 0; ei < spec.effects.size(); ++ei) {
      std::string text;
      for (const SideResult& w : c.walks[ci][ei]) text += (text.empty() ? "" : " / ") + cell(p, ei, w);
      md += " " + text + " |";
    }
    md += "\n";
  }
  md += "\nTwo-sided ladders show `low / high`. Shares and intervals at each breaking point: breaking_points.csv; every "
        "level: stress.json (`levels`); every run: stress.csv.\n\n## Score by category\n\nThe score is the mean over "
        "categories of the share of successful runs, N runs per ladder level (nominal once per effect), a level beyond a "
        "breaking point counting as N failed runs.\n\n| controller | score |";
  rule = "|---|---|";
  for (const auto& cat : spec.categories) {
    md += " " + cat + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
    const Score& s = c.scores[ci];
    md += fmt::format("| {} | {:.3f} [{:.3f}, {:.3f}] |", p.controllers[ci], s.score, s.low, s.high);
    for (const auto& [cat, sr] : s.categories)
      md += fmt::format(" {:.3f} ({}/{}) |", sr.second ? static_cast<double>(sr.first) / sr.second : 0.0, sr.first, sr.second);
    md += "\n";
  }

  folder.write("stress.csv", csv);
  folder.write("stress.json", doc.dump(1) + "\n");
  folder.write("breaking_points.csv", bp_csv);
  folder.write("summary.md", md);
  folder.write("resolved_stress.yaml", "# Resolved by ipbench stress for preset " + p.preset + ": every default filled in.\n" +
                                           spec.resolved_yaml);
  YAML::Node resolved = YAML::Load(p.resolved_scenario_yaml);
  YAML::Node ctl(YAML::NodeType::Map);
  for (std::size_t i = 0; i < p.controllers.size() && i < resolved_blocks.size(); ++i) ctl[p.controllers[i]] = resolved_blocks[i];
  resolved["controllers"] = ctl;
  folder.write("resolved_scenario.yaml", "# The base scenario of the stress, resolved.\n" + outputs::yaml_text(resolved));

  if (p.options.figures) {
    // One figure per effect: each controller's success share against the level, with its Wilson band.
    for (std::size_t ei = 0; ei < spec.effects.size(); ++ei) {
      const Effect& e = spec.effects[ei];
      mglGraph gr(0, 1100, 650);
      std::vector<plot::Series> series;
      bool logx = e.scale == Scale::reciprocal;
      for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
        std::map<double, const LevelVerdict*> pts;
        for (const SideResult& w : c.walks[ci][ei]) {
          if (std::isfinite(p.nominal_levels[ei]) && !w.levels.empty() && w.levels.front().runs)
            pts[e.words() ? 0.0 : p.nominal_levels[ei]] = &w.levels.front();
          for (std::size_t j = 1; j < w.levels.size(); ++j)
            if (w.levels[j].runs) pts[w.levels[j].at.level] = &w.levels[j];
          for (const LevelVerdict& v : w.refined)
            if (v.runs) pts[v.at.level] = &v;
        }
        const std::string color = plot::plot_color(ci);
        plot::Series mid{{}, {}, p.controllers[ci], color + "-o"}, lo{{}, {}, "", color + "|"}, hi{{}, {}, "", color + "|"};
        for (const auto& [x, v] : pts) {
          const auto [l, h] = stats::wilson_interval(v->successes, v->runs);
          mid.x.push_back(x), mid.y.push_back(static_cast<double>(v->successes) / v->runs);
          lo.x.push_back(x), lo.y.push_back(l);
          hi.x.push_back(x), hi.y.push_back(h);
        }
        if (mid.x.empty()) continue;
        series.push_back(std::move(mid));
        series.push_back(std::move(lo));
        series.push_back(std::move(hi));
      }
      if (series.empty()) continue;
      const std::string xlabel = e.label + (e.unit.empty() ? "" : " [" + e.unit + "]") +
                                 (e.words() ? " (0 = " + e.values.front() + ", 1 = " + e.values.back() + ")" : "");
      plot::panel(gr, series, fmt::format("{}: success share (dashed: Wilson 95 %; threshold {})", plain(p.preset), g(spec.threshold)),
                  plain(xlabel), "share of seeds that succeed", true, logx, "", -1.4);
      folder.write("stress_" + e.name + ".png", png(gr));
    }
    // The scores with their intervals.
    mglGraph gr(0, 1000, 600);
    std::vector<plot::Series> series;
    for (std::size_t ci = 0; ci < p.controllers.size(); ++ci) {
      const Score& s = c.scores[ci];
      const std::string color = plot::plot_color(ci);
      const double x = static_cast<double>(ci + 1);
      series.push_back({{x}, {s.score}, fmt::format("{} {:.2f}", p.controllers[ci], s.score), color + " o"});
      series.push_back({{x, x}, {s.low, s.high}, "", color + "-"});
    }
    plot::panel(gr, series, "stress score (mean over categories of the success share) with its 95 % interval",
                "controller (legend order)", "score", true, false, "", -1.4);
    folder.write("scores.png", png(gr));
  }
  folder.commit();
  log << "wrote " << (fs::path(default_out(p)) / "summary.md").string() << " (" << c.episodes << " episodes; the full grid: "
      << c.full_grid << ")\n";
}

}  // namespace ipbench::stress
