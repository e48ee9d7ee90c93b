// Example plugin: state feedback by pole placement (Ackermann's formula on the design model) with filtered
// derivatives of the measured x and theta standing in for the velocities. Needs only the header-only plugin SDK.
#include <api/plugin.hpp>

#include <cmath>
#include <complex>

namespace {

const char* kDefaults = R"(
poles: [-2.0, -3.0, -4.0, -5.0]   # desired closed-loop poles [1/s] (real)
derivative_filter_s: 0.02         # time constant of the first-order derivative filter [s]
tunables:                         # what `ipbench tune` may change (docs/tuning.md)
  - {key: poles.0, range: [-60.0, -0.5], scale: log}
  - {key: poles.1, range: [-60.0, -0.5], scale: log}
  - {key: poles.2, range: [-60.0, -0.5], scale: log}
  - {key: poles.3, range: [-60.0, -0.5], scale: log}
  - {key: derivative_filter_s, range: [0.002, 0.5], scale: log}
)";

class PolePlacement final : public ipbench::Controller {
 public:
  void configure(ipbench::ConfigBlock& block, const ipbench::ControllerContext& ctx) override {
    if (ctx.plant.A.rows() != 4)  // written for the 4-state cart-pole (x, x_dot, theta, theta_dot)
      throw std::runtime_error("pole_placement needs the 4-state cart-pole design model, this one has " +
                               std::to_string(ctx.plant.A.rows()) + " states");
    const Eigen::MatrixXd poles = block.get_matrix("poles", 1, 4);
    tau_s_ = block.get_double("derivative_filter_s", ipbench::Range::positive());
    block.finish();
    x_index_ = theta_index_ = -1;
    for (size_t i = 0; i < ctx.output_names.size(); ++i) {
      if (ctx.output_names[i] == "x") x_index_ = static_cast<int>(i);
      if (ctx.output_names[i] == "theta") theta_index_ = static_cast<int>(i);
    }
    if (x_index_ < 0 || theta_index_ < 0)
      throw ipbench::ConfigError("pole_placement needs sensors.outputs to contain x and theta");
    const Eigen::Matrix4d A = ctx.plant.A;
    const Eigen::Vector4d B = ctx.plant.B.col(0);
    // Ackermann: K = [0 0 0 1] C^{-1} p(A), p the desired characteristic polynomial.
    Eigen::Matrix4d ctrb;
    ctrb << B, A * B, A * A * B, A * A * A * B;
    Eigen::Matrix4d pA = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 4; ++i) pA = pA * (A - poles(0, i) * Eigen::Matrix4d::Identity());
    K_ = Eigen::RowVector4d(0, 0, 0, 1) * ctrb.inverse() * pA;
    dt_s_ = ctx.control_period_s;
    reset();
  }
  void reset() override {
    first_ = true;
    x_prev_ = th_prev_ = xd_ = thd_ = 0.0;
  }
  ipbench::StepStatus compute(const ipbench::StepInput& in, double& u) override {
    const double x = in.y[x_index_], th = in.y[theta_index_];
    if (!first_) {
      const double a = dt_s_ / (tau_s_ + dt_s_);
      xd_ += a * ((x - x_prev_) / dt_s_ - xd_);
      thd_ += a * ((th - th_prev_) / dt_s_ - thd_);
    }
    first_ = false;
    x_prev_ = x;
    th_prev_ = th;
    u = -K_.dot(Eigen::Vector4d(x - in.x_ref_m, xd_, th, thd_));
    return std::isfinite(u) ? ipbench::StepStatus::ok : ipbench::StepStatus::failed;
  }
  ipbench::DesignReport design_report() const override {
    ipbench::DesignReport r;
    r.gains.emplace_back("K", Eigen::MatrixXd(K_));
    return r;
  }

 private:
  Eigen::RowVector4d K_ = Eigen::RowVector4d::Zero();
  double tau_s_ = 0.02, dt_s_ = 0.01, x_prev_ = 0, th_prev_ = 0, xd_ = 0, thd_ = 0;
  int x_index_ = 0, theta_index_ = 1;
  bool first_ = true;
};

}  // namespace

IPBENCH_DEFINE_PLUGIN(PolePlacement, "pole_placement", "pole placement with filtered derivatives (example plugin)",
                      kDefaults)
