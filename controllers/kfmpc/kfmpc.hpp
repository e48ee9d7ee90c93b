#pragma once
// KFMPC: the seed paper's Kalman-filter continuous-time Laguerre MPC (Patra 2020, after Wang 2009, ch. 6-8), with
// exponential data weighting, input amplitude/rate constraints solved by Hildreth's QP, and cart-position tracking.
#include <Eigen/Dense>

#include <limits>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "control/hildreth.hpp"
#include "control/kfmpc.hpp"

namespace ipbench::controllers {

/// du/dt = -K_mpc (x_hat - x_ref) (or the constrained optimum), u = u_prev + T du/dt; x_hat from the continuous
/// Kalman filter of the augmented model, run by its exact zero-order-hold discretization at the control period.
class KfmpcController final : public Controller {
 public:
  static constexpr int kMaxStates = 8;        ///< n1 + q: 4 plant states + up to 4 outputs
  static constexpr int kMaxOutputs = 4;
  static constexpr int kMaxLaguerre = 32;     ///< N
  static constexpr int kMaxConstraints = 32;  ///< rows of the QP

  /// QP counters since reset() (all zero for the unconstrained controller).
  struct QpStatistics {
    long samples = 0;              ///< compute() calls
    long constrained_samples = 0;  ///< the unconstrained optimum violated a bound, so the QP ran
    long iterations = 0;           ///< Hildreth sweeps, summed
    int max_iterations = 0;        ///< the most sweeps in one sample
    long not_converged = 0;        ///< samples that hit the iteration limit
    int max_active = 0;            ///< largest active set
    int last_active = 0;           ///< active set of the last sample
    long clipped = 0;              ///< samples whose u was clipped to the bounds after the QP (non-convergence)
    long active_set_reused = 0;    ///< constrained samples solved exactly by a guessed active set, no sweep
  };

  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  bool reads_true_state() const override { return ideal_full_state_; }
  DesignReport design_report() const override;
  RunStatistics run_statistics() const override;

  const QpStatistics& qp_statistics() const { return stats_; }
  const control::KfmpcDesign& design() const { return design_; }
  bool constrained() const { return constrained_; }

 private:
  using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
  using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
  using OutputGain = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxOutputs>;
  using OutputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOutputs, 1>;
  using EtaVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLaguerre, 1>;
  using EtaGain = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLaguerre, kMaxStates>;
  using ConVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraints, 1>;
  using Qp = control::HildrethQp<kMaxLaguerre, kMaxConstraints>;

  // Configuration.
  std::vector<std::string> outputs_;       // augmented-model outputs (subset of the measured ones)
  std::vector<int> measured_index_;        // their positions in StepInput::y
  int x_row_ = -1;                         // row of x_a holding the cart position (-1 when x is not an output)
  int num_measured_ = 0;
  double period_s_ = 0.01;
  double u_max_N_ = std::numeric_limits<double>::infinity();  // actuator saturation (context)
  control::KfmpcOptions options_;
  control::KfmpcDesign design_;
  YAML::Node parameters_;

  // Online matrices, in the coordinates x_hat_s = S^T x_hat of the plant-consistent subspace (control/kfmpc.hpp).
  StateVector K_;                                   // (K_mpc S)^T (one input)
  double k_ref_ = 0.0;                              // K_mpc entry of the cart-position output: du/dt += k_ref r
  StateMatrix Phi_f_;
  OutputGain Gamma_f_;
  StateVector B_;                                   // S^T B
  EtaGain H_;                                       // eta_unconstrained = -H_ x_hat_s + h_ref_ r
  EtaVector h_ref_;
  EtaVector L0_;                                    // du/dt = L0^T eta
  // Reference preview (reference_preview: true): eta += G r_s, du/dt += k_preview^T r_s, r_s = r(t_i + k T).
  int preview_samples_ = 0;
  Eigen::MatrixXd G_preview_;                       // sum N x preview_samples_
  Eigen::VectorXd k_preview_;                       // (L0^T G)^T

  // Ideal full-state mode (diagnostic): x_a = [A_m x + B_m u_prev; C_m x] from the true state, no estimator.
  bool ideal_full_state_ = false;
  StateMatrix St_;                                  // S^T (s x n)
  Eigen::Matrix<double, kMaxStates, 4> T_state_;    // [A_m; C_m] (n x 4, top rows used)
  StateVector T_input_;                             // [B_m; 0]
  StateVector x_a_;

  // Constraints (Hildreth).
  bool constrained_ = false;
  double bound_u_N_ = std::numeric_limits<double>::infinity();
  double bound_du_Nps_ = std::numeric_limits<double>::infinity();
  std::vector<double> points_s_;
  int qp_max_iterations_ = 100;
  double qp_tolerance_ = 1e-6;
  Qp qp_;
  // Row kinds of the QP, so gamma is rebuilt each sample without allocation: gamma = base + sign * u_prev.
  ConVector gamma_base_, gamma_uprev_;
  bool first_rows_ = false;  // rows 0 and 1 bound du/dt(t_i) by the tighter of the rate and amplitude bounds

  // State.
  StateVector x_hat_, next_;
  OutputVector y_aug_;
  EtaVector eta_;
  ConVector gamma_;
  double u_prev_ = 0.0;
  QpStatistics stats_;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
