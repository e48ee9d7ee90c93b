#include "commands/commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "host/catalog.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "control/lti.hpp"
#include "engine/controller_runs.hpp"
#include "engine/work_pool.hpp"

namespace ipbench::commands {
using ipbench::host::controller_catalog;
using ipbench::host::load_experiment;
using ipbench::outputs::OutputFolder;
using ipbench::outputs::complex_json;
using ipbench::outputs::controller_metrics_json;
using ipbench::outputs::design_json;
using ipbench::outputs::matrix_json;
using ipbench::outputs::override_words;
using ipbench::outputs::plant_json;
using ipbench::outputs::provenance_json;
using ipbench::outputs::run_summary_line;
using ipbench::outputs::shell_line;
using ipbench::outputs::trace_csv;
using ipbench::outputs::yaml_text;
namespace fs = std::filesystem;

int command_list(const std::vector<std::string>& plugins, std::ostream& out) {
  for (const auto& f : controller_catalog(plugins)) out << f.name << "\n";
  return 0;
}

RunOutput run_scenario(const RunOptions& o, std::ostream& log, bool write) {
  // Every controller is configured (in its worker) before any run: a bad block fails before any run or file.
  const engine::Experiment ex = load_experiment(o.scenario_path, o.overrides, o.plugins, engine::ConfigureWhen::later);
  const sim::Scenario& s = ex.scenario();
  RunOutput result;
  // The output folder is checked, locked and staged before the runs (an unwritable one fails now, not after
  // them) and replaced as a unit: no trace folder of an earlier run survives beside this run's.
  std::optional<OutputFolder> out;
  if (write) {
    result.out_dir = o.out_dir.empty() ? (fs::path("results") / s.name).string() : o.out_dir;
    out.emplace(result.out_dir, "metrics.json");
  }
  std::vector<engine::ControllerOutcome> outcomes =
      engine::run_controllers(ex, {.jobs = o.jobs}, engine::isolation_for(s, o.isolation));

  nlohmann::json& metrics = result.metrics;
  metrics = {{"scenario", s.name},
             {"scenario_file", s.file},
             {"description", s.description},
             {"preset", s.preset},
             {"input_unit", s.input_unit},
             {"seed", s.seed},
             {"disturbance", s.disturbances.describe()},
             {"reference", s.reference.describe()},
             {"design_model", s.design_model},
             {"tuned_from", s.tuned_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.tuned_from)},
             {"plant", plant_json(s, ex.model())},
             {"controllers", nlohmann::json::object()}};
  // Wall time changes on every run, so it goes to timing.csv (gitignored) and metrics.json stays reproducible.
  result.timing_csv = "controller,step_cost_ns_median\n";
  result.trace_every = static_cast<std::size_t>(std::llround(s.trace_period_s / ex.model().timestep_s()));
  if (result.trace_every == 0) result.trace_every = 1;
  std::vector<YAML::Node> resolved_blocks;
  for (engine::ControllerOutcome& c : outcomes) {
    const sim::RunResult& r = c.run;
    metrics["controllers"][c.entry.name] = controller_metrics_json(r, c.entry.type);
    result.timing_csv += fmt::format("{},{}\n", c.entry.name, r.metrics.step_cost_ns);
    result.any_failed = result.any_failed || r.failure != sim::FailureReason::none;
    resolved_blocks.push_back(c.resolved_block);
    log << run_summary_line(c.entry.name, r, s.input_unit) << "\n";
    result.types.push_back(c.entry.type);
    result.runs.emplace_back(c.entry.name, std::move(c.run));
  }
  metrics["provenance"] = provenance_json();
  metrics["provenance"]["plugins"] = host::plugin_fingerprints(ex.catalog());
  std::vector<std::string> words{"ipbench", "run", o.scenario_path};
  const auto overrides = override_words(o.overrides, o.plugins);
  words.insert(words.end(), overrides.begin(), overrides.end());
  metrics["provenance"]["command"] = shell_line(words);
  result.resolved_scenario_yaml = "# Resolved from " + s.file + " by ipbench run: every default filled in.\n" +
                                  yaml_text(ex.resolved_with(resolved_blocks));
  if (out) {
    for (const auto& [name, run] : result.runs)
      out->write((fs::path(name) / "trace.csv").string(), trace_csv(run, result.trace_every));
    out->write("metrics.json", metrics.dump(2) + "\n");
    out->write("timing.csv", result.timing_csv);
    out->write("resolved_scenario.yaml", result.resolved_scenario_yaml);
    out->commit();
    log << "wrote " << result.out_dir << "/metrics.json\n";
  }
  return result;
}

int command_run(const RunOptions& o, std::ostream& log) { return run_scenario(o, log, true).any_failed ? 1 : 0; }

int command_linearize(const std::string& model_path, const sim::ScenarioOverrides& overrides, bool json, std::ostream& out) {
  YAML::Node root(YAML::NodeType::Map);
  root["plant"]["model"] = model_path.empty() ? std::string("builtin") : model_path;
  auto source = std::make_shared<ConfigSource>();
  source->file = model_path.empty() ? "<builtin model>" : model_path;
  sim::ScenarioOverrides o = overrides;
  o.require_controllers = false;
  const engine::Experiment ex = engine::Experiment::plant_only(sim::parse_scenario(root, source, o));
  const sim::Scenario& s = ex.scenario();
  const plant::CartPoleModel& model = ex.model();
  const control::CartPoleParameters p = model.parameters();
  const control::StateSpace analytic = control::analytic_cartpole(p);
  const control::StateSpace numeric = model.linearize();
  nlohmann::json j = {
      {"state_order", control::kStateNames},
      {"preset", s.preset},
      {"parameters",
       {{"cart_mass_kg", p.cart_mass_kg}, {"pole_mass_kg", p.pole_mass_kg}, {"pole_inertia_kgm2", p.pole_inertia_kgm2},
        {"pole_com_length_m", p.pole_com_length_m}, {"cart_damping_Nspm", p.cart_damping_Nspm},
        {"gravity_mps2", p.gravity_mps2}}},
      {"plant", plant_json(s, model)},
      {"analytic", {{"A", matrix_json(analytic.A)}, {"B", matrix_json(analytic.B)},
                    {"poles", complex_json(control::sorted_eigenvalues(analytic.A))}}},
      {"mujoco", {{"A", matrix_json(numeric.A)}, {"B", matrix_json(numeric.B)},
                  {"poles", complex_json(control::sorted_eigenvalues(numeric.A))}}}};
  // The analytic model is of a force on the cart: on a plant driven through its actuator's ctrl (the IP02's volts) it
  // leaves out the motor's gain, back-EMF and rotor, so it is not shown as this plant's.
  const bool force_driven = s.plant.input == "force";
  if (!force_driven) j["analytic"] = nullptr;
  if (json) {
    out << j.dump(2) << "\n";
  } else if (!force_driven) {
    Eigen::IOFormat fmt(6, 0, "  ", "\n", "  [", "]");
    out << "mujoco A:\n" << numeric.A.format(fmt) << "\nmujoco B [per " << s.input_unit << "]:\n"
        << numeric.B.transpose().format(fmt) << "\n(no analytic model: u is the actuator's ctrl, not a force)\n";
  } else {
    Eigen::IOFormat fmt(6, 0, "  ", "\n", "  [", "]");
    out << "analytic A:\n" << analytic.A.format(fmt) << "\nanalytic B:\n" << analytic.B.transpose().format(fmt)
        << "\nmujoco A:\n" << numeric.A.format(fmt) << "\nmujoco B:\n" << numeric.B.transpose().format(fmt) << "\n";
  }
  return 0;
}

nlohmann::json design_scenario(const RunOptions& o, const std::string& controller) {
  sim::ScenarioOverrides overrides = o.overrides;
  overrides.controllers = {controller};
  const engine::Experiment ex = load_experiment(o.scenario_path, overrides, o.plugins, engine::ConfigureWhen::later);
  const sim::ControllerEntry& entry = ex.scenario().controllers.at(0);
  // The design runs in a worker like every other call of controller code; its report crosses back as JSON.
  const std::vector<std::string> reports = engine::map_contained<std::string>(
      1, [&](std::size_t) { return design_json(ex, ex.configure(entry)).dump(); },
      engine::text_codec([](std::size_t, const engine::WorkerFailure& f) {
        return nlohmann::json{{"worker_failure", sim::failure_reason_name(f.reason)}, {"detail", f.detail}}.dump();
      }),
      {.jobs = 1}, engine::isolation_for(ex.scenario(), o.isolation));
  nlohmann::json j = nlohmann::json::parse(reports[0]);
  j["controller"] = entry.name;
  j["type"] = entry.type;
  return j;
}

int command_design(const RunOptions& o, const std::string& controller, bool json, std::ostream& out) {
  nlohmann::json j = design_scenario(o, controller);
  const std::string name = j["controller"], type = j["type"];
  if (j.contains("worker_failure")) {  // the controller, not the input, failed: exit code 1, as for a failed run
    std::cerr << "ipbench: design of " << name << " failed: " << j["worker_failure"].get<std::string>() << ": "
              << j["detail"].get<std::string>() << "\n";
    return 1;
  }
  j.erase("controller");
  j.erase("type");
  if (json) {
    out << j.dump(2) << "\n";
  } else {
    out << "controller " << name << " (" << type << ")\n";
    out << "  plant: upright hinge qpos = " << j["plant"]["upright_hinge_qpos_rad"].dump() << " rad, actuator "
        << j["plant"]["actuator"].dump() << ", u_max = " << j["plant"]["u_max"].dump() << " " << j["plant"]["input_unit"].get<std::string>() << "\n";
    for (const auto& [k, v] : j["gains"].items()) out << "  " << k << " = " << v.dump() << "\n";
    if (j.value("closed_loop_poles_plane", "s") == "z")  // a discrete controller: z-plane poles, stable in |z| < 1
      out << "  closed-loop poles (z, period " << j["state_space_time_base"]["period_s"].dump()
          << " s): " << j["closed_loop_poles"].dump() << "\n";
    else
      out << "  closed-loop poles: " << j["closed_loop_poles"].dump() << "\n";
    for (const auto& w : j["warnings"]) out << "  warning: " << w.get<std::string>() << "\n";
  }
  return 0;
}

}  // namespace ipbench::commands
