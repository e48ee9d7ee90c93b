#include "table4/writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "host/catalog.hpp"
#include "outputs/writers.hpp"
#include "engine/controller_runs.hpp"
#include "table4/figures.hpp"
#include "study/record.hpp"

namespace ipbench::table4 {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string markdown(const std::string& preset, const std::string& caption, const std::vector<std::string>& controllers,
                     const std::vector<Row>& rows, const PaperValues& paper) {
  std::string md = fmt::format("# Table 4 regenerated, preset `{}`\n\n{}\n\n", preset, caption);
  md += "| metric | unit |";
  for (const auto& c : controllers) md += " " + (paper_column(c).empty() ? c : paper_column(c) + " `" + c + "`") + " |";
  md += "\n|---|---|";
  for (size_t i = 0; i < controllers.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& r : rows) {
    md += "| " + r.label + " | " + r.unit + " |";
    for (const auto& c : controllers) {
      const std::string p = paper_value(paper, r, c);
      md += " " + (p.empty() ? cell(r.values.at(c)) : p + " / " + cell(r.values.at(c))) + " |";
    }
    md += "\n";
  }
  md += "\nPaper values are copied from `data/table4_paper.csv` (the paper took them from other papers with other "
        "plants; its steady-state error is in %, its noise column is the noise each source used, its robustness and "
        "stability rows are words). Definitions of every row: docs/table4.md. Controller compute time per step is "
        "wall time and machine-dependent, so it is in `timing.csv`, not here.\n";
  return md;
}

// CSV in long form (one line per row and controller) and the JSON rows.
std::pair<std::string, json> csv_and_json(const std::vector<std::string>& controllers, const std::vector<Row>& rows,
                                          const PaperValues& paper) {
  std::string csv = "metric,unit,controller,paper,ours\n";
  json jrows = json::array();
  for (const auto& r : rows) {
    json jr = {{"metric", r.key},           {"label", r.label},
               {"unit", r.unit},            {"definition", r.definition},
               {"better", better_name(r.better)}, {"values", json::object()}};
    for (const auto& c : controllers) {
      const std::string p = paper_value(paper, r, c);
      const json& v = r.values.at(c);
      const std::string ours = v.is_number() ? fmt::format("{:.9g}", v.get<double>()) : cell(v);
      csv += fmt::format("{},{},{},{},{}\n", r.key, r.unit, c, p.find(',') == std::string::npos ? p : "\"" + p + "\"", ours);
      jr["values"][c] = {{"paper", p.empty() ? json(nullptr) : json(p)}, {"ours", v}};
    }
    jrows.push_back(jr);
  }
  return {csv, jrows};
}

void figures(const PresetOutput& o, std::ostream& log) {
  const Table4Runner& runner = o.runner;
  const std::string& preset = o.preset;
  const engine::Experiment& ex = runner.preset(preset);
  FigureInputs in;
  in.preset = preset;
  in.controllers = o.plan.controllers;
  in.forces_N = o.plan.spec.figure_forces;
  in.write = [&](const std::string& name, const std::string& png) { o.out.write("figures/" + name, png); };
  log << "table4: figures of preset " << preset << ": " << figure_runs(o.plan.controllers, o.plan.spec.figure_forces).size()
      << " runs, then drawing\n";
  // Controller code runs in workers only: every run and design the figures draw is computed here, contained,
  // and the drawing code is answered from these.
  const std::vector<FigureRun> wanted = figure_runs(o.plan.controllers, o.plan.spec.figure_forces);
  engine::IsolationOptions iso = engine::isolation_for(ex.scenario(), o.isolation);
  iso.label = [&](std::size_t i) { return preset + "/" + wanted[i].controller + "/figure"; };
  const std::vector<sim::RunResult> runs = engine::map_contained<sim::RunResult>(
      wanted.size(),
      [&](std::size_t i) { return runner.simulate(preset, wanted[i].controller, runner.variant(preset, wanted[i].sets)); },
      engine::run_codec(), {.jobs = o.jobs}, iso);
  const std::vector<std::string>& controllers = o.plan.controllers;
  iso.label = [&](std::size_t i) { return preset + "/" + controllers[i] + "/design"; };
  const std::vector<DesignReport> designs = engine::map_contained<DesignReport>(
      controllers.size(),
      [&](std::size_t i) {
        return engine::watched_design_report(*ex.configure(runner.entry(preset, controllers[i])).controller, ex.scenario());
      },
      {engine::encode_linear_design, engine::decode_linear_design,
       [](std::size_t, const engine::WorkerFailure&) { return DesignReport{}; }},
      {.jobs = o.jobs}, iso);
  in.simulate = [&](const std::string& c, const std::vector<std::string>& sets) {
    for (std::size_t i = 0; i < wanted.size(); ++i)
      if (wanted[i].controller == c && wanted[i].sets == sets) return runs[i];
    throw std::logic_error("figures asked for a run figure_runs() does not list: " + c);
  };
  in.simulate_open_loop = [&](const std::vector<std::string>& sets) {
    engine::ZeroController zero;
    return engine::Experiment::run(zero, runner.variant(preset, sets), ex.model());
  };
  in.context = ex.context();
  in.design = [&](const std::string& c) {
    const auto it = std::find(controllers.begin(), controllers.end(), c);
    return designs.at(static_cast<std::size_t>(it - controllers.begin()));
  };
  write_figures(in);
}

// The equal-budget tables of an `ipbench tune` output for this preset (tuned.md, front.md without their titles)
// and its figures, copied beside the table.
std::string tuning_section(const TuningTables& t, bool columns_tuned, const outputs::OutputFolder& out) {
  auto body = [](const std::string& text) {
    std::string outp, line;
    std::istringstream in(text);
    while (std::getline(in, line))
      if (line.rfind("# ", 0) != 0) outp += (line.rfind("## ", 0) == 0 ? "#" : "") + line + "\n";
    return outp;
  };
  std::string md = "\n## Every controller tuned by one optimizer, budget and cost (`ipbench tune`, " + t.preset_dir + ")\n\n";
  md += columns_tuned ? "The columns above use these tuned blocks.\n"
                      : "The columns above use each controller's defaults; `ipbench table4 --tuned " + t.dir +
                            "` gives the same table with the tuned blocks.\n";
  md += body(t.tuned_md);
  for (const auto& [name, bytes] : t.figures) out.write("tuning/" + name, bytes);
  md += "\n![best cost against episodes](tuning/convergence.png)\n";
  if (!t.front_md.empty()) {
    md += "\n### Fronts\n" + body(t.front_md);
    md += "\n![fronts: peak abs(theta) and settling time against control energy](tuning/front.png)\n";
  }
  return md;
}

}  // namespace

void write_preset(const PresetOutput& o, std::ostream& log) {
  const Table4Spec& spec = o.plan.spec;
  const std::vector<std::string>& controllers = o.plan.controllers;
  const engine::Experiment& ex = o.runner.preset(o.preset);
  const sim::Scenario& base = ex.scenario();
  const auto stress = o.plan.stress.find(o.preset);
  const std::vector<Row> rows =
      build_rows(spec, base, o.preset, controllers, o.results, stress == o.plan.stress.end() ? nullptr : &stress->second);
  std::string caption = table_caption(base, o.preset);
  if (o.plan.columns_tuned)
    caption += " Controllers: the blocks tuned by `ipbench tune` in " + o.plan.tuned_from.at(o.preset) +
               " (objective, budget and seeds below), not the defaults.";
  std::string md = markdown(o.preset, caption, controllers, rows, o.paper);
  const auto [csv, jrows] = csv_and_json(controllers, rows, o.paper);
  // Where a controller failed its own runs, the first such item says why, with the worker's or the loop's detail.
  json failures = json::object();
  for (const auto& c : controllers) {
    int count = 0, of = 0;
    json first;
    for (const auto& it : o.plan.items) {
      if (it.preset != o.preset || it.controller != c) continue;
      ++of;
      const json& r = o.results.at(it.id());
      if (!study::is_fault(r)) continue;
      if (count++ == 0) first = {{"item", it.id()}, {"reason", r["failure_reason"]}, {"detail", r.value("failure_detail", json(""))}};
    }
    if (count > 0) failures[c] = {{"items_failed", count}, {"items", of}, {"first", first}};
  }
  if (!failures.empty()) {
    md += "\n## Controller faults\n\n";
    for (const auto& [c, f] : failures.items())
      md += fmt::format("- `{}`: {} of {} items; first `{}`: {}: {}\n", c, f["items_failed"].get<int>(), f["items"].get<int>(),
                        f["first"]["item"].get<std::string>(), f["first"]["reason"].get<std::string>(),
                        f["first"]["detail"].is_string() ? f["first"]["detail"].get<std::string>() : std::string());
  }
  if (const auto t = o.plan.tuning_tables.find(o.preset); t != o.plan.tuning_tables.end())
    md += tuning_section(t->second, o.plan.columns_tuned, o.out);
  json provenance = outputs::provenance_json();
  provenance["plugins"] = host::plugin_fingerprints(o.plan.catalog);
  if (o.plan.columns_tuned) provenance["tuned_from"] = o.plan.tuned_from.at(o.preset);
  if (stress != o.plan.stress.end()) {
    provenance["stress_from"] = o.plan.stress_from.at(o.preset);
    provenance["stress_revision"] = stress->second.at("provenance").value("git_revision", json());
  }
  std::vector<std::string> words{"ipbench", "table4", "--preset", o.preset};
  words.insert(words.end(), o.plan.command_options.begin(), o.plan.command_options.end());
  provenance["command"] = outputs::shell_line(words);
  provenance["spec"] = spec.file;
  provenance["base_scenario"] = spec.base_scenario_shown;
  provenance["seed"] = base.seed;
  provenance["monte_carlo_seed"] = spec.mc_seed;
  provenance["date_is"] = "commit date of git_revision, not the clock, so reruns of the same code write the same bytes";
  json table = {{"preset", o.preset}, {"caption", caption}, {"controllers", controllers}, {"rows", jrows},
                {"provenance", provenance}};
  if (!failures.empty()) table["controller_faults"] = failures;
  std::string timing_csv = "controller,step_cost_ns_median\n";
  for (const auto& c : controllers) {
    const auto it = o.timing.find(Item{o.preset, c, Task::nominal, 0}.id());
    timing_csv += fmt::format("{},{}\n", c, it == o.timing.end() ? std::string("") : fmt::format("{:.0f}", it->second));
  }
  // Resolved scenario: the base with every controller's resolved block.
  YAML::Node resolved = YAML::Clone(base.resolved);
  for (const auto& c : controllers) {
    const auto it = o.resolved_blocks.find(c);
    if (it != o.resolved_blocks.end() && it->second && !it->second.IsNull()) resolved["controllers"][c] = YAML::Clone(it->second);
  }
  o.out.write("table4.md", md);
  o.out.write("table4.csv", csv);
  o.out.write("table4.json", table.dump(2) + "\n");
  o.out.write("resolved_scenario.yaml", "# Resolved from " + spec.base_scenario_shown + " for preset " + o.preset +
                                            " by ipbench table4.\n" + outputs::yaml_text(resolved));
  o.out.write("resolved_table4_spec.yaml", outputs::yaml_text(spec.resolved));
  o.out.write("provenance.json", provenance.dump(2) + "\n");
  if (!o.timing.empty()) o.out.write("timing.csv", timing_csv);
  if (o.figures) figures(o, log);
  o.out.commit();
  if (o.figures) log << "wrote figures to " << o.out.final_path("figures") << "\n";
  log << "wrote " << o.out.final_path("table4.md") << "\n";
}

}  // namespace ipbench::table4
