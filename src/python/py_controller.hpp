#pragma once
// Python classes as ipbench controllers: a ControllerFactory whose controllers call a Python object's configure(),
// reset() and compute(). The GIL is taken for each call (the engine runs with it released); compute() copies the
// step into NumPy arrays made once per configure() and calls through the C API, so the C++ side of a step
// allocates nothing.
#include <pybind11/pybind11.h>

#include <string>

#include "api/controller.hpp"

namespace ipbench::python {

/// A factory that makes controllers from the Python class `cls` (instances of a subclass of ipbench.Controller);
/// `default_yaml` is its defaults block, `source` names where it came from in messages; reads_true_state is the
/// class's declaration (ControllerFactory::capabilities): only then does step.true_state hold the true state.
ControllerFactory python_factory(const std::string& name, pybind11::object cls, const std::string& default_yaml,
                                 const std::string& source, const std::string& description,
                                 bool reads_true_state = false);

/// Binds ipbench._ipbench.Block: the controller's YAML block during configure(), read through ConfigBlock so that
/// bad values and unknown keys get the file, line and key of every other controller's errors.
void bind_block(pybind11::module_& m);

/// Makes fork() of a worker safe with the interpreter in the process (the hooks os.fork() runs).
void install_fork_hooks();

}  // namespace ipbench::python
