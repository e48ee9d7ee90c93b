#include "python/py_controller.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>

#include "engine/process_pool.hpp"

namespace py = pybind11;

namespace ipbench::python {

namespace {

// ---- YAML <-> Python -----------------------------------------------------------------------------------------

bool is_int(const std::string& s) {
  std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (i >= s.size()) return false;
  for (; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

// Plain scalars are typed as YAML 1.2's core schema types them; quoted ones stay text.
py::object yaml_to_python(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return py::none();
  if (n.IsSequence()) {
    py::list out;
    for (const auto& item : n) out.append(yaml_to_python(item));
    return std::move(out);
  }
  if (n.IsMap()) {
    py::dict out;
    for (const auto& kv : n) out[py::str(kv.first.Scalar())] = yaml_to_python(kv.second);
    return std::move(out);
  }
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return py::str(s);
  if (s == "true" || s == "True" || s == "TRUE") return py::bool_(true);
  if (s == "false" || s == "False" || s == "FALSE") return py::bool_(false);
  if (is_int(s)) {
    try {
      return py::int_(std::stoll(s));
    } catch (const std::exception&) {
    }
  }
  double d = 0.0;
  if (YAML::convert<double>::decode(n, d)) return py::float_(d);
  return py::str(s);
}

// ---- the block handed to configure() ---------------------------------------------------------------------------

// A ConfigBlock seen from Python. Valid only while the configure() that received it runs: `alive` is cleared
// after it, and a stored block then raises instead of reading freed memory.
struct Block {
  ConfigBlock* block = nullptr;
  std::shared_ptr<ConfigBlock> owned;  // children own their ConfigBlock
  std::shared_ptr<bool> alive;
  // Every child block read during this configure(): finished after it, so unknown nested keys are errors too.
  std::shared_ptr<std::vector<std::shared_ptr<ConfigBlock>>> children;

  Block child(const std::string& key) const {
    Block c{nullptr, std::make_shared<ConfigBlock>(get().child(key)), alive, children};
    c.block = c.owned.get();
    children->push_back(c.owned);
    return c;
  }

  ConfigBlock& get() const {
    if (!alive || !*alive) throw std::runtime_error("ipbench.Block used after configure() returned");
    return *block;
  }
};

Range range_of(std::optional<double> lo, std::optional<double> hi, bool lo_exclusive) {
  Range r;
  if (lo) r.min = *lo;
  if (hi) r.max = *hi;
  r.min_exclusive = lo_exclusive;
  return r;
}

// Every key the defaults declare, typed (mappings as nested dicts, read as child blocks); user keys the defaults
// lack stay unread, so finish() reports them as unknown with their file and line.
py::object to_python_dict(Block& b) {
  ConfigBlock& cb = b.get();
  py::dict out;
  for (const std::string& key : cb.default_keys()) {
    if (key == "type") continue;
    if (cb.raw(key).IsMap()) {
      Block child = b.child(key);
      out[py::str(key)] = to_python_dict(child);
    } else {
      out[py::str(key)] = yaml_to_python(cb.value(key));
    }
  }
  return std::move(out);
}

// ---- the controller -------------------------------------------------------------------------------------------

std::string python_error_text(py::error_already_set& e) {
  std::string type = "Exception";
  try {
    type = py::str(e.type().attr("__name__"));
  } catch (...) {
  }
  std::string text = type + ": " + std::string(py::str(e.value()));
  // Where in the user's code: the innermost frame of the traceback (file, line, function).
  try {
    py::object tb = e.trace();
    std::string where;
    while (tb && !tb.is_none()) {
      const py::object code = tb.attr("tb_frame").attr("f_code");
      where = std::string(py::str(code.attr("co_filename"))) + ":" + std::string(py::str(tb.attr("tb_lineno"))) +
              " in " + std::string(py::str(code.attr("co_name")));
      tb = tb.attr("tb_next");
    }
    if (!where.empty()) text += " (at " + where + ")";
  } catch (...) {
  }
  return text;
}

bool is_scenario_error(py::error_already_set& e) {
  try {
    const py::object cls = py::module_::import("ipbench.errors").attr("ScenarioError");
    return e.matches(cls);
  } catch (...) {
    return false;
  }
}

// A NumPy array over `count` doubles that the array itself owns (freed with the last Python reference, so a
// controller may keep step.y after the run); `data` is where the runner copies each step's values.
py::array owned_vector(std::size_t count, double*& data, bool writeable) {
  auto* buffer = new double[count == 0 ? 1 : count]();
  data = buffer;
  py::capsule owner(buffer, [](void* p) { delete[] static_cast<double*>(p); });
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(count)}, {static_cast<py::ssize_t>(sizeof(double))},
              buffer, owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array matrix_to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return std::move(a);
}

Eigen::MatrixXd numpy_to_matrix(const py::handle& h, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a) throw std::runtime_error(what + ": expected an array of numbers");
  if (a.ndim() > 2) throw std::runtime_error(what + ": expected at most 2 dimensions");
  const Eigen::Index rows = a.ndim() == 0 ? 1 : a.shape(0);
  const Eigen::Index cols = a.ndim() == 2 ? a.shape(1) : 1;
  Eigen::MatrixXd m(rows, cols);
  const double* p = a.data();
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = p[i * cols + j];
  return m;
}

class PyController final : public Controller {
 public:
  PyController(py::object instance, bool declared) : instance_(std::move(instance)), declared_(declared) {}
  ~PyController() override {
    py::gil_scoped_acquire gil;
    compute_ = py::object();
    step_ = py::object();
    instance_ = py::object();
  }
  PyController(const PyController&) = delete;
  PyController& operator=(const PyController&) = delete;

  void configure(ConfigBlock& block, const ControllerContext& context) override {
    py::gil_scoped_acquire gil;
    const py::module_ ipb = py::module_::import("ipbench._types");
    py::dict ctx;
    ctx["A"] = matrix_to_numpy(context.plant.A);
    ctx["B"] = matrix_to_numpy(context.plant.B);
    ctx["C"] = matrix_to_numpy(context.output_matrix);
    ctx["state_names"] = py::cast(context.state_names);
    ctx["output_names"] = py::cast(context.output_names);
    ctx["noise_std"] = py::array_t<double>(static_cast<py::ssize_t>(context.noise_std.size()), context.noise_std.data());
    ctx["control_period_s"] = context.control_period_s;
    ctx["u_max"] = context.u_max_N;
    ctx["input_unit"] = context.input_unit;
    ctx["preset"] = context.preset;
    ctx["design_model"] = context.design_model;
    ctx["reference_preview_s"] = context.reference_preview_s;
    ctx["x_ref_preview_samples"] = context.x_ref_preview_samples;
    ctx["input_delay_s"] = context.input_delay_s;
    ctx["input_delay_max_s"] = context.input_delay_max_s;
    ctx["computation_delay"] = context.computation_delay;
    ctx["measurement_delay_s"] =
        py::array_t<double>(static_cast<py::ssize_t>(context.measurement_delay_s.size()), context.measurement_delay_s.data());
    ctx["resolution"] = py::array_t<double>(static_cast<py::ssize_t>(context.resolution.size()), context.resolution.data());
    const py::object context_obj = ipb.attr("Context")(**ctx);

    num_outputs_ = static_cast<int>(context.output_names.size());
    preview_samples_ = context.x_ref_preview_samples;
    const auto alive = std::make_shared<bool>(true);
    Block b{&block, nullptr, alive, std::make_shared<std::vector<std::shared_ptr<ConfigBlock>>>()};
    try {
      instance_.attr("configure")(py::cast(b), context_obj);
    } catch (py::error_already_set& e) {
      *alive = false;
      if (is_scenario_error(e)) throw ConfigError(py::str(e.value()));
      // Not bad input in the YAML: the engine reports it as "FILE: controllers.NAME: design failed: ...".
      throw std::runtime_error("configure() raised " + python_error_text(e));
    }
    *alive = false;
    for (const auto& c : *b.children) c->finish();
    block.finish();
    // The configured choice: what configure() set as self.reads_true_state, else the class's declaration (the
    // engine refuses a yes from a class that did not declare it).
    reads_true_state_ = declared_;
    if (py::hasattr(instance_, "__dict__")) {
      const py::dict own = instance_.attr("__dict__");
      if (own.contains("reads_true_state")) reads_true_state_ = py::bool_(own["reads_true_state"]);
    }

    // The step handed to compute(): made once, its arrays refilled in place at every step.
    step_ = ipb.attr("Step")();
    step_.attr("y") = owned_vector(static_cast<std::size_t>(num_outputs_), y_, false);
    // Undeclared: an object whose every use raises an error naming the declaration (never the true state).
    const auto n = static_cast<std::size_t>(context.plant.A.rows());
    num_states_ = n;
    state_ = nullptr;
    step_.attr("true_state") = reads_true_state_ ? py::object(owned_vector(n, state_, false))
                                                 : ipb.attr("UndeclaredTrueState")();
    step_.attr("x_ref_preview_m") =
        preview_samples_ > 0 ? py::object(owned_vector(static_cast<std::size_t>(preview_samples_), preview_, false))
                             : py::object(py::none());
    step_.attr("t_s") = 0.0;
    step_.attr("x_ref_m") = 0.0;
    compute_ = instance_.attr("compute");
    name_t_ = py::str("t_s");
    name_x_ref_ = py::str("x_ref_m");
  }

  void reset() override {
    py::gil_scoped_acquire gil;
    try {
      instance_.attr("reset")();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("reset() raised " + python_error_text(e));
    }
  }

  // The hot path: no C++ allocation (the arrays exist, names are interned); Python's own objects (the two floats,
  // whatever compute() builds) are the interpreter's business. An exception becomes controller_exception.
  StepStatus compute(const StepInput& input, double& u_N) override {
    if (input.num_outputs != num_outputs_ || !compute_) return StepStatus::failed;
    const PyGILState_STATE gil = PyGILState_Ensure();
    std::memcpy(y_, input.y, sizeof(double) * static_cast<std::size_t>(num_outputs_));
    if (state_ && input.true_state) std::memcpy(state_, input.true_state, sizeof(double) * num_states_);
    if (preview_ && input.x_ref_preview_m)
      std::memcpy(preview_, input.x_ref_preview_m, sizeof(double) * static_cast<std::size_t>(preview_samples_));
    PyObject* t = PyFloat_FromDouble(input.t_s);
    PyObject* r = PyFloat_FromDouble(input.x_ref_m);
    const bool set_ok = t && r && PyObject_SetAttr(step_.ptr(), name_t_.ptr(), t) == 0 &&
                        PyObject_SetAttr(step_.ptr(), name_x_ref_.ptr(), r) == 0;
    Py_XDECREF(t);
    Py_XDECREF(r);
    PyObject* result = set_ok ? PyObject_CallOneArg(compute_.ptr(), step_.ptr()) : nullptr;
    double u = 0.0;
    bool ok = result != nullptr;
    if (ok) {
      u = PyFloat_AsDouble(result);
      ok = !(u == -1.0 && PyErr_Occurred());
    }
    Py_XDECREF(result);
    if (ok) {
      PyGILState_Release(gil);
      u_N = u;
      return StepStatus::ok;
    }
    // The failure path may allocate: the run ends here.
    std::string message = "compute() raised an exception";
    {
      py::error_already_set e;
      // The runner prefixes "compute() threw: ".
      message = (result ? "it returned something that is not a number: " : "Python ") + python_error_text(e);
    }
    PyGILState_Release(gil);
    throw std::runtime_error(message);
  }

  DesignReport design_report() const override {
    py::gil_scoped_acquire gil;
    DesignReport r;
    py::object report;
    try {
      if (!py::hasattr(instance_, "design_report")) return r;
      report = instance_.attr("design_report")();
    } catch (py::error_already_set& e) {
      throw std::runtime_error("design_report() raised " + python_error_text(e));
    }
    if (report.is_none()) return r;
    const py::dict d = py::reinterpret_borrow<py::dict>(report);
    if (d.contains("gains"))
      for (const auto& kv : py::reinterpret_borrow<py::dict>(d["gains"]))
        r.gains.emplace_back(py::str(kv.first), numpy_to_matrix(kv.second, "design_report gains"));
    if (d.contains("scalars"))
      for (const auto& kv : py::reinterpret_borrow<py::dict>(d["scalars"]))
        r.scalars.emplace_back(py::str(kv.first), kv.second.cast<double>());
    if (d.contains("state_space")) {
      const py::dict ss = py::reinterpret_borrow<py::dict>(d["state_space"]);
      control::StateSpace sys;
      sys.A = numpy_to_matrix(ss["A"], "state_space A");
      sys.B = numpy_to_matrix(ss["B"], "state_space B");
      sys.C = numpy_to_matrix(ss["C"], "state_space C");
      sys.D = numpy_to_matrix(ss["D"], "state_space D");
      r.state_space = sys;
    }
    if (d.contains("time_base")) {
      // "continuous" (the default), or {"type": "discrete", "period_s": T}.
      const py::object tb = d["time_base"];
      std::string type;
      double period_s = 0.0;
      if (py::isinstance<py::str>(tb)) {
        type = tb.cast<std::string>();
      } else if (py::isinstance<py::dict>(tb)) {
        const py::dict t = py::reinterpret_borrow<py::dict>(tb);
        type = t.contains("type") ? py::str(t["type"]).cast<std::string>() : "";
        if (t.contains("period_s")) period_s = t["period_s"].cast<double>();
      }
      if (type == "discrete") {
        if (!(period_s > 0.0) || !std::isfinite(period_s))
          throw ConfigError("design_report(): time_base: a discrete state_space needs period_s > 0 [s]");
        r.time_base = TimeBase::sampled(period_s);
      } else if (type != "continuous") {
        throw ConfigError("design_report(): time_base: expected \"continuous\" or {\"type\": \"discrete\", \"period_s\": T}");
      }
    }
    if (d.contains("reads_true_state")) r.reads_true_state = d["reads_true_state"].cast<bool>();
    if (d.contains("compensates_delays")) r.compensates_delays = d["compensates_delays"].cast<bool>();
    if (d.contains("warnings"))
      for (const auto& w : d["warnings"]) r.warnings.push_back(py::str(w));
    return r;
  }

  bool reads_true_state() const override { return reads_true_state_; }

  RunStatistics run_statistics() const override {
    py::gil_scoped_acquire gil;
    RunStatistics out;
    try {
      if (!py::hasattr(instance_, "run_statistics")) return out;
      const py::object s = instance_.attr("run_statistics")();
      if (s.is_none()) return out;
      for (const auto& kv : py::reinterpret_borrow<py::dict>(s))
        out.emplace_back(py::str(kv.first), kv.second.cast<double>());
    } catch (py::error_already_set& e) {
      throw std::runtime_error("run_statistics() raised " + python_error_text(e));
    }
    return out;
  }

 private:
  py::object instance_, compute_, step_;
  py::str name_t_, name_x_ref_;
  int num_outputs_ = 0;
  int preview_samples_ = 0;
  bool declared_ = false;           // the class declared reads_true_state (ControllerFactory::capabilities)
  bool reads_true_state_ = false;   // this configuration reads it
  std::size_t num_states_ = 0;
  double* y_ = nullptr;        // owned by step_.y's capsule
  double* state_ = nullptr;    // owned by step_.true_state's capsule
  double* preview_ = nullptr;  // owned by step_.x_ref_preview_m's capsule
};

PyGILState_STATE g_fork_gil;

}  // namespace

ControllerFactory python_factory(const std::string& name, py::object cls, const std::string& default_yaml,
                                 const std::string& source, const std::string& description, bool reads_true_state) {
  // The class lives as long as the factory (and every copy of it in a catalog).
  auto holder = std::shared_ptr<py::object>(new py::object(std::move(cls)), [](py::object* p) {
    if (Py_IsInitialized()) {
      py::gil_scoped_acquire gil;
      delete p;
    }
  });
  ControllerFactory f;
  f.name = name;
  f.description = description;
  f.default_yaml = default_yaml;
  f.default_source = source;
  f.capabilities.reads_true_state = reads_true_state;
  f.create = [holder, name, reads_true_state]() -> ControllerPtr {
    py::gil_scoped_acquire gil;
    py::object instance;
    try {
      instance = (*holder)();
    } catch (py::error_already_set& e) {
      throw ConfigError(name + ": creating the Python controller raised " + python_error_text(e));
    }
    return ControllerPtr(new PyController(std::move(instance), reads_true_state));
  };
  return f;
}

void bind_block(py::module_& m) {
  py::class_<Block>(m, "Block", "The controller's YAML block during configure(): typed reads with file:line:key errors")
      .def("has", [](Block& b, const std::string& k) { return b.get().has(k); }, "present in the user's YAML or the defaults")
      .def("user_has", [](Block& b, const std::string& k) { return b.get().user_has(k); }, "present in the user's YAML or --set")
      .def("get_float",
           [](Block& b, const std::string& k, std::optional<double> lo, std::optional<double> hi, bool lo_exclusive) {
             return b.get().get_double(k, range_of(lo, hi, lo_exclusive));
           },
           py::arg("key"), py::arg("min") = py::none(), py::arg("max") = py::none(), py::arg("min_exclusive") = false)
      .def("get_int",
           [](Block& b, const std::string& k, std::optional<double> lo, std::optional<double> hi) {
             return b.get().get_int(k, range_of(lo, hi, false));
           },
           py::arg("key"), py::arg("min") = py::none(), py::arg("max") = py::none())
      .def("get_bool", [](Block& b, const std::string& k, bool fallback) { return b.get().get_bool(k, fallback); },
           py::arg("key"), py::arg("default") = false)
      .def("get_str",
           [](Block& b, const std::string& k, const std::vector<std::string>& allowed) {
             return b.get().get_string(k, allowed);
           },
           py::arg("key"), py::arg("allowed") = std::vector<std::string>{})
      .def("get_matrix",
           [](Block& b, const std::string& k, int rows, int cols) { return matrix_to_numpy(b.get().get_matrix(k, rows, cols)); },
           py::arg("key"), py::arg("rows"), py::arg("cols"),
           "a rows x cols array: nested lists, a flat list for a vector, a scalar for 1x1 or {diag: [...]}")
      .def("get_vector",
           [](Block& b, const std::string& k, int n) {
             const Eigen::MatrixXd v = b.get().get_matrix(k, n, 1);
             return py::array_t<double>(static_cast<py::ssize_t>(n), v.data());
           },
           py::arg("key"), py::arg("n"))
      .def("value", [](Block& b, const std::string& k) { return yaml_to_python(b.get().value(k)); }, py::arg("key"),
           "the value as YAML types it (lists, dicts, numbers, text); None when absent")
      .def("child", [](Block& b, const std::string& k) { return b.child(k); }, py::arg("key"), "a sub-block (a mapping)")
      .def("to_dict", [](Block& b) { return to_python_dict(b); },
           "every key the defaults declare, typed; user keys they lack are reported as unknown after configure()")
      .def("where", [](Block& b, const std::string& k) { return b.get().where(k); }, py::arg("key"),
           "'FILE:LINE: controllers.NAME.KEY' for messages")
      .def("fail", [](Block& b, const std::string& k, const std::string& expected) { b.get().fail(k, expected); },
           py::arg("key"), py::arg("expected"), "raises ipbench.ScenarioError 'WHERE: expected EXPECTED, got VALUE'")
      .def_property_readonly("path", [](Block& b) { return b.get().path(); });
}

void install_fork_hooks() {
  engine::ForkHooks hooks;
  hooks.before = [] {
    g_fork_gil = PyGILState_Ensure();
    PyOS_BeforeFork();
  };
  hooks.after_in_parent = [] {
    PyOS_AfterFork_Parent();
    PyGILState_Release(g_fork_gil);
  };
  hooks.after_in_child = [] {
    PyOS_AfterFork_Child();
    PyGILState_Release(g_fork_gil);
  };
  engine::set_fork_hooks(hooks);
}

}  // namespace ipbench::python
