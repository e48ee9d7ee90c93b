// What a Python controller costs per control period, seen from the C++ loop: Controller::compute() on the Python
// adapter (GIL taken per call, step arrays refilled, the call through the C API) against C++ controllers doing the
// same work, with the GIL released as the engine runs. Two pairs: a 4-gain state feedback written in Python and in
// C++ (the adapter's own cost), and the NumPy LQR of examples/python against the built-in lqr (what a realistic
// NumPy controller costs). Prints, from the medians of this run, the Python minus C++ cost per call (target for the
// adapter: under 2 us).
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include <cstdio>
#include <map>

#include "host/catalog.hpp"
#include "python/py_controller.hpp"

namespace py = pybind11;
using namespace ipbench;

PYBIND11_EMBEDDED_MODULE(ipbench_bench_block, m) { python::bind_block(m); }

namespace {

const char* kPython = R"(
import ipbench

class StateFeedback(ipbench.Controller):
    def configure(self, block, context):
        self.k0, self.k1, self.k2, self.k3 = (float(v) for v in block.get_vector("K", 4))
    def compute(self, step):
        s = step.true_state
        return -(self.k0 * (s[0] - step.x_ref_m) + self.k1 * s[1] + self.k2 * s[2] + self.k3 * s[3])
)";

// The C++ twin of StateFeedback.
class CppStateFeedback final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext&) override {
    K_ = block.get_matrix("K", 4, 1);
    block.finish();
  }
  void reset() override {}
  StepStatus compute(const StepInput& in, double& u_N) override {
    const double* s = in.true_state;
    u_N = -(K_(0) * (s[0] - in.x_ref_m) + K_(1) * s[1] + K_(2) * s[2] + K_(3) * s[3]);
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }

 private:
  Eigen::Vector4d K_;
};

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

void BM_Compute(benchmark::State& state, const std::string& controller) {
  sim::ScenarioOverrides o;
  o.preset = "ctms";
  o.controllers = {controller};
  if (controller == "py_state_feedback" || controller == "cpp_state_feedback")
    o.set = {"controllers." + controller + ".K=[-1.0, -2.0, 30.0, 5.0]"};
  const engine::Experiment ex = host::load_experiment(kScenario, o);
  Controller& c = *ex.controller(0).controller;
  const double y[2] = {0.01, 0.002}, s[4] = {0.01, 0.0, 0.002, 0.0};
  StepInput in;
  in.y = y;
  in.num_outputs = 2;
  in.true_state = s;
  double u = 0.0;
  py::gil_scoped_release release;
  c.reset();
  for (auto _ : state) {
    in.t_s += 0.01;
    if (c.compute(in, u) != StepStatus::ok) state.SkipWithError("compute failed");
    benchmark::DoNotOptimize(u);
  }
}

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.aggregate_name == "median") median_ns[r.run_name.function_name] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> median_ns;
};

}  // namespace

int main(int argc, char** argv) {
  py::scoped_interpreter interpreter;
  py::module_::import("ipbench_bench_block");
  py::module_::import("sys").attr("path").attr("insert")(0, std::string(IPBENCH_SOURCE_DIR) + "/examples/python");
  py::dict scope;
  py::exec(kPython, scope);
  host::register_session_controller(
      python::python_factory("py_state_feedback", scope["StateFeedback"], "K: [0, 0, 0, 0]\n", "bench", "bench"));
  ControllerFactory cpp{"cpp_state_feedback", "bench", "K: [0, 0, 0, 0]\n", "bench",
                        [] { return ControllerPtr(new CppStateFeedback()); }};
  host::register_session_controller(cpp);
  const py::module_ lqr_numpy = py::module_::import("lqr_numpy");
  host::register_session_controller(python::python_factory("numpy_lqr", lqr_numpy.attr("NumpyLqr"),
                                                          py::str(py::module_::import("pathlib").attr("Path")(
                                                                      lqr_numpy.attr("DEFAULTS")).attr("read_text")()),
                                                          "examples/python/lqr_numpy.yaml", "bench"));
  const std::vector<std::pair<std::string, std::string>> pairs = {{"py_state_feedback", "cpp_state_feedback"},
                                                                  {"numpy_lqr", "lqr"}};
  for (const auto& [python, cpp_name] : pairs)
    for (const std::string& c : {python, cpp_name})
      benchmark::RegisterBenchmark(("BM_Compute/" + c).c_str(), BM_Compute, c)
          ->Unit(benchmark::kNanosecond)
          ->Repetitions(9)
          ->ReportAggregatesOnly(true);
  benchmark::Initialize(&argc, argv);
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const auto& [python, cpp_name] : pairs) {
    const double p = reporter.median_ns["BM_Compute/" + python], c = reporter.median_ns["BM_Compute/" + cpp_name];
    if (p > 0 && c > 0)
      std::printf("%s - %s: %.3f us per compute() call (medians %.0f ns and %.0f ns, ratio %.1f)\n", python.c_str(),
                  cpp_name.c_str(), (p - c) / 1000.0, p, c, p / c);
  }
  benchmark::Shutdown();
  // The registered Python classes must go before the interpreter.
  for (const char* n : {"py_state_feedback", "cpp_state_feedback", "numpy_lqr"}) host::unregister_session_controller(n);
  return 0;
}
