#include "controllers/common/kalman_estimator.hpp"

#include <string>

#include "control/riccati.hpp"

namespace ipbench::controllers {

void KalmanEstimator::read_settings(ConfigBlock& block, int num_outputs) {
  num_outputs_ = num_outputs;
  process_noise_ = block.get_double("process_noise", Range::positive());
  if (block.raw("measurement_noise").IsSequence()) {
    measurement_noise_ = block.get_matrix("measurement_noise", num_outputs_, 1).col(0).asDiagonal();
    if (measurement_noise_.diagonal().minCoeff() <= 0.0) block.fail("measurement_noise", "positive intensities");
  } else {
    measurement_noise_ = Eigen::MatrixXd::Identity(num_outputs_, num_outputs_) *
                         block.get_double("measurement_noise", Range::positive());
  }
}

void KalmanEstimator::design(const ControllerContext& context) {
  if (context.output_matrix.rows() != num_outputs_)
    throw control::DesignError("KalmanEstimator: settings read for " + std::to_string(num_outputs_) +
                               " outputs, but the context measures " + std::to_string(context.output_matrix.rows()));
  filter_.design(context.plant, context.output_matrix, process_noise_, measurement_noise_, context.control_period_s);
}

void KalmanEstimator::report(DesignReport& r) const {
  r.gains.emplace_back("L", filter_.L());
  r.gains.emplace_back("process_noise", Eigen::MatrixXd::Constant(1, 1, process_noise_));
  r.gains.emplace_back("measurement_noise", measurement_noise_);
}

}  // namespace ipbench::controllers
