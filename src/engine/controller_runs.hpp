#pragma once
// The scenario's controllers configured and run with the isolation asked for: what `run`, `render` and `design`
// do, written once. Controller code (configure, compute, design_report) runs only inside the workers, so a
// controller that crashes, hangs or eats memory fails alone, with its reason, and the others are untouched.
#include <optional>
#include <string>
#include <vector>

#include "engine/experiment.hpp"
#include "engine/process_pool.hpp"

namespace ipbench::engine {

/// How configuring one controller ended: its resolved block, or why its worker failed.
struct ConfigureOutcome {
  YAML::Node resolved_block;            ///< null when the worker failed
  std::optional<WorkerFailure> failure;
};

/// Configures each entry against ex (in workers with process isolation) and returns the resolved blocks. A
/// ConfigError (a bad key, a failed design) is rethrown: that is bad input, reported before anything runs.
std::vector<ConfigureOutcome> configure_contained(const Experiment& ex, const std::vector<sim::ControllerEntry>& entries,
                                                  const WorkOptions& opts, const IsolationOptions& iso);

/// One scenario controller: its resolved block (null if configure() failed in its worker) and its run.
struct ControllerOutcome {
  sim::ControllerEntry entry;
  YAML::Node resolved_block;
  sim::RunResult run;
};

/// Configures every controller of the scenario of `ex` (an experiment prepared with ConfigureWhen::later), then
/// runs each that configured, in scenario order. ConfigError is rethrown before any run starts.
std::vector<ControllerOutcome> run_controllers(const Experiment& ex, const WorkOptions& opts, const IsolationOptions& iso);

/// Isolation options with the scenario's worker memory limit.
IsolationOptions isolation_for(const sim::Scenario& scenario, Isolation mode);

/// A codec for results that are already bytes (JSON text, YAML text).
Codec<std::string> text_codec(std::string (*failed)(std::size_t, const WorkerFailure&));

}  // namespace ipbench::engine
