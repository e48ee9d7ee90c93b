// A full-state feedback plugin on the C++ SDK: u = -K (x - x_ref) from StepInput::true_state, K by pole placement.
// Built twice (tests/plugins/CMakeLists.txt): with IPBENCH_TEST_DECLARE=1 it declares that it reads the true state
// (ControllerCapabilities) and runs; with 0 it does not declare it, so ipbench never hands it the state and its
// run fails with a message naming the true state. Its design report is the static gain -K from the true state,
// continuous or (time_base: discrete) sampled at the control period.
#include <api/plugin.hpp>

#include <cmath>

#ifndef IPBENCH_TEST_DECLARE
#define IPBENCH_TEST_DECLARE 1
#endif

namespace {

// Compiles only if the SDK's get_string takes the allowed spellings as a braced list (it was ambiguous).
[[maybe_unused]] std::string braced_choices(ipbench::ConfigBlock& block) { return block.get_string("form", {"a", "b"}); }


const char* kDefaults = R"(
poles: [-2.0, -3.0, -4.0, -5.0]   # closed-loop poles of the continuous full-state design [1/s]
discrete_report: false            # report the gain as a discrete controller at the control period
compensates_delays: false         # what its design report declares (ABI 2.2)
segfault_above_theta_rad: .inf    # dies from SIGSEGV once abs(theta) exceeds this (tests/stress: a crash at one level)
)";

class TrueStateFeedback final : public ipbench::Controller {
 public:
#if IPBENCH_TEST_DECLARE
  static constexpr ipbench::ControllerCapabilities capabilities{/*reads_true_state=*/true};
#endif

  void configure(ipbench::ConfigBlock& block, const ipbench::ControllerContext& ctx) override {
    const Eigen::MatrixXd poles = block.get_matrix("poles", 1, 4);
    discrete_ = block.get_bool("discrete_report", false);
    compensates_ = block.get_bool("compensates_delays", false);
    segfault_above_ = block.get_double("segfault_above_theta_rad", ipbench::Range::positive().allowing_infinity());
    block.finish();
    // ABI 2.2: the chain between controller and plant, echoed as one row [in_min, in_max, computation, delays, resolutions].
    const int q = static_cast<int>(ctx.output_names.size());
    chain_ = Eigen::MatrixXd::Zero(1, 3 + 2 * q);
    chain_(0, 0) = ctx.input_delay_s;
    chain_(0, 1) = ctx.input_delay_max_s;
    chain_(0, 2) = ctx.computation_delay ? 1.0 : 0.0;
    for (int i = 0; i < q; ++i) {
      chain_(0, 3 + i) = ctx.measurement_delay_s[static_cast<std::size_t>(i)];
      chain_(0, 3 + q + i) = ctx.resolution[static_cast<std::size_t>(i)];
    }
    // What it was handed, echoed in the design report (the n-state context test reads it back).
    model_A_ = ctx.plant.A;
    output_matrix_ = ctx.output_matrix;
    state_names_ = ctx.state_names;
    period_s_ = ctx.control_period_s;
    if (ctx.plant.A.rows() != 4) return;  // no design: only the context is reported
    const Eigen::Matrix4d A = ctx.plant.A;
    const Eigen::Vector4d B = ctx.plant.B.col(0);
    Eigen::Matrix4d ctrb;
    ctrb << B, A * B, A * A * B, A * A * A * B;
    Eigen::Matrix4d pA = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 4; ++i) pA = pA * (A - poles(0, i) * Eigen::Matrix4d::Identity());
    K_ = Eigen::RowVector4d(0, 0, 0, 1) * ctrb.inverse() * pA;
  }
  void reset() override {}
  ipbench::StepStatus compute(const ipbench::StepInput& in, double& u) override {
    const double* s = in.true_state;  // read without a null check, as a careless full-state plugin would
    if (std::abs(s[2]) > segfault_above_) {
      volatile int* nowhere = nullptr;
      *nowhere = 1;  // a real segmentation fault, as a buggy plugin would have
    }
    u = -(K_(0) * (s[0] - in.x_ref_m) + K_(1) * s[1] + K_(2) * s[2] + K_(3) * s[3]);
    return std::isfinite(u) ? ipbench::StepStatus::ok : ipbench::StepStatus::failed;
  }
  ipbench::DesignReport design_report() const override {
    ipbench::DesignReport r;
    r.gains.emplace_back("K", Eigen::MatrixXd(K_));
    ipbench::StateSpace ss;  // no states: u = -K x
    ss.A = Eigen::MatrixXd::Zero(0, 0);
    ss.B = Eigen::MatrixXd::Zero(0, 4);
    ss.C = Eigen::MatrixXd::Zero(1, 0);
    ss.D = -Eigen::MatrixXd(K_);
    r.state_space = ss;
    if (discrete_) r.time_base = ipbench::TimeBase::sampled(period_s_);
    r.reads_true_state = IPBENCH_TEST_DECLARE != 0;
    r.gains.emplace_back("context_A", model_A_);
    r.gains.emplace_back("context_output_matrix", output_matrix_);
    r.gains.emplace_back("context_chain", chain_);
    r.compensates_delays = compensates_;
    std::string names;
    for (const auto& n : state_names_) names += (names.empty() ? "" : ", ") + n;
    r.details_yaml = "state_names: [" + names + "]\n";
    return r;
  }

 private:
  Eigen::RowVector4d K_ = Eigen::RowVector4d::Zero();
  double period_s_ = 0.01;
  bool discrete_ = false;
  bool compensates_ = false;
  double segfault_above_ = INFINITY;
  Eigen::MatrixXd model_A_, output_matrix_, chain_;
  std::vector<std::string> state_names_;
};

}  // namespace

#if IPBENCH_TEST_DECLARE
IPBENCH_DEFINE_PLUGIN(TrueStateFeedback, "true_state_declared", "full-state feedback, declared (test plugin)", kDefaults)
#else
IPBENCH_DEFINE_PLUGIN(TrueStateFeedback, "true_state_undeclared", "full-state feedback, undeclared (test plugin)",
                      kDefaults)
#endif
