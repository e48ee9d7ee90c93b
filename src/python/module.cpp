// ipbench._ipbench: the C++ engine for Python. Each function mirrors a command of the ipbench program and calls the
// same code (src/app, report, render, tune) with the GIL released; the Python package (src/python/ipbench) turns
// what comes back into dicts and NumPy arrays and C++ errors into ipbench.ScenarioError / ipbench.RunError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>

#include "host/catalog.hpp"
#include "commands/commands.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "control/riccati.hpp"
#include "plant/cartpole_plant.hpp"
#include "python/py_controller.hpp"
#include "commands/render.hpp"
#include "commands/report.hpp"
#include "commands/merge.hpp"
#include "commands/table4.hpp"
#include "commands/tuned_inputs.hpp"
#include "study/study.hpp"
#include "commands/stress.hpp"
#include "commands/sweep.hpp"
#include "commands/tuned_inputs.hpp"
#include "commands/tune.hpp"

namespace py = pybind11;
using namespace ipbench;

namespace {

struct Common {
  std::optional<std::string> preset;
  std::vector<std::string> sets;
  std::vector<std::string> controllers;
  std::vector<std::string> plugins;
  std::string tuned;
  std::string isolation = "process";
};

engine::Isolation isolation_of(const std::string& name) {
  if (name == "process") return engine::Isolation::process;
  if (name == "none") return engine::Isolation::none;
  throw ConfigError("isolation: expected 'process' or 'none', got '" + name + "'");
}

sim::ScenarioOverrides overrides_of(const Common& c) {
  sim::ScenarioOverrides o;
  o.set = c.sets;
  o.preset = c.preset;
  o.controllers = c.controllers;
  if (!c.tuned.empty()) o.tuned = std::make_shared<const sim::TunedBlocks>(commands::load_tuned_blocks(c.tuned));
  return o;
}

// The trace of one run as a rows x columns array (every physics step).
py::array trace_array(const sim::RunResult& r) {
  const auto cols = static_cast<py::ssize_t>(r.columns.size());
  py::array_t<double> a({static_cast<py::ssize_t>(r.rows), cols});
  if (!r.data.empty()) std::memcpy(a.mutable_data(), r.data.data(), sizeof(double) * r.rows * r.columns.size());
  return a;
}

// A command's exit code and its log, for the Python side to read.
py::tuple code_and_log(int code, const std::string& log) { return py::make_tuple(code, log); }

// Runs command(log) with the GIL released (a Python thread goes on meanwhile) and returns (exit code, log text).
template <class Command>
py::tuple released_command(Command command) {
  std::ostringstream log;
  int code = 0;
  {
    py::gil_scoped_release release;
    code = command(log);
  }
  return code_and_log(code, log.str());
}

// Raises the Python class ipbench.errors.NAME(message, file, line, key).
void raise_python(const char* name, const std::string& message, const std::string& file = "", int line = 0,
                  const std::string& key = "") {
  const py::object cls = py::module_::import("ipbench.errors").attr(name);
  const py::object err = cls(message, file, line, key);
  PyErr_SetObject(cls.ptr(), err.ptr());
}

}  // namespace

PYBIND11_MODULE(_ipbench, m) {
  m.doc() = "ipbench's C++ engine (use the ipbench package, not this module)";
  python::install_fork_hooks();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IoError& e) {
      raise_python("RunError", e.what());
    } catch (const ConfigError& e) {
      raise_python("ScenarioError", e.what(), e.file(), e.line(), e.key());
    } catch (const plant::PlantError& e) {
      raise_python("ScenarioError", e.what());
    } catch (const control::DesignError& e) {
      raise_python("ScenarioError", std::string("design failed: ") + e.what());
    }
  });
  python::bind_block(m);

  m.def("version", [] { return outputs::version_line(); });

  m.def(
      "run",
      [](const std::string& scenario, const Common& c, const std::string& out, int jobs) {
        commands::RunOptions o;
        o.scenario_path = scenario;
        o.plugins = c.plugins;
        o.jobs = jobs;
        o.out_dir = out;
        std::ostringstream log;
        commands::RunOutput r;
        {
          o.overrides = overrides_of(c);
          o.isolation = isolation_of(c.isolation);
          py::gil_scoped_release release;
          r = commands::run_scenario(o, log, !out.empty());
        }
        py::list runs;
        for (std::size_t i = 0; i < r.runs.size(); ++i) {
          const sim::RunResult& run = r.runs[i].second;
          runs.append(py::make_tuple(r.runs[i].first, r.types[i], py::cast(run.columns), trace_array(run)));
        }
        py::dict d;
        d["metrics_json"] = r.metrics.dump(2);
        d["runs"] = runs;
        d["trace_every"] = r.trace_every;
        d["resolved_scenario"] = r.resolved_scenario_yaml;
        d["timing_csv"] = r.timing_csv;
        d["out_dir"] = r.out_dir;
        d["log"] = log.str();
        return d;
      },
      py::arg("scenario"), py::arg("common"), py::arg("out"), py::arg("jobs"));

  py::class_<Common>(m, "Common")
      .def(py::init<>())
      .def_readwrite("preset", &Common::preset)
      .def_readwrite("sets", &Common::sets)
      .def_readwrite("controllers", &Common::controllers)
      .def_readwrite("plugins", &Common::plugins)
      .def_readwrite("tuned", &Common::tuned)
      .def_readwrite("isolation", &Common::isolation);

  m.def("design", [](const std::string& scenario, const std::string& controller, const Common& c) {
    commands::RunOptions o;
    o.scenario_path = scenario;
    o.plugins = c.plugins;
    o.overrides = overrides_of(c);
    o.isolation = isolation_of(c.isolation);
    std::string text;
    {
      py::gil_scoped_release release;
      text = commands::design_scenario(o, controller).dump();
    }
    return text;
  });

  m.def("linearize", [](const std::string& model, const Common& c) {
    std::ostringstream out;
    const sim::ScenarioOverrides o = overrides_of(c);
    {
      py::gil_scoped_release release;
      commands::command_linearize(model, o, true, out);
    }
    return out.str();
  });

  m.def("controllers", [](const std::vector<std::string>& plugins) {
    py::list out;
    for (const auto& f : host::controller_catalog(plugins)) {
      py::dict d;
      d["name"] = f.name;
      d["description"] = f.description;
      d["source"] = f.default_source;
      d["default_yaml"] = f.default_yaml;
      d["reads_true_state"] = f.capabilities.reads_true_state;
      out.append(d);
    }
    return out;
  });

  m.def("register", [](const std::string& name, py::object cls, const std::string& default_yaml, const std::string& source,
                       const std::string& description, bool reads_true_state) {
    host::register_session_controller(
        python::python_factory(name, std::move(cls), default_yaml, source, description, reads_true_state));
  }, py::arg("name"), py::arg("cls"), py::arg("default_yaml"), py::arg("source"), py::arg("description"),
     py::arg("reads_true_state") = false);
  m.def("unregister", [](const std::string& name) { return host::unregister_session_controller(name); });

  m.def("table4", [](const commands::Table4Options& options) {
    return released_command([&](std::ostream& log) { return commands::command_table4(options, log); });
  });
  m.def("merge", [](const std::vector<std::string>& dirs, const std::string& out, const std::string& spec,
                    const std::string& sweep_file, const std::vector<std::string>& sets,
                    const std::vector<std::string>& plugins, const std::string& isolation) {
    commands::MergeOptions o;
    o.dirs = dirs;
    o.out_dir = out;
    o.spec_path = spec;
    o.sweep_path = sweep_file;
    o.sets = sets;
    o.plugins = plugins;
    o.isolation = isolation_of(isolation);
    return released_command([&](std::ostream& log) { return commands::command_merge(o, log); });
  });
  py::class_<commands::Table4Options>(m, "Table4Options")
      .def(py::init<>())
      .def_readwrite("spec_path", &commands::Table4Options::spec_path)
      .def_readwrite("presets", &commands::Table4Options::presets)
      .def_readwrite("out_dir", &commands::Table4Options::out_dir)
      .def_readwrite("jobs", &commands::Table4Options::jobs)
      .def_readwrite("shard_index", &commands::Table4Options::shard_index)
      .def_readwrite("shard_count", &commands::Table4Options::shard_count)
      .def_readwrite("plugins", &commands::Table4Options::plugins)
      .def_readwrite("figures", &commands::Table4Options::figures)
      .def_readwrite("sets", &commands::Table4Options::sets)
      .def_readwrite("controllers", &commands::Table4Options::controllers)
      .def_readwrite("resume", &commands::Table4Options::resume)
      .def_readwrite("tuned_dir", &commands::Table4Options::tuned_dir)
      .def_readwrite("tuning_tables_dir", &commands::Table4Options::tuning_tables_dir)
      .def_readwrite("stress_dir", &commands::Table4Options::stress_dir)
      .def_property(
          "isolation", [](const commands::Table4Options& o) { return std::string(engine::isolation_name(o.isolation)); },
          [](commands::Table4Options& o, const std::string& v) { o.isolation = isolation_of(v); });

  m.def("render", [](const std::string& scenario, const Common& c, const std::string& out, const std::string& gif, int fps,
                     const std::string& size, const std::string& layout) {
    render::RenderOptions o;
    o.scenario_path = scenario;
    o.overrides = overrides_of(c);
    o.plugins = c.plugins;
    o.out = out;
    o.gif = gif;
    if (fps > 0) o.video.fps = fps;
    if (!size.empty()) o.video.size = size;
    if (!layout.empty()) o.video.layout = layout;
    o.isolation = isolation_of(c.isolation);
    return released_command([&](std::ostream& log) { return commands::command_render(o, log); });
  });

  m.def("report", [](const std::string& results, const std::string& out) {
    site::ReportOptions o;
    o.results_dir = results;
    o.out_dir = out;
    return released_command([&](std::ostream& log) { return commands::command_report(o, log); });
  });

  m.def("sweep", [](const std::string& sweep_file, const std::string& out, int jobs, int shard_index, int shard_count,
                    bool resume, const std::vector<std::string>& plugins, const std::string& isolation, bool figures) {
    sweep::SweepOptions o;
    o.sweep_path = sweep_file;
    o.out_dir = out;
    o.jobs = jobs;
    o.shard_index = shard_index;
    o.shard_count = shard_count;
    o.resume = resume;
    o.plugins = plugins;
    o.isolation = isolation_of(isolation);
    o.figures = figures;
    return released_command([&](std::ostream& log) {
      return commands::command_sweep(o, log);
    });
  });

  m.def("stress", [](const std::string& scenario, const Common& c, const std::string& spec, int seeds, const std::string& out,
                     int jobs, int shard_index, int shard_count, bool resume, bool figures) {
    stress::StressOptions o;
    o.scenario_path = scenario;
    o.spec_path = spec;
    o.preset = c.preset;
    o.controllers = c.controllers;
    o.sets = c.sets;
    o.plugins = c.plugins;
    o.isolation = isolation_of(c.isolation);
    if (!c.tuned.empty()) {
      o.tuned_dir = commands::tuned_dir_for(c.tuned, c.preset.value_or(""));
      o.tuned = std::make_shared<const sim::TunedBlocks>(commands::load_tuned_blocks(o.tuned_dir));
    }
    o.seeds = seeds;
    o.out_dir = out;
    o.jobs = jobs;
    o.shard_index = shard_index;
    o.shard_count = shard_count;
    o.resume = resume;
    o.figures = figures;
    return released_command([&](std::ostream& log) { return commands::command_stress(o, log); });
  });

  m.def("tune", [](const std::string& scenario, const Common& c, const std::string& out, int budget, long long seed,
                   bool front, int jobs) {
    tune::TuneOptions o;
    o.scenario_path = scenario;
    o.overrides = overrides_of(c);
    o.plugins = c.plugins;
    o.out_dir = out;
    o.jobs = jobs;
    o.isolation = isolation_of(c.isolation);
    if (budget > 0) o.spec.budget_episodes = budget;
    if (seed >= 0) o.spec.seed = static_cast<std::uint64_t>(seed);
    if (front) o.spec.front = true;
    return released_command([&](std::ostream& log) { return commands::command_tune(o, log); });
  });
}
