#include "engine/controller_runs.hpp"

#include "api/config.hpp"

namespace ipbench::engine {

namespace {

// A resolved block crosses the process boundary as YAML text.
Codec<ConfigureOutcome> configure_codec() {
  return {[](const ConfigureOutcome& o) {
            YAML::Emitter e;
            e << o.resolved_block;
            return std::string(e.c_str());
          },
          [](const std::string& text) { return ConfigureOutcome{YAML::Load(text), std::nullopt}; },
          [](std::size_t, const WorkerFailure& f) { return ConfigureOutcome{YAML::Node(), f}; }};
}

}  // namespace

IsolationOptions isolation_for(const sim::Scenario& s, Isolation mode) {
  IsolationOptions iso;
  iso.mode = mode;
  iso.worker_memory_MiB = s.limits.worker_memory_MiB;
  iso.idle_deadline_s = s.limits.configure_deadline_s;
  return iso;
}

Codec<std::string> text_codec(std::string (*failed)(std::size_t, const WorkerFailure&)) {
  return {[](const std::string& s) { return s; }, [](const std::string& s) { return s; }, failed};
}

std::vector<ConfigureOutcome> configure_contained(const Experiment& ex, const std::vector<sim::ControllerEntry>& entries,
                                                  const WorkOptions& opts, const IsolationOptions& iso) {
  IsolationOptions named = iso;
  named.label = [&](std::size_t i) { return entries[i].name; };
  WorkOptions quiet = opts;
  quiet.progress = nullptr;
  return map_contained<ConfigureOutcome>(
      entries.size(), [&](std::size_t i) { return ConfigureOutcome{ex.configure(entries[i]).resolved_block, {}}; },
      configure_codec(), quiet, named);
}

std::vector<ControllerOutcome> run_controllers(const Experiment& ex, const WorkOptions& opts, const IsolationOptions& iso) {
  const std::vector<sim::ControllerEntry>& entries = ex.scenario().controllers;
  const std::vector<ConfigureOutcome> configured = configure_contained(ex, entries, opts, iso);
  std::vector<ControllerOutcome> out;
  std::vector<std::size_t> runnable;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    out.push_back({entries[i], configured[i].resolved_block, {}});
    if (configured[i].failure) out.back().run = failed_run(*configured[i].failure);
    else runnable.push_back(i);
  }
  IsolationOptions named = iso;
  named.label = [&](std::size_t k) { return entries[runnable[k]].name; };
  const std::vector<sim::RunResult> runs = map_contained<sim::RunResult>(
      runnable.size(),
      [&](std::size_t k) {
        ConfiguredController cc = ex.configure(entries[runnable[k]]);
        return ex.run(*cc.controller);
      },
      run_codec(), opts, named);
  for (std::size_t k = 0; k < runnable.size(); ++k) out[runnable[k]].run = runs[k];
  return out;
}

}  // namespace ipbench::engine
