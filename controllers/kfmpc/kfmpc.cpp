#include "controllers/kfmpc/kfmpc.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {
namespace {

YAML::Node matrix_yaml(const Eigen::MatrixXd& M) {
  YAML::Node rows(YAML::NodeType::Sequence);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    YAML::Node row(YAML::NodeType::Sequence);
    for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
    rows.push_back(row);
  }
  return rows;
}

YAML::Node complex_yaml(const Eigen::VectorXcd& v) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    YAML::Node pair(YAML::NodeType::Sequence);
    pair.push_back(v(i).real());
    pair.push_back(v(i).imag());
    list.push_back(pair);
  }
  return list;
}

YAML::Node string_list(const std::vector<std::string>& v) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& s : v) list.push_back(s);
  return list;
}

// A positive number per augmented output, or one number for all of them.
Eigen::VectorXd per_output(ConfigBlock& b, const std::string& key, int q) {
  Eigen::VectorXd v;
  if (b.raw(key).IsSequence())
    v = b.get_matrix(key, q, 1).col(0);
  else
    v = Eigen::VectorXd::Constant(q, b.get_double(key, Range::positive()));
  if (v.minCoeff() <= 0.0) b.fail(key, "positive values (one number, or one per output in `outputs`)");
  return v;
}

std::string list_text(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}

}  // namespace

void KfmpcController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  const std::vector<std::string>& measured = context.output_names;
  num_measured_ = static_cast<int>(measured.size());
  period_s_ = context.control_period_s;
  u_max_N_ = context.u_max_N;

  // Which measured outputs feed the augmented model (eqs. 14-17).
  outputs_ = block.get_string_list("outputs", {"x", "theta"}, {"x", "x_dot", "theta", "theta_dot"});
  if (outputs_.empty() || static_cast<int>(outputs_.size()) > kMaxOutputs)
    block.fail("outputs", "1 to 4 of x, x_dot, theta, theta_dot");
  measured_index_.clear();
  x_row_ = -1;
  for (size_t i = 0; i < outputs_.size(); ++i) {
    for (size_t k = 0; k < i; ++k)
      if (outputs_[k] == outputs_[i]) block.fail("outputs", "each output at most once");
    const auto it = std::find(measured.begin(), measured.end(), outputs_[i]);
    if (it == measured.end())
      block.fail("outputs", "outputs the scenario measures (sensors.outputs = " + list_text(measured) + ")");
    measured_index_.push_back(static_cast<int>(it - measured.begin()));
    if (outputs_[i] == "x") x_row_ = control::kStateSize + static_cast<int>(i);
  }
  const int q = static_cast<int>(outputs_.size());
  const int n = control::kStateSize + q;

  ideal_full_state_ = block.get_bool("ideal_full_state", false);
  const bool preview = block.get_bool("reference_preview", false);
  ConfigBlock lag = block.child("laguerre");
  const double p = lag.get_double("p", Range::positive());
  const int N = lag.get_int("N", 1, Range::closed(1, kMaxLaguerre));
  lag.finish();
  const double horizon_s = block.get_double("horizon_s", Range::positive());
  const Eigen::VectorXd q1 = per_output(block, "q1", q);
  // Weights on the rate states dx_m/dt of the augmented model: without them the cost reaches only the outputs
  // and du/dt, and no setting can damp the return swing (docs/tuning.md).
  const Eigen::MatrixXd q_dx_row = block.get_matrix("q_dx", Eigen::MatrixXd::Zero(1, control::kStateSize));
  if (q_dx_row.size() != control::kStateSize || q_dx_row.minCoeff() < 0.0 || !q_dx_row.allFinite())
    block.fail("q_dx", "4 non-negative weights on [x_dot, x_ddot, theta_dot, theta_ddot]");
  const double R1 = block.get_double("R1", Range::positive());

  ConfigBlock w = block.child("weighting");
  const double alpha = w.get_double("alpha", 0.0);
  const double beta = w.get_double("beta", 0.0, Range::non_negative());
  const bool correct = w.get_bool("correct_Q", true);
  w.finish();

  ConfigBlock est = block.child("estimator");
  const double Q2 = est.get_double("Q2", Range::positive());
  const Eigen::VectorXd R2 = per_output(est, "R2", q);
  const double regularization = est.get_double("regularization", 0.0, Range::non_negative());
  const std::string disturbance = est.get_string("disturbance_model", "stochastic", {"stochastic", "deterministic"});
  est.finish();

  ConfigBlock quad = block.child("quadrature");
  const double tol = quad.get_double("tolerance", 1e-6, Range::positive());
  const int max_intervals = quad.get_int("max_intervals", 1 << 14, Range::closed(8, 1 << 20));
  const std::string prediction = quad.get_string("prediction", "exponential", {"exponential", "recursion"});
  quad.finish();

  ConfigBlock con = block.child("constraints");
  constrained_ = con.get_bool("enabled", false);
  bound_u_N_ = con.get_double("u_max", std::numeric_limits<double>::infinity(), Range::positive().allowing_infinity());
  bound_du_Nps_ = con.get_double("du_max_per_s", std::numeric_limits<double>::infinity(), Range::positive().allowing_infinity());
  points_s_.clear();
  for (const auto& text : con.get_string_list("points_s", {"0"})) {
    try {
      size_t used = 0;
      const double t = std::stod(text, &used);
      if (used != text.size() || !(t >= 0.0) || !(t <= horizon_s)) throw std::invalid_argument(text);
      points_s_.push_back(t);
    } catch (const std::exception&) {
      con.fail("points_s", "a list of times in [0, horizon_s = " + std::to_string(horizon_s) + "] s");
    }
  }
  if (points_s_.empty()) con.fail("points_s", "at least one constraint time");
  qp_max_iterations_ = con.get_int("max_iterations", 100, Range::closed(1, 100000));
  qp_tolerance_ = con.get_double("tolerance", 1e-6, Range::positive());
  con.finish();
  block.finish();
  // The preview must cover the horizon: the cost integrates the target over all of it.
  preview_samples_ = 0;
  if (preview) {
    if (x_row_ < 0) block.fail("reference_preview", "outputs that include x (the preview is a cart-position target)");
    const int needed = static_cast<int>(std::ceil(horizon_s / period_s_ - 1e-9)) + 1;
    if (context.x_ref_preview_samples < needed)
      block.fail("reference_preview", "control.reference_preview_s >= horizon_s = " + std::to_string(horizon_s) +
                                          " s in the scenario (it is " + std::to_string(context.reference_preview_s) +
                                          " s)");
    preview_samples_ = needed;
  }
  if (constrained_ && !std::isfinite(bound_u_N_) && !std::isfinite(bound_du_Nps_))
    con.fail("enabled", "u_max or du_max_per_s finite when constraints are enabled");
  const int rows = (std::isfinite(bound_u_N_) ? 2 : 0) + (std::isfinite(bound_du_Nps_) ? 2 : 0);
  int total_rows = 0;
  for (double t : points_s_) total_rows += t == 0.0 ? 2 : rows;
  if (constrained_ && total_rows > kMaxConstraints)
    con.fail("points_s", "at most " + std::to_string(kMaxConstraints) + " QP rows (2 at t = 0, " + std::to_string(rows) +
                             " at each later time with these bounds)");

  // The design (control layer).
  const Eigen::MatrixXd Cm = control::output_matrix(outputs_);
  options_ = control::KfmpcOptions{};
  options_.mpc.networks = {control::laguerre_network(p, N)};
  options_.mpc.horizon_s = horizon_s;
  const Eigen::MatrixXd C = [&] {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(q, n);
    c.rightCols(q).setIdentity();
    return c;
  }();
  options_.mpc.Q = C.transpose() * q1.asDiagonal() * C;  // Q1 = C^T q1 C (eq. 25, Table 3)
  options_.mpc.Q.topLeftCorner(control::kStateSize, control::kStateSize).diagonal() += q_dx_row.reshaped();
  options_.mpc.R = Eigen::VectorXd::Constant(1, R1);
  options_.mpc.alpha = alpha;
  options_.mpc.beta = beta;
  options_.mpc.correct_weight = correct;
  options_.mpc.quadrature_tol = tol;
  options_.mpc.max_intervals = max_intervals;
  options_.mpc.prediction =
      prediction == "recursion" ? control::PredictionMethod::recursion : control::PredictionMethod::exponential;
  options_.Q2 = Eigen::MatrixXd::Constant(disturbance == "stochastic" ? 1 : 0, disturbance == "stochastic" ? 1 : 0, Q2);
  options_.R2 = R2.asDiagonal();
  options_.regularization = regularization;
  options_.disturbance =
      disturbance == "stochastic" ? control::DisturbanceModel::stochastic : control::DisturbanceModel::deterministic;
  options_.control_period_s = period_s_;
  // The disturbance force enters like u (B_d = B_m).
  design_ = control::design_kfmpc(context.plant.A, context.plant.B, Cm, context.plant.B, options_);
  warnings_ = design_.warnings;
  if (x_row_ < 0)
    warnings_.push_back("outputs " + list_text(outputs_) +
                        " do not include x: the cart position reference is ignored and the cart is not regulated");

  // Online matrices.
  const Eigen::MatrixXd& S = design_.S;
  K_ = (design_.mpc.K * S).row(0).transpose();
  k_ref_ = x_row_ >= 0 ? design_.mpc.K(0, x_row_) : 0.0;
  Phi_f_ = design_.Phi_f;
  Gamma_f_ = design_.Gamma_f;
  B_ = (S.transpose() * design_.model.B).col(0);
  H_ = design_.mpc.H * S;
  h_ref_ = x_row_ >= 0 ? Eigen::VectorXd(design_.mpc.H.col(x_row_)) : Eigen::VectorXd::Zero(design_.mpc.H.rows());
  L0_ = design_.mpc.L0_block.row(0).transpose();
  if (preview_samples_ > 0) {
    Eigen::VectorXd e_x = Eigen::VectorXd::Zero(n);
    e_x(x_row_) = 1.0;
    G_preview_ = control::laguerre_reference_preview(design_.model.B, options_.mpc, design_.mpc, e_x, period_s_,
                                                     preview_samples_);
    k_preview_ = (design_.mpc.L0_block.row(0) * G_preview_).transpose();
  } else {
    G_preview_.resize(0, 0);
    k_preview_.resize(0);
  }
  St_ = S.transpose();
  T_state_.setZero();
  T_state_.topRows(n) = design_.model.A.leftCols(control::kStateSize);
  T_input_ = design_.model.B.col(0);
  x_a_ = StateVector::Zero(n);

  if (constrained_) {
    const control::LaguerreConstraintRows cr =
        control::laguerre_constraint_rows(options_.mpc.networks, period_s_, points_s_, alpha);
    const int Nt = static_cast<int>(design_.mpc.L0_block.cols());
    Eigen::MatrixXd M(kMaxConstraints, Nt);
    gamma_base_.resize(kMaxConstraints);
    gamma_uprev_.resize(kMaxConstraints);
    int r = 0;
    auto add = [&](const Eigen::RowVectorXd& row, double base, double uprev) {
      M.row(r) = row;
      gamma_base_(r) = base;
      gamma_uprev_(r++) = uprev;
    };
    first_rows_ = false;
    for (size_t k = 0; k < points_s_.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      if (points_s_[k] == 0.0) {
        // At tau = 0 the rate row L0^T and the amplitude row T L0^T are parallel (a degenerate dual that Hildreth
        // crawls through): one pair of rows on du/dt(t_i) with the tighter bound, rebuilt each sample.
        add(cr.rate.row(i), 0.0, 0.0);
        add(-cr.rate.row(i), 0.0, 0.0);
        first_rows_ = true;
        continue;
      }
      if (std::isfinite(bound_du_Nps_)) {  // -du_max <= du/dt(t_i + tau) <= du_max
        add(cr.rate.row(i), bound_du_Nps_, 0.0);
        add(-cr.rate.row(i), bound_du_Nps_, 0.0);
      }
      if (std::isfinite(bound_u_N_)) {  // -u_max <= u_prev + a(tau)^T eta <= u_max
        add(cr.amplitude.row(i), bound_u_N_, -1.0);
        add(-cr.amplitude.row(i), bound_u_N_, 1.0);
      }
    }
    // J = eta^T Omega eta + 2 eta^T Psi e  <=>  1/2 eta^T E eta + eta^T F with E = 2 Omega, F = 2 Psi e.
    qp_.setup(2.0 * design_.mpc.Omega, M.topRows(r));
    gamma_base_.conservativeResize(r);
    gamma_uprev_.conservativeResize(r);
    gamma_.resize(r);
  }

  // Everything needed to recompute the design elsewhere.
  parameters_ = YAML::Node(YAML::NodeType::Map);
  parameters_["p"] = p;
  parameters_["N"] = N;
  parameters_["T_p"] = horizon_s;
  parameters_["q1"] = matrix_yaml(q1.transpose());
  parameters_["Q1"] = matrix_yaml(options_.mpc.Q);
  parameters_["R1"] = R1;
  parameters_["Q2"] = Q2;
  parameters_["R2"] = matrix_yaml(options_.R2);
  parameters_["outputs"] = string_list(outputs_);
  parameters_["control_period_s"] = period_s_;
  parameters_["disturbance_model"] = disturbance;
  parameters_["regularization"] = regularization;
  parameters_["estimator_subspace_S"] = matrix_yaml(design_.S);
  parameters_["weighting"]["alpha"] = alpha;
  parameters_["weighting"]["beta"] = beta;
  parameters_["weighting"]["correct_Q"] = correct;
  parameters_["quadrature"]["rule"] = "composite Simpson + one Richardson step (composite Boole), step halving";
  parameters_["quadrature"]["tolerance"] = tol;
  parameters_["quadrature"]["max_intervals"] = max_intervals;
  parameters_["quadrature"]["prediction"] = prediction;
  parameters_["ideal_full_state"] = ideal_full_state_;
  parameters_["reference_preview"] = preview;
  if (preview) parameters_["reference_preview_samples"] = preview_samples_;
  parameters_["constraints"]["enabled"] = constrained_;
  if (constrained_) {
    parameters_["constraints"]["u_max"] = bound_u_N_;
    parameters_["constraints"]["du_max_per_s"] = bound_du_Nps_;
    YAML::Node pts(YAML::NodeType::Sequence);
    for (double t : points_s_) pts.push_back(t);
    parameters_["constraints"]["points_s"] = pts;
    parameters_["constraints"]["max_iterations"] = qp_max_iterations_;
    parameters_["constraints"]["tolerance"] = qp_tolerance_;
  }
  reset();
}

void KfmpcController::reset() {
  const Eigen::Index ns = design_.S.cols();
  x_hat_ = StateVector::Zero(ns);
  next_ = StateVector::Zero(ns);
  y_aug_ = OutputVector::Zero(static_cast<Eigen::Index>(outputs_.size()));
  eta_ = EtaVector::Zero(design_.mpc.L0_block.cols());
  u_prev_ = 0.0;
  stats_ = QpStatistics{};
  qp_.reset();
}

StepStatus KfmpcController::compute(const StepInput& input, double& u_N) {
  if (input.num_outputs != num_measured_ || !input.y) return StepStatus::failed;
  if (ideal_full_state_) {
    if (!input.true_state) return StepStatus::failed;
    const Eigen::Map<const Eigen::Vector4d> x(input.true_state);
    const Eigen::Index n = x_a_.size();
    x_a_.noalias() = T_state_.topRows(n) * x;
    x_a_ += T_input_ * u_prev_;
    x_hat_.noalias() = St_ * x_a_;
  }
  // x_ref = [0; r]: the equilibrium at cart position r (it lies in S, so only its K and H columns are needed).
  // With preview, the target follows r over the whole horizon instead of holding r(t_i).
  const double r = input.x_ref_m;
  if (preview_samples_ > 0 && !input.x_ref_preview_m) return StepStatus::failed;
  const Eigen::Map<const Eigen::VectorXd> r_preview(input.x_ref_preview_m, preview_samples_);
  double du = 0.0;
  if (!constrained_) {
    du = -K_.dot(x_hat_) + (preview_samples_ > 0 ? k_preview_.dot(r_preview) : k_ref_ * r);
  } else {
    eta_.noalias() = -H_ * x_hat_;
    if (preview_samples_ > 0)
      eta_.noalias() += G_preview_ * r_preview;
    else
      eta_ += h_ref_ * r;
    gamma_ = gamma_base_ + gamma_uprev_ * u_prev_;
    if (first_rows_) {
      // du/dt(t_i) within the rate bound and within what keeps u = u_prev + T du/dt inside the amplitude bound.
      gamma_(0) = std::min(bound_du_Nps_, (bound_u_N_ - u_prev_) / period_s_);
      gamma_(1) = std::min(bound_du_Nps_, (bound_u_N_ + u_prev_) / period_s_);
    }
    const Qp::Result r = qp_.solve(eta_, gamma_, qp_max_iterations_, qp_tolerance_);
    du = L0_.dot(eta_);
    ++stats_.samples;
    if (r.constrained) ++stats_.constrained_samples;
    if (r.constrained && r.iterations == 0) ++stats_.active_set_reused;
    stats_.iterations += r.iterations;
    stats_.max_iterations = std::max(stats_.max_iterations, r.iterations);
    if (!r.converged) ++stats_.not_converged;
    stats_.last_active = r.active;
    stats_.max_active = std::max(stats_.max_active, r.active);
  }
  double u = u_prev_ + period_s_ * du;
  if (constrained_) {
    // An unconverged QP may miss a bound slightly; the first sample's bounds are enforced exactly here.
    double lo = -bound_u_N_, hi = bound_u_N_;
    if (std::isfinite(bound_du_Nps_)) {
      lo = std::max(lo, u_prev_ - period_s_ * bound_du_Nps_);
      hi = std::min(hi, u_prev_ + period_s_ * bound_du_Nps_);
    }
    if (u < lo || u > hi) {
      // Landing exactly on an active bound leaves rounding-level excursions: only count real misses.
      if (u < lo - 1e-9 * (1.0 + std::abs(lo)) || u > hi + 1e-9 * (1.0 + std::abs(hi))) ++stats_.clipped;
      u = std::clamp(u, lo, hi);
    }
  }
  if (!std::isfinite(u)) return StepStatus::failed;
  // The estimator and the integrator follow the force the actuator really applies.
  const double u_applied = saturate_force_N(u, u_max_N_);
  for (size_t i = 0; i < measured_index_.size(); ++i) y_aug_(static_cast<Eigen::Index>(i)) = input.y[measured_index_[i]];
  // u jumps at the tick: so does x_a = [A_m x_m + B_m u; C_m x_m], by B (u - u_prev). Then the continuous filter
  // runs over the period with y held (exact zero-order-hold discretization).
  x_hat_ += B_ * (u_applied - u_prev_);
  next_.noalias() = Phi_f_ * x_hat_;
  next_.noalias() += Gamma_f_ * y_aug_;
  x_hat_ = next_;
  u_prev_ = u_applied;
  u_N = u_applied;
  return StepStatus::ok;
}

DesignReport KfmpcController::design_report() const {
  const control::KfmpcDesign& d = design_;
  DesignReport r;
  r.gains.emplace_back("K_mpc", d.mpc.K);
  r.gains.emplace_back("K_f", d.Kf);

  // The LQR gain the Laguerre design tends to, compared on the controllable subspace (the only part that acts
  // on the plant when the augmented model is not controllable).
  double lqr_gap = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd V = control::controllable_subspace(d.model.A, d.model.B);
  if (d.mpc.K_lqr.size() > 0) lqr_gap = ((d.mpc.K - d.mpc.K_lqr) * V).norm() / (d.mpc.K_lqr * V).norm();

  r.scalars = {{"cond_Omega", d.mpc.cond_Omega},
               {"quadrature_error_K", d.mpc.quadrature_error_K},
               {"quadrature_error_Omega", d.mpc.quadrature_error_Omega},
               {"quadrature_error_Psi", d.mpc.quadrature_error_Psi},
               {"quadrature_step_s", d.mpc.quadrature_step_s},
               {"quadrature_intervals", static_cast<double>(d.mpc.quadrature_intervals)},
               {"fare_residual", d.fare_residual},
               {"lqr_gap", lqr_gap},
               {"eq30_discrepancy", d.mpc.eq30_discrepancy},
               {"eq30_amplification", d.mpc.eq30_amplification},
               {"sampled_spectral_radius", d.sampled_spectral_radius}};

  // Controller from the measured outputs (context order) to u: eq. 38 followed by the integrator.
  control::StateSpace ss = d.controller;
  Eigen::MatrixXd Bc = Eigen::MatrixXd::Zero(ss.B.rows(), num_measured_);
  for (size_t i = 0; i < measured_index_.size(); ++i) Bc.col(measured_index_[i]) = ss.B.col(static_cast<Eigen::Index>(i));
  ss.B = Bc;
  ss.D = Eigen::MatrixXd::Zero(1, num_measured_);
  r.state_space = ss;
  if (ideal_full_state_) {
    // du/dt = -K_mpc [A_m x + B_m u; C_m x], u = int du/dt: a 1-state controller from the true state.
    control::StateSpace f;
    const Eigen::MatrixXd Ta = design_.model.A.leftCols(control::kStateSize);
    f.A = -design_.mpc.K * design_.model.B;
    f.B = -design_.mpc.K * Ta;
    f.C = Eigen::MatrixXd::Ones(1, 1);
    f.D = Eigen::MatrixXd::Zero(1, control::kStateSize);
    r.state_space = f;
    r.reads_true_state = true;
  }
  r.warnings = warnings_;

  YAML::Node det(YAML::NodeType::Map);
  det["parameters"] = parameters_;
  YAML::Node rank;
  const control::StructureReport& s = d.structure;
  rank["augmented_states"] = s.states;
  rank["controllability_rank"] = s.controllability_rank;
  rank["observability_rank"] = s.observability_rank;
  rank["noise_controllability_rank"] = s.noise_controllability_rank;
  rank["uncontrollable_modes"] = complex_yaml(s.uncontrollable_modes);
  rank["uncontrollable_directions"] = matrix_yaml(s.uncontrollable_directions.transpose());
  rank["uncontrollable_identically_zero_on_plant"] =
      s.uncontrollable_modes.size() > 0 && s.uncontrollable_plant_residual < 1e-9;
  rank["uncontrollable_plant_residual"] = s.uncontrollable_plant_residual;
  rank["unobservable_modes"] = complex_yaml(s.unobservable_modes);
  rank["noise_uncontrollable_modes"] = complex_yaml(s.noise_uncontrollable_modes);
  rank["plant_directions_lost"] = s.plant_directions_lost;
  det["rank_report"] = rank;
  YAML::Node quad;
  quad["rule"] = "composite Simpson + one Richardson step (Boole); error of K = |K(B_h) - K(B_2h)| / 63 (relative)";
  quad["step_s"] = d.mpc.quadrature_step_s;
  quad["intervals"] = d.mpc.quadrature_intervals;
  quad["error_K"] = d.mpc.quadrature_error_K;
  quad["error_Omega"] = d.mpc.quadrature_error_Omega;
  quad["error_Psi"] = d.mpc.quadrature_error_Psi;
  quad["cond_Omega"] = d.mpc.cond_Omega;
  quad["eq30_recursion_applicable"] = d.mpc.eq30_applicable;
  quad["eq30_recursion_discrepancy"] = d.mpc.eq30_discrepancy;
  quad["eq30_recursion_amplification"] = d.mpc.eq30_amplification;
  det["quadrature"] = quad;
  YAML::Node poles;
  poles["augmented_loop"] = complex_yaml(d.augmented_loop_poles);
  poles["estimator"] = complex_yaml(d.estimator_poles);
  poles["plant_loop_continuous"] = complex_yaml(d.plant_loop_poles);
  poles["sampled_loop_z"] = complex_yaml(d.sampled_loop_poles);
  poles["sampled_spectral_radius"] = d.sampled_spectral_radius;
  det["poles"] = poles;
  YAML::Node lqr;
  lqr["K_lqr"] = matrix_yaml(d.mpc.K_lqr);
  lqr["relative_gap_on_controllable_subspace"] = lqr_gap;
  det["lqr_limit"] = lqr;
  YAML::Node mats;
  mats["A"] = matrix_yaml(d.model.A);
  mats["B"] = matrix_yaml(d.model.B);
  mats["C"] = matrix_yaml(d.model.C);
  mats["G"] = matrix_yaml(d.model.G);
  mats["Q_design"] = matrix_yaml(d.mpc.Q_design);
  mats["P_correction"] = matrix_yaml(d.mpc.P);
  mats["Omega"] = matrix_yaml(d.mpc.Omega);
  mats["Psi"] = matrix_yaml(d.mpc.Psi);
  mats["process_noise_W"] = matrix_yaml(d.process_noise);
  mats["Pi_f"] = matrix_yaml(d.Pi);
  mats["Phi_f"] = matrix_yaml(d.Phi_f);
  mats["Gamma_f"] = matrix_yaml(d.Gamma_f);
  mats["state_order"] = "[dx_m/dt (x, x_dot, theta, theta_dot); y (outputs)]";
  det["augmented_model"] = mats;
  r.details = det;
  return r;
}

RunStatistics KfmpcController::run_statistics() const {
  if (!constrained_) return {};
  return {{"qp_samples", static_cast<double>(stats_.samples)},
          {"qp_constrained_samples", static_cast<double>(stats_.constrained_samples)},
          {"qp_iterations_total", static_cast<double>(stats_.iterations)},
          {"qp_iterations_max", static_cast<double>(stats_.max_iterations)},
          {"qp_not_converged", static_cast<double>(stats_.not_converged)},
          {"qp_active_max", static_cast<double>(stats_.max_active)},
          {"qp_clipped", static_cast<double>(stats_.clipped)},
          {"qp_active_set_reused", static_cast<double>(stats_.active_set_reused)}};
}

}  // namespace ipbench::controllers
