// compute() through the Python adapter allocates nothing on the C++ side: the step's NumPy arrays are made once
// in configure() and refilled in place, the attribute names are interned, the call goes through the C API. An
// embedded interpreter runs a Python controller whose compute() does scalar arithmetic only (NumPy scalars and
// floats come from Python's small-object allocator, not malloc); every operator new and malloc while whole runs
// step is counted, with the GIL released as the engine runs.
#include <gtest/gtest.h>
#include <pybind11/embed.h>

#include <string>

#include "alloc_counter.hpp"
#include "host/catalog.hpp"
#include "python/py_controller.hpp"
#include "sim/simulation.hpp"

namespace py = pybind11;
using namespace ipbench;

namespace {

const char* kController = R"(
import ipbench

class StateFeedback(ipbench.Controller):
    """u = -K x on the true state, K from the block: arithmetic on floats only."""
    reads_true_state = True
    def configure(self, block, context):
        k = block.get_vector("K", 4)
        self.k0, self.k1, self.k2, self.k3 = (float(v) for v in k)
    def compute(self, step):
        s = step.true_state
        return -(self.k0 * (s[0] - step.x_ref_m) + self.k1 * s[1] + self.k2 * s[2] + self.k3 * s[3])
)";

}  // namespace

// The adapter's Block type, bound in this binary (the ipbench package's module binds its own copy).
PYBIND11_EMBEDDED_MODULE(ipbench_test_block, m) { python::bind_block(m); }

TEST(PythonNoAllocation, ClosedLoopStepWithAPythonControllerAllocatesNothing) {
  py::scoped_interpreter interpreter;
  py::module_::import("ipbench_test_block");
  py::dict scope;
  py::exec(kController, scope);
  // K of the built-in lqr on the ctms preset (ideal full state), so the loop stays up for the whole run.
  sim::ScenarioOverrides lqr;
  lqr.controllers = {"lqr"};
  lqr.preset = "ctms";
  const std::string scenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";
  const engine::Experiment design = host::load_experiment(scenario, lqr);
  const DesignReport report = design.controller(0).controller->design_report();
  const Eigen::MatrixXd K = report.gains.at(0).second;
  ASSERT_EQ(report.gains.at(0).first, "K");

  host::register_session_controller(
      python::python_factory("py_state_feedback", scope["StateFeedback"], "K: [0, 0, 0, 0]\n", "test", "test",
                             /*reads_true_state=*/true));
  sim::ScenarioOverrides o;
  o.controllers = {"py_state_feedback"};
  o.preset = "ctms";
  o.set = {"controllers.py_state_feedback.K=[" + std::to_string(K(0, 0)) + "," + std::to_string(K(0, 1)) + "," +
               std::to_string(K(0, 2)) + "," + std::to_string(K(0, 3)) + "]",
           "control.reference_preview_s=0.5"};  // the preview array is refilled too
  long allocations = -1;
  bool failed = true;
  std::size_t steps = 0;
  {
    const engine::Experiment ex = host::load_experiment(scenario, o);
    sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
    py::gil_scoped_release release;
    loop.reset();
    // One step outside the count: Python's first call of a function may build caches of its own.
    ASSERT_TRUE(loop.step());
    test::start_counting_allocations();
    while (loop.step()) {
    }
    allocations = test::stop_counting_allocations();
    failed = loop.failed();
    steps = loop.steps_done();
  }
  host::unregister_session_controller("py_state_feedback");
  EXPECT_FALSE(failed);
  EXPECT_GT(steps, 5000u);
  EXPECT_EQ(allocations, 0);
}
