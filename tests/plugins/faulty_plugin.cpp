// A test plugin on the C++ SDK that misbehaves on request, to check how each status and exception crosses the C
// boundary, and that exercises the config reads the example does not (int, bool, allowed strings, child blocks,
// where), run statistics and every part of the design report.
#include <api/plugin.hpp>

#include <new>
#include <stdexcept>

namespace {

const char* kDefaults = R"(
mode: none          # none | failed | exception | out_of_memory | non_std_exception | design_error | config_error
at_s: 0.5           # from when compute() misbehaves [s]
repeat: 1           # an integer, only echoed
verbose: false      # a bool, only echoed
extra:
  note: default note
)";

class Faulty final : public ipbench::Controller {
 public:
  void configure(ipbench::ConfigBlock& block, const ipbench::ControllerContext& ctx) override {
    mode_ = block.get_string("mode", {"none", "failed", "exception", "out_of_memory", "non_std_exception",
                                      "design_error", "config_error"});
    at_s_ = block.get_double("at_s", 0.5, ipbench::Range::non_negative().finite());
    block.get_int("repeat", ipbench::Range::closed(0, 10));
    block.get_bool("verbose", false);
    ipbench::ConfigBlock extra = block.child("extra");
    note_ = extra.get_string("note", std::string("fallback note"));
    extra.finish();
    block.finish();
    if (mode_ == "config_error") throw ipbench::ConfigError(block.where("mode") + ": deliberate config error");
    if (mode_ == "design_error") throw std::runtime_error("deliberate design failure");
    q_ = static_cast<int>(ctx.output_names.size());
  }
  void reset() override { steps_ = 0; }
  ipbench::StepStatus compute(const ipbench::StepInput& in, double& u) override {
    ++steps_;
    u = 0.0;
    if (in.t_s + 1e-9 < at_s_) return ipbench::StepStatus::ok;
    if (mode_ == "failed") return ipbench::StepStatus::failed;
    if (mode_ == "exception") throw std::runtime_error("deliberate exception from compute");
    if (mode_ == "out_of_memory") throw std::bad_alloc();
    if (mode_ == "non_std_exception") throw 42;
    return ipbench::StepStatus::ok;
  }
  ipbench::DesignReport design_report() const override {
    ipbench::DesignReport r;
    Eigen::MatrixXd K(1, 2);
    K << 0.1, 1.0 / 3.0;
    r.gains.emplace_back("K", K);
    r.gains.emplace_back("empty", Eigen::MatrixXd(0, 0));
    r.scalars.emplace_back("third", 1.0 / 3.0);
    r.scalars.emplace_back("unbounded", std::numeric_limits<double>::infinity());
    ipbench::StateSpace ss;  // a first-order lag on nothing plus a static gain: 1 state, q inputs, 1 output
    ss.A = Eigen::MatrixXd::Constant(1, 1, -100.0);
    ss.B = Eigen::MatrixXd::Zero(1, q_);
    ss.C = Eigen::MatrixXd::Zero(1, 1);
    ss.D = -K.leftCols(q_);
    r.state_space = ss;
    r.warnings.push_back("a \"quoted\" warning\nwith a newline and a tab\t and " + note_);
    r.details_yaml = "parameters:\n  mode: " + mode_ + "\n  at_s: 0.5\n";
    return r;
  }
  ipbench::RunStatistics run_statistics() const override { return {{"steps", static_cast<double>(steps_)}}; }

 private:
  std::string mode_, note_;
  double at_s_ = 0.5;
  int q_ = 2;
  long steps_ = 0;
};

}  // namespace

IPBENCH_DEFINE_PLUGIN(Faulty, "faulty", "misbehaves on request (test plugin)", kDefaults)
