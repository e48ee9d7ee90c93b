#include "controllers/lqr/lqr.hpp"

#include <algorithm>
#include <cmath>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {

void LqrController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  plant_ = context.plant;
  C_ = context.output_matrix;
  num_outputs_ = static_cast<int>(C_.rows());
  u_max_N_ = context.u_max_N;
  Q_ = block.get_matrix("Q", 4, 4);
  if (!control::is_symmetric_psd(Q_)) block.fail("Q", "a symmetric positive semi-definite 4x4 matrix");
  R_ = block.get_double("R", Range::positive());
  ideal_full_state_ = block.get_bool("ideal_full_state", false);
  ConfigBlock est = block.child("estimator");
  estimator_.read_settings(est, num_outputs_);
  est.finish();
  block.finish();

  const control::LqrDesign lqr = control::design_lqr(plant_.A, plant_.B, Q_, Eigen::MatrixXd::Constant(1, 1, R_));
  K_ = lqr.K.row(0);
  regulator_poles_ = lqr.care.closed_loop_poles;
  warnings_.clear();
  // The full-state variant reads the true state, so its filter is never designed (it might not exist for the
  // outputs measured).
  if (!ideal_full_state_) estimator_.design(context);
  reset();
}

void LqrController::reset() { estimator_.reset(); }

StepStatus LqrController::compute(const StepInput& input, double& u_N) {
  const auto law = [this](const Eigen::Vector4d& e) { return -K_.dot(e); };
  if (!ideal_full_state_) return estimator_.control_step(input, u_max_N_, law, u_N);
  if (!input.true_state) return StepStatus::failed;
  Eigen::Vector4d error = Eigen::Map<const Eigen::Vector4d>(input.true_state);
  error(0) -= input.x_ref_m;
  const double u = law(error);
  if (!std::isfinite(u)) return StepStatus::failed;
  u_N = u;
  return StepStatus::ok;
}

DesignReport LqrController::design_report() const {
  DesignReport r;
  r.gains.emplace_back("K", Eigen::MatrixXd(K_));
  r.gains.emplace_back("Q", Eigen::MatrixXd(Q_));
  r.gains.emplace_back("R", Eigen::MatrixXd::Constant(1, 1, R_));
  control::StateSpace ss;
  if (ideal_full_state_) {
    r.reads_true_state = true;
    ss.A = Eigen::MatrixXd::Zero(0, 0);
    ss.B = Eigen::MatrixXd::Zero(0, 4);
    ss.C = Eigen::MatrixXd::Zero(1, 0);
    ss.D = -Eigen::MatrixXd(K_);
  } else {
    estimator_.report(r);
    ss = estimator_.feedback_controller(K_);
  }
  r.state_space = ss;
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
