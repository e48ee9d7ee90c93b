#pragma once
// The commands of the ipbench program, callable from the CLI and from tests. Each returns the exit code:
// 0 success, 1 a run failed, 2 bad input (ConfigError and the like are caught by the CLI), 3 an output could not be
// written (IoError).
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"
#include "sim/scenario.hpp"

namespace ipbench::app {

struct RunOptions {
  std::string scenario_path;
  sim::ScenarioOverrides overrides;
  std::vector<std::string> plugins;
  std::string out_dir;  ///< default results/<scenario name>
  int jobs = 0;         ///< runs in parallel (0 = one per core); results do not depend on it
  engine::Isolation isolation = engine::Isolation::process;  ///< where controller code runs (docs/isolation.md)
};

/// `ipbench run`: every controller of the scenario, metrics.json + <controller>/trace.csv + resolved scenario.
int command_run(const RunOptions& options, std::ostream& log);
/// `ipbench list`: one registered controller name per line.
int command_list(const std::vector<std::string>& plugins, std::ostream& out);
/// `ipbench linearize`: analytic and MuJoCo linear models as JSON (or a readable table).
int command_linearize(const std::string& model, const sim::ScenarioOverrides& overrides, bool json, std::ostream& out);
/// `ipbench design`: gains, closed-loop poles, state space of one controller.
int command_design(const RunOptions& options, const std::string& controller, bool json, std::ostream& out);

}  // namespace ipbench::app
