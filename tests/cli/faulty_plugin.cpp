// A deliberately faulty controller plugin for the isolation tests: u = 0 until `after_s`, then the chosen fault.
// Each fault is what a third-party controller can do to a harness: crash, abort, hang, eat memory, throw, return
// NaN, flood stdout. The isolation tests run it beside lqr and check that only its own runs fail.
#include <api/plugin.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

const char* kDefaults = R"(
fault: none        # none, segfault, abort, hang_compute, hang_configure, crash_configure, hang_destructor, alloc,
                   # throw, nan, spam
after_s: 0.5       # the fault starts at this simulated time [s]
tunables:          # so that `ipbench tune` can be tried on it (tests/cli/test_tune.cpp)
  - {key: after_s, range: [0.1, 5.0], scale: log}
)";

class Faulty final : public ipbench::Controller {
 public:
  ~Faulty() override {
    if (fault_ == "hang_destructor")
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  void configure(ipbench::ConfigBlock& block, const ipbench::ControllerContext&) override {
    fault_ = block.get_string("fault", {"none", "segfault", "abort", "hang_compute", "hang_configure",
                                        "crash_configure", "hang_destructor", "alloc", "throw", "nan", "spam"});
    after_s_ = block.get_double("after_s", ipbench::Range::non_negative());
    block.finish();
    if (fault_ == "hang_configure")
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    if (fault_ == "crash_configure") std::raise(SIGSEGV);
  }
  void reset() override {}
  ipbench::StepStatus compute(const ipbench::StepInput& in, double& u) override {
    u = 0.0;
    if (fault_ == "spam") std::printf("faulty controller at t = %.3f s: %s\n", in.t_s, std::string(200, 'x').c_str());
    if (in.t_s < after_s_) return ipbench::StepStatus::ok;
    if (fault_ == "segfault") {
      volatile int* null = nullptr;
      *null = 1;
    } else if (fault_ == "abort") {
      std::abort();
    } else if (fault_ == "hang_compute") {
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    } else if (fault_ == "alloc") {
      // 16 MiB more on every call, without bound, touching every page so the memory is really used.
      char* p = new char[16 << 20];
      std::memset(p, 1, 16 << 20);
      hoard_.push_back(p);
    } else if (fault_ == "throw") {
      throw std::runtime_error("faulty controller gave up");
    } else if (fault_ == "nan") {
      u = std::nan("");
    }
    return ipbench::StepStatus::ok;
  }
  ipbench::DesignReport design_report() const override { return {}; }

 private:
  std::string fault_;
  double after_s_ = 0.5;
  std::vector<char*> hoard_;
};

}  // namespace

IPBENCH_DEFINE_PLUGIN(Faulty, "faulty", "a controller that misbehaves on purpose (isolation tests)", kDefaults)
