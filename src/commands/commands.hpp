#pragma once
// The commands of the ipbench program, callable from the CLI and from tests. Each returns the exit code:
// 0 success, 1 a run failed, 2 bad input (ConfigError and the like are caught by the CLI), 3 an output could not be
// written (IoError).
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "engine/process_pool.hpp"
#include "sim/scenario.hpp"

namespace ipbench::commands {

struct RunOptions {
  std::string scenario_path;
  sim::ScenarioOverrides overrides;
  std::vector<std::string> plugins;
  std::string out_dir;  ///< default results/<scenario name>
  int jobs = 0;         ///< runs in parallel (0 = one per core); results do not depend on it
  engine::Isolation isolation = engine::Isolation::process;  ///< where controller code runs (docs/isolation.md)
};

/// What `ipbench run` computed, before (or instead of) writing it.
struct RunOutput {
  nlohmann::json metrics;                                   ///< metrics.json, provenance included
  std::vector<std::pair<std::string, sim::RunResult>> runs;  ///< per controller name, in the scenario's order
  std::vector<std::string> types;                           ///< controller type of each run
  std::size_t trace_every = 1;                              ///< physics steps between two trace.csv rows
  std::string resolved_scenario_yaml;                       ///< resolved_scenario.yaml
  std::string timing_csv;                                   ///< timing.csv (wall time, not reproducible)
  std::string out_dir;                                      ///< where it was written ("" when not)
  bool any_failed = false;
};

/// The work of `ipbench run`: loads the scenario, runs every controller (isolated as options say) and, when
/// `write` is set, writes the output folder (checked and locked before the runs). Throws ConfigError on bad input.
RunOutput run_scenario(const RunOptions& options, std::ostream& log, bool write);

/// `ipbench run`: every controller of the scenario, metrics.json + <controller>/trace.csv + resolved scenario.
int command_run(const RunOptions& options, std::ostream& log);
/// `ipbench list`: one registered controller name per line.
int command_list(const std::vector<std::string>& plugins, std::ostream& out);
/// `ipbench linearize`: analytic and MuJoCo linear models as JSON (or a readable table).
int command_linearize(const std::string& model, const sim::ScenarioOverrides& overrides, bool json, std::ostream& out);
/// What `ipbench design --json` prints, plus "controller" and "type"; a controller whose worker died has
/// "worker_failure" (the reason) and "detail" instead.
nlohmann::json design_scenario(const RunOptions& options, const std::string& controller);
/// `ipbench design`: gains, closed-loop poles, state space of one controller.
int command_design(const RunOptions& options, const std::string& controller, bool json, std::ostream& out);

}  // namespace ipbench::commands
