// ipbench command line: run, list, linearize, design, tune, table4, sweep, stress, merge, slurm, render, report. Exit codes: 0 ok, 1 a run failed, 2 bad input,
// 3 an output could not be written (kExitCodes).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "control/riccati.hpp"
#include "plant/cartpole_plant.hpp"
#include "commands/render.hpp"
#include "commands/merge.hpp"
#include "commands/table4.hpp"
#include "commands/tuned_inputs.hpp"
#include "study/study.hpp"
#include "commands/report.hpp"
#include "commands/sweep.hpp"
#include "commands/stress.hpp"
#include "commands/tuned_inputs.hpp"
#include "commands/tune.hpp"
#include "commands/commands.hpp"
#include "outputs/output_folder.hpp"
#include "commands/slurm.hpp"
#include "outputs/writers.hpp"

namespace {

const char* kExitCodes =
    "Exit codes: 0 ok; 1 a run failed (its results are still written); 2 bad input (one line naming file, line\n"
    "and key; nothing written); 3 an output could not be written (one line naming it and the system's reason,\n"
    "e.g. a read-only folder or a full disk, or another ipbench is writing it; the previous output is kept).";

void add_isolation(CLI::App* cmd, std::string& isolation) {
  cmd->add_option("--isolation", isolation,
                  "where controller code runs: process (default: worker processes, so a controller that crashes, hangs or "
                  "eats memory fails alone) or none (threads of this process; for debugging)")
      ->check(CLI::IsMember({"process", "none"}));
}

void add_tuned(CLI::App* cmd, std::string& dir) {
  cmd->add_option("--tuned", dir,
                  "controller blocks written by `ipbench tune` (DIR/<controller>.yaml; for table4 DIR/<preset>/ when "
                  "present) replace the scenario's");
}

void add_overrides(CLI::App* cmd, ipbench::sim::ScenarioOverrides& o, std::string& preset) {
  cmd->add_option("--preset", preset, "plant preset, overrides the scenario's")->check(CLI::IsMember({"paper", "ctms", "ip02"}));
  cmd->add_option("--set", o.set, "override a scenario key, e.g. --set plant.pole_mass_kg=0.25 (repeatable)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ipbench: one MuJoCo cart-pole plant, many controllers, honest metrics"};
  app.require_subcommand(1);
  app.footer(kExitCodes);
  app.set_version_flag("--version", [] { return ipbench::outputs::version_line(); }, "print the version and git revision");
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");

  ipbench::commands::RunOptions run;
  std::string preset, isolation = "process";
  bool json = false;
  std::string model, design_controller, tuned_dir;

  auto* run_cmd = app.add_subcommand("run", "run a scenario with its controllers");
  run_cmd->add_option("scenario", run.scenario_path, "scenario YAML file")->required();
  run_cmd->add_option("--controller", run.overrides.controllers, "run only this controller (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "output folder (default results/<scenario name>)");
  run_cmd->add_option("--jobs", run.jobs, "runs in parallel (default: one per core; results do not depend on it)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_overrides(run_cmd, run.overrides, preset);
  add_tuned(run_cmd, tuned_dir);
  add_isolation(run_cmd, isolation);

  auto* list_cmd = app.add_subcommand("list", "print the registered controller names");
  list_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");

  auto* lin_cmd = app.add_subcommand("linearize", "analytic and MuJoCo linear models about upright");
  lin_cmd->add_option("--model", model, "MJCF file (default: the built-in cart-pole)");
  lin_cmd->add_flag("--json", json, "print JSON");
  ipbench::sim::ScenarioOverrides lin_overrides;
  add_overrides(lin_cmd, lin_overrides, preset);

  auto* design_cmd = app.add_subcommand("design", "design one controller of a scenario and report it");
  design_cmd->add_option("scenario", run.scenario_path, "scenario YAML file")->required();
  design_cmd->add_option("--controller", design_controller, "controller name")->required();
  design_cmd->add_flag("--json", json, "print JSON");
  design_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_overrides(design_cmd, run.overrides, preset);
  add_tuned(design_cmd, tuned_dir);
  add_isolation(design_cmd, isolation);

  ipbench::tune::TuneOptions tune;
  int tune_budget = 0;
  long long tune_seed = -1;
  auto* tune_cmd = app.add_subcommand(
      "tune", "tune every controller of a scenario by one optimizer, budget and cost; report on held-out seeds");
  tune_cmd->add_option("scenario", tune.scenario_path, "scenario YAML file (its tuning: block sets the objective)")->required();
  tune_cmd->add_option("--controller", tune.overrides.controllers, "tune only this controller (repeatable)");
  tune_cmd->add_option("--budget", tune_budget, "simulated episodes per controller (overrides tuning.budget_episodes)")
      ->check(CLI::PositiveNumber);
  tune_cmd->add_option("--seed", tune_seed, "optimizer seed (overrides tuning.seed)")->check(CLI::NonNegativeNumber);
  tune_cmd->add_option("--jobs", tune.jobs, "optimizer runs in parallel (default: one per core; results do not depend on it)")
      ->check(CLI::NonNegativeNumber);
  tune_cmd->add_option("--out", tune.out_dir, "output folder (default results/tuned/<scenario name>)");
  tune_cmd->add_flag("--front", tune.spec.front, "also find each controller's front of cost against control effort (NSGA-II)");
  tune_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  std::string tune_shard;
  tune_cmd->add_option("--shard", tune_shard,
                       "run only slice K of N of the optimizer runs and write DIR/shard-K-of-N.json (K/N); "
                       "`ipbench merge` runs the test seeds");
  tune_cmd->add_flag("--resume", tune.resume, "keep the optimizer runs an interrupted tuning of the same study finished");
  add_overrides(tune_cmd, tune.overrides, preset);
  add_isolation(tune_cmd, isolation);

  ipbench::commands::Table4Options table;
  std::string table_preset = "all", shard;
  auto* table_cmd = app.add_subcommand("table4", "regenerate the paper's Table 4 and figures on one plant");
  table_cmd->add_option("--preset", table_preset, "plant preset")->check(CLI::IsMember({"paper", "ctms", "ip02", "all"}));
  table_cmd->add_option("--out", table.out_dir, "output folder (default results/table4)");
  table_cmd->add_option("--jobs", table.jobs, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  table_cmd->add_option("--shard", shard, "run only slice K of N of the work list and write a partial result (K/N)");
  table_cmd->add_option("--spec", table.spec_path, "what to measure (default: scenarios/table4.yaml of the ipbench installation or source tree)");
  table_cmd->add_flag("!--no-figures", table.figures, "skip the figures");
  table_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  table_cmd->add_option("--set", table.sets,
                        "override a key of the base scenario, e.g. --set control.u_max=20 or "
                        "--set controllers.lqr.Q={diag: [10, 1, 100, 1]} (repeatable)");
  table_cmd->add_option("--controller", table.controllers, "only this controller's column (repeatable)");
  table_cmd->add_flag("--resume", table.resume,
                      "keep the items an interrupted run of the same table finished (its journal beside each preset "
                      "folder) and run only the others; the result is the same as an uninterrupted run");
  add_isolation(table_cmd, isolation);
  add_tuned(table_cmd, table.tuned_dir);
  table_cmd->add_option("--stress", table.stress_dir,
                        "add rows from these `ipbench stress` outputs (DIR/<preset>/stress.json): the breaking input "
                        "delay, mass errors and score");
  table_cmd->add_option("--tuning-tables", table.tuning_tables_dir,
                        "show the equal-budget tables and fronts of these `ipbench tune` outputs (DIR/<preset>/) under "
                        "each preset's table; --tuned shows its own");

  ipbench::sweep::SweepOptions sweep;
  std::string sweep_shard;
  auto* sweep_cmd = app.add_subcommand("sweep", "run controllers over grids, ranges or samples of any scenario keys");
  sweep_cmd->add_option("sweep", sweep.sweep_path, "sweep YAML file (docs/sweep.md)")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "output folder (default results/sweeps/<sweep file name>)");
  sweep_cmd->add_option("--jobs", sweep.jobs, "runs in parallel (default: one per core; results do not depend on it)")
      ->check(CLI::NonNegativeNumber);
  sweep_cmd->add_option("--shard", sweep_shard, "run only slice K of N of the runs and write DIR/shard-K-of-N.json (K/N)");
  sweep_cmd->add_flag("--resume", sweep.resume, "keep the runs an interrupted run of the same sweep finished");
  sweep_cmd->add_flag("!--no-figures", sweep.figures, "skip the plots");
  sweep_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_isolation(sweep_cmd, isolation);

  ipbench::stress::StressOptions stress;
  std::string stress_shard, stress_preset, stress_tuned;
  auto* stress_cmd = app.add_subcommand(
      "stress", "where each controller breaks: ladders of plant-side effects, breaking points with intervals, scores");
  stress_cmd->add_option("scenario", stress.scenario_path, "the base scenario (e.g. scenarios/impulse_1N.yaml)")->required();
  stress_cmd->add_option("--spec", stress.spec_path, "stress spec YAML over the defaults (docs/stress.md; default: src/stress/default.yaml)");
  stress_cmd->add_option("--preset", stress_preset, "plant preset, overrides the scenario's")->check(CLI::IsMember({"paper", "ctms", "ip02"}));
  stress_cmd->add_option("--controller", stress.controllers, "stress this controller (repeatable; default: the spec's, else the scenario's)");
  stress_cmd->add_option("--set", stress.sets, "override a key of the base scenario for every run (repeatable)");
  add_tuned(stress_cmd, stress_tuned);
  stress_cmd->add_option("--seeds", stress.seeds, "seeds a level (overrides seeds.count)")->check(CLI::PositiveNumber);
  stress_cmd->add_option("--jobs", stress.jobs, "runs in parallel (default: one per core; results do not depend on it)")
      ->check(CLI::NonNegativeNumber);
  stress_cmd->add_option("--shard", stress_shard, "run only the ladders of slice K of N and write DIR/shard-K-of-N.json (K/N)");
  stress_cmd->add_flag("--resume", stress.resume, "keep the runs an interrupted stress of the same study finished");
  stress_cmd->add_option("--out", stress.out_dir, "output folder (default results/stress/<scenario>/<preset>, with --tuned results/stress_tuned/...)");
  stress_cmd->add_flag("!--no-figures", stress.figures, "skip the figures");
  stress_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_isolation(stress_cmd, isolation);

  std::vector<std::string> merge_dirs;
  std::string merge_sweep;
  auto* merge_cmd = app.add_subcommand(
      "merge", "combine table4, sweep or tune --shard outputs into the outputs of a single run (the shards record "
               "their spec and options)");
  merge_cmd->add_option("dirs", merge_dirs, "folders holding shard-K-of-N.json files")->required();
  merge_cmd->add_option("--out", table.out_dir, "output folder (default results/table4, for a sweep results/sweeps/<name>)");
  merge_cmd->add_option("--spec", table.spec_path, "for table4 shards: the spec file, where it is not at the path they recorded");
  merge_cmd->add_option("--plugin", plugins, "the plugins the shards ran with (they are recorded; given, they must match); repeatable");
  merge_cmd->add_option("--set", table.sets, "the --set options the shards ran with (they are recorded; given, they must match); repeatable");
  bool merge_no_figures = false;
  merge_cmd->add_flag("--no-figures", merge_no_figures,
                      "the shards' --no-figures (recorded by them; given, it must match what they recorded)");
  merge_cmd->add_option("--sweep", merge_sweep, "for sweep shards: the sweep file, where it is not at the path they recorded");
  add_isolation(merge_cmd, isolation);

  ipbench::commands::SlurmOptions slurm;
  auto* slurm_cmd = app.add_subcommand(
      "slurm", "run table4, sweep, tune or stress as a Slurm job array (one shard per task) and a merge job, and wait for them");
  slurm_cmd->add_option("subcommand", slurm.subcommand, "the sharded command: table4, sweep, tune or stress")->required();
  slurm_cmd->add_option("args", slurm.args,
                        "after --: the command's own arguments, e.g. -- --preset ctms (not --out, --shard, --jobs)");
  slurm_cmd->add_option("--tasks", slurm.tasks, "array tasks, one shard each")->required();
  slurm_cmd->add_option("--out", slurm.out_dir,
                        "output folder: the command's outputs, DIR/shards and DIR/slurm (scripts, logs); on storage "
                        "every node sees")
      ->required();
  slurm_cmd->add_option("--partition", slurm.partition, "Slurm partition (default: the cluster's default)");
  slurm_cmd->add_option("--time-limit", slurm.time_limit_min, "time limit of each job, minutes (default: the partition's)");
  slurm_cmd->add_option("--cpus-per-task", slurm.cpus_per_task, "CPUs per array task, its --jobs (default: Slurm's, 1)");
  slurm_cmd->add_flag("!--no-wait", slurm.wait, "submit, print the job ids and return without waiting");

  ipbench::render::RenderOptions render;
  int render_fps = 0;
  std::string render_size, render_layout;
  auto* render_cmd = app.add_subcommand("render", "an MP4 of the scenario's controllers side by side (off-screen, OSMesa)");
  render_cmd->add_option("scenario", render.scenario_path, "scenario YAML file")->required();
  render_cmd->add_option("--controller", render.overrides.controllers, "render only this controller (repeatable)");
  render_cmd->add_option("--out", render.out, "output FILE.mp4 (default results/videos/<scenario name>.mp4)");
  render_cmd->add_option("--fps", render_fps, "frames per second (default 30)")->check(CLI::Range(1, 240));
  render_cmd->add_option("--size", render_size, "size of one tile, WxH (default 640x480)");
  render_cmd->add_option("--layout", render_layout, "grid or row (default grid)")->check(CLI::IsMember({"grid", "row"}));
  render_cmd->add_option("--gif", render.gif, "also write an animated GIF preview FILE.gif");
  render_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_overrides(render_cmd, render.overrides, preset);
  add_tuned(render_cmd, tuned_dir);
  add_isolation(render_cmd, isolation);

  ipbench::site::ReportOptions report;
  auto* report_cmd = app.add_subcommand(
      "report",
      "a static site (no network, no server) of the results: who leads, Table 4, figures, plots, videos, tuning, stress, sweeps");
  report_cmd->add_option("results", report.results_dir, "the folder the other commands wrote into (default results)");
  report_cmd->add_option("--out", report.out_dir, "the site's folder (default RESULTS/report); open DIR/index.html");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!preset.empty()) {
    run.overrides.preset = preset;
    lin_overrides.preset = preset;
    render.overrides.preset = preset;
    tune.overrides.preset = preset;
  }
  run.plugins = plugins;
  if (!tuned_dir.empty()) {
    try {
      const auto tuned = std::make_shared<const ipbench::sim::TunedBlocks>(ipbench::commands::load_tuned_blocks(tuned_dir));
      run.overrides.tuned = render.overrides.tuned = tuned;
    } catch (const ipbench::ConfigError& e) {
      std::cerr << "ipbench: error: " << e.what() << "\n";
      return 2;
    }
  }
  const auto iso = isolation == "none" ? ipbench::engine::Isolation::none : ipbench::engine::Isolation::process;
  run.isolation = render.isolation = table.isolation = iso;
  try {
    if (*run_cmd) return ipbench::commands::command_run(run, std::cerr);
    if (*report_cmd) return ipbench::commands::command_report(report, std::cerr);
    if (*render_cmd) {
      render.plugins = plugins;
      if (render_fps > 0) render.video.fps = render_fps;
      if (!render_size.empty()) render.video.size = render_size;
      if (!render_layout.empty()) render.video.layout = render_layout;
      return ipbench::commands::command_render(render, std::cerr);
    }
    if (*list_cmd) return ipbench::commands::command_list(plugins, std::cout);
    if (*slurm_cmd) {
      // `ipbench --plugin SO slurm ...`: the tasks and the merge load it too.
      for (const auto& p : plugins) slurm.args.insert(slurm.args.end(), {"--plugin", p});
      return ipbench::commands::command_slurm(slurm, std::cerr);
    }
    if (*lin_cmd) return ipbench::commands::command_linearize(model, lin_overrides, json, std::cout);
    if (*design_cmd) return ipbench::commands::command_design(run, design_controller, json, std::cout);
    const auto parse_shard = [](const std::string& text, int& index, int& count) {
      const ipbench::study::Shard sh = ipbench::study::parse_shard(text);
      index = sh.index;
      count = sh.count;
    };
    if (*tune_cmd) {
      tune.plugins = plugins;
      tune.isolation = iso;
      if (tune_budget > 0) tune.spec.budget_episodes = tune_budget;
      if (tune_seed >= 0) tune.spec.seed = static_cast<std::uint64_t>(tune_seed);
      tune.progress = &std::cerr;
      parse_shard(tune_shard, tune.shard_index, tune.shard_count);
      return ipbench::commands::command_tune(tune, std::cerr);
    }
    if (*sweep_cmd) {
      sweep.plugins = plugins;
      sweep.isolation = iso;
      parse_shard(sweep_shard, sweep.shard_index, sweep.shard_count);
      return ipbench::commands::command_sweep(sweep, std::cerr);
    }
    if (*stress_cmd) {
      stress.plugins = plugins;
      stress.isolation = iso;
      if (!stress_preset.empty()) stress.preset = stress_preset;
      if (!stress_tuned.empty()) {
        stress.tuned_dir = ipbench::commands::tuned_dir_for(stress_tuned, stress_preset.empty() ? "" : stress_preset);
        stress.tuned = std::make_shared<const ipbench::sim::TunedBlocks>(ipbench::commands::load_tuned_blocks(stress.tuned_dir));
      }
      parse_shard(stress_shard, stress.shard_index, stress.shard_count);
      return ipbench::commands::command_stress(stress, std::cerr);
    }
    if (*table_cmd) {
      table.plugins = plugins;
      if (table_preset != "all") table.presets = {table_preset};
      parse_shard(shard, table.shard_index, table.shard_count);
      return ipbench::commands::command_table4(table, std::cerr);
    }
    if (*merge_cmd) {
      ipbench::commands::MergeOptions m;
      m.dirs = merge_dirs;
      m.out_dir = merge_cmd->get_option("--out")->count() > 0 ? table.out_dir : std::string();
      m.spec_path = table.spec_path;
      m.sweep_path = merge_sweep;
      m.sets = table.sets;
      m.plugins = plugins;
      m.isolation = iso;
      m.progress = &std::cerr;
      if (merge_no_figures) m.figures = false;
      return ipbench::commands::command_merge(m, std::cerr);
    }
  } catch (const ipbench::IoError& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 3;
  } catch (const ipbench::ConfigError& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  } catch (const ipbench::plant::PlantError& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  } catch (const ipbench::control::DesignError& e) {
    std::cerr << "ipbench: error: design failed: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
