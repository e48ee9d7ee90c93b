#pragma once
// A prepared experiment: the resolved scenario, its plant model, the design context and the scenario's
// controllers configured, all owned by one object. Every command (run, design, render, table4), the tools, the
// benchmarks and the tests build runs through it, so the load -> plant -> context -> configure sequence is
// written once, here. The engine knows controllers only through the catalog it is handed: it never includes
// the list of built-ins (src/app does).
#include <memory>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "plant/cartpole_plant.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace ipbench::engine {

/// The controller types an experiment may use (built-ins and plugins, in listing order).
using Catalog = std::vector<ControllerFactory>;

/// A configured controller with the resolved YAML block (user keys over the type's defaults) it was built from.
struct ConfiguredController {
  sim::ControllerEntry entry;
  ControllerPtr controller;
  YAML::Node resolved_block;
};

/// A controller's default YAML with its `by_preset: {PRESET: {...}}` section merged in for this preset.
YAML::Node controller_defaults(const ControllerFactory& factory, const std::string& preset);

/// The user's block over the defaults, mappings merged key by key (what a ConfigBlock reads, as one node).
YAML::Node merged_block(const YAML::Node& defaults, const YAML::Node& user);

/// The design model as the controller sees it: outputs are the measured ones, or the full state when the
/// controller reads the true state; D = 0. Pair it with the report's state_space for closed-loop analysis.
control::StateSpace plant_seen_by(const ControllerContext& context, const DesignReport& report);

/// The closed loop of a linear design (report.state_space) with the plant it sees, in the report's time base: a
/// continuous controller closes the continuous plant (poles s, stable when every Re s < 0); a discrete one the
/// plant discretized by a zero-order hold at its period (poles z, stable when every |z| < 1).
struct LoopPoles {
  TimeBase time_base;
  Eigen::VectorXcd poles;               ///< s (continuous) or z (discrete), sorted
  Eigen::VectorXcd continuous_poles;    ///< s, or ln(z) / period for a discrete loop (its continuous equivalents)
  bool stable = false;
  double stability_measure = 0.0;       ///< max Re s (stable < 0) or max |z| (stable < 1)
};
/// Throws ConfigError when the report has no state_space or a discrete one without a positive period.
LoopPoles closed_loop_poles(const ControllerContext& context, const DesignReport& report);

/// When an experiment configures the scenario's controllers: in its constructor, or later, one by one, by the
/// caller (in isolated worker processes, say, so that a controller that crashes in configure() cannot take the
/// caller with it).
enum class ConfigureWhen { now, later };

/// A scenario made ready to run. Movable, not copyable; the model and context stay at fixed addresses, so
/// references handed out live as long as the experiment.
class Experiment {
 public:
  /// Loads the scenario's plant, builds the design context and configures every controller the scenario lists
  /// (all before anything runs, so a bad block fails before any run or file; with ConfigureWhen::later none is,
  /// and configure(entry) does it on demand). Throws ConfigError.
  Experiment(sim::Scenario scenario, Catalog catalog, ConfigureWhen when = ConfigureWhen::now);
  /// The scenario's plant and design context only: its controller list is dropped and none is configured
  /// (for commands and items that bring their own controllers, or none).
  static Experiment plant_only(sim::Scenario scenario);

  const sim::Scenario& scenario() const { return *scenario_; }
  const plant::CartPoleModel& model() const { return *model_; }
  const ControllerContext& context() const { return *context_; }
  const Catalog& catalog() const { return catalog_; }

  /// The configured controllers, in the scenario's order.
  std::size_t size() const { return controllers_.size(); }
  ConfiguredController& controller(std::size_t i) { return controllers_.at(i); }
  const ConfiguredController& controller(std::size_t i) const { return controllers_.at(i); }
  /// The resolved scenario with every controller's resolved block and type added (what runs write beside results).
  YAML::Node resolved_with_controllers() const;
  /// The same with the resolved blocks of the scenario's entries given, in the scenario's order (null: left out).
  YAML::Node resolved_with(const std::vector<YAML::Node>& resolved_blocks) const;

  /// A new, independently configured instance of a controller type or scenario entry against this experiment's
  /// scenario and design context (for work run in parallel: one instance per run).
  ConfiguredController configure(const sim::ControllerEntry& entry) const;
  ConfiguredController configure(const std::string& type) const { return configure({type, type, YAML::Node()}); }

  /// Runs controller i of the scenario once from t = 0 (closed loop on this experiment's plant and scenario).
  sim::RunResult run(std::size_t i) { return run(*controllers_.at(i).controller); }
  /// Runs any controller on this experiment's plant and scenario.
  sim::RunResult run(Controller& controller) const { return run(controller, *scenario_, *model_); }
  /// Runs a controller on a variant of the scenario and, optionally, another plant model (Monte Carlo);
  /// the controller was designed on this experiment's context.
  static sim::RunResult run(Controller& controller, const sim::Scenario& scenario, const plant::CartPoleModel& model);

 private:
  std::unique_ptr<sim::Scenario> scenario_;
  std::unique_ptr<plant::CartPoleModel> model_;
  std::unique_ptr<ControllerContext> context_;
  Catalog catalog_;
  std::vector<ConfiguredController> controllers_;
};

/// A configured controller's design_report(), published as a watched call (control.configure_deadline_s) for a
/// supervising process: plugin code, so it may hang like configure(). When the scenario delays u or a measurement
/// and the report does not declare compensates_delays, a warning uncompensated_delays(scenario) is appended.
DesignReport watched_design_report(const Controller& controller, const sim::Scenario& scenario);
/// "designed without compensating the 20 ms input delay (docs/plants.md)": the delays of the scenario's chain
/// between controller and plant, in one line; "" when nothing is delayed (quantization is not a delay).
std::string uncompensated_delays(const sim::Scenario& scenario);

/// The uncontrolled plant (u = 0): a controller with no design, for open-loop runs and tests.
class ZeroController final : public Controller {
 public:
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override {}
  StepStatus compute(const StepInput&, double& u_N) override {
    u_N = 0.0;
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }
};

}  // namespace ipbench::engine
