#include "report/table4_writers.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "app/writers.hpp"
#include "report/figures.hpp"

namespace ipbench::report {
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
    json jr = {{"metric", r.key}, {"label", r.label}, {"unit", r.unit}, {"values", json::object()}};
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

void figures(const PresetOutput& o) {
  const Table4Runner& runner = o.runner;
  const std::string& preset = o.preset;
  const engine::Experiment& ex = runner.preset(preset);
  FigureInputs in;
  in.preset = preset;
  in.controllers = o.plan.controllers;
  in.forces_N = o.plan.spec.figure_forces;
  in.write = [&](const std::string& name, const std::string& png) { o.out.write("figures/" + name, png); };
  in.simulate = [&](const std::string& c, const std::vector<std::string>& sets) {
    return runner.simulate(preset, c, runner.variant(preset, sets));
  };
  in.simulate_open_loop = [&](const std::vector<std::string>& sets) {
    engine::ZeroController zero;
    return engine::Experiment::run(zero, runner.variant(preset, sets), ex.model());
  };
  in.context = ex.context();
  in.design = [&](const std::string& c) { return ex.configure(c).controller->design_report(); };
  write_figures(in);
}

}  // namespace

void write_preset(const PresetOutput& o, std::ostream& log) {
  const Table4Spec& spec = o.plan.spec;
  const std::vector<std::string>& controllers = o.plan.controllers;
  const engine::Experiment& ex = o.runner.preset(o.preset);
  const sim::Scenario& base = ex.scenario();
  const std::vector<Row> rows = build_rows(spec, base, o.preset, controllers, o.results);
  const std::string caption = table_caption(base, o.preset);
  const std::string md = markdown(o.preset, caption, controllers, rows, o.paper);
  const auto [csv, jrows] = csv_and_json(controllers, rows, o.paper);
  json provenance = app::provenance_json();
  provenance["spec"] = spec.file;
  provenance["base_scenario"] = spec.base_scenario_shown;
  provenance["seed"] = base.seed;
  provenance["monte_carlo_seed"] = spec.mc_seed;
  provenance["date_is"] = "commit date of git_revision, not the clock, so reruns of the same code write the same bytes";
  const json table = {{"preset", o.preset}, {"caption", caption}, {"controllers", controllers}, {"rows", jrows},
                      {"provenance", provenance}};
  std::string timing_csv = "controller,step_cost_ns_median\n";
  for (const auto& c : controllers) {
    const auto it = o.timing.find(Item{o.preset, c, Task::nominal, 0}.id());
    timing_csv += fmt::format("{},{}\n", c, it == o.timing.end() ? std::string("") : fmt::format("{:.0f}", it->second));
  }
  // Resolved scenario: the base with every controller's resolved block.
  YAML::Node resolved = YAML::Clone(base.resolved);
  for (const auto& c : controllers) resolved["controllers"][c] = ex.configure(c).resolved_block;
  o.out.write("table4.md", md);
  o.out.write("table4.csv", csv);
  o.out.write("table4.json", table.dump(2) + "\n");
  o.out.write("resolved_scenario.yaml", "# Resolved from " + spec.base_scenario_shown + " for preset " + o.preset +
                                            " by ipbench table4.\n" + app::yaml_text(resolved));
  o.out.write("resolved_table4_spec.yaml", app::yaml_text(spec.resolved));
  o.out.write("provenance.json", provenance.dump(2) + "\n");
  if (!o.timing.empty()) o.out.write("timing.csv", timing_csv);
  if (o.figures) figures(o);
  o.out.commit();
  if (o.figures) log << "wrote figures to " << o.out.final_path("figures") << "\n";
  log << "wrote " << o.out.final_path("table4.md") << "\n";
}

}  // namespace ipbench::report
