// ipbench_tune: the documented tuning procedure of the pid, fuzzy and fsmc baselines.
//
// For each controller and plant preset it minimizes the expected quadratic cost of the scenario on the
// linearized, sampled closed loop (tools/tuning/sampled_lq.hpp) over the controller's linear(-equivalent)
// parameters, starting from the LQR design of the same weights, and writes the result, the cost breakdown
// and a default.yaml snippet to results/tuning/<controller>_<preset>.json. The weights are the paper's
// Table 3 (Q1 = 1000 C^T C with C = [x; theta], R1 = 1), the same as the lqr baseline.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <complex>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "control/kalman_filter.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "controllers/fsmc/fsmc_law.hpp"
#include "controllers/fuzzy/fuzzy.hpp"
#include "controllers/pid/pid_law.hpp"
#include "app/commands.hpp"
#include "app/writers.hpp"
#include "tools/tuning/nelder_mead.hpp"
#include "tools/tuning/sampled_lq.hpp"

using namespace ipbench;
namespace fs = std::filesystem;

namespace {

nlohmann::json cost_json(const tuning::LqCost& c) {
  return {{"total", c.total},
          {"deterministic", c.deterministic},
          {"noise", c.noise},
          {"spectral_radius", c.spectral_radius},
          {"margin_violation", c.margin_violation},
          {"linear_peak_theta_rad", c.peak_theta_rad},
          {"linear_peak_x_m", c.peak_x_m},
          {"linear_peak_u_N", c.peak_u_N},
          {"noise_theta_std_rad", c.noise_theta_std_rad},
          {"noise_u_std_N", c.noise_u_std_N}};
}

// Continuous-equivalent poles of the sampled loop: log(z) / T.
Eigen::VectorXcd continuous_poles(const Eigen::MatrixXd& Acl, double T) {
  Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = std::log(z(i)) / T;
  std::sort(z.data(), z.data() + z.size(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return z;
}

// The PID cascade as the controller runs it: ZOH of the continuous law, inputs in output order [x, theta].
tuning::DiscreteController pid_discrete(const controllers::PidGains& g, double T) {
  const control::StateSpace ss = controllers::pid_state_space(g);
  tuning::DiscreteController c;
  if (ss.A.rows() > 0) {
    const control::DiscreteSystem d = control::zoh_discretize(ss.A, ss.B, T);
    c.Ad = d.Ad;
    c.Bd = d.Bd;
  } else {
    c.Ad = Eigen::MatrixXd::Zero(0, 0);
    c.Bd = Eigen::MatrixXd::Zero(0, 2);
  }
  c.C = ss.C;
  c.D = ss.D;
  return c;
}

constexpr double kBig = 1e30;

// Filter time constants are kept in [T/5, 10 s]: shorter is meaningless at this period; the upper bound is
// generous (not active at the optima found).
double filter_penalty(double tf, double T) { return (tf < T / 5 || tf > 10.0) ? kBig : 0.0; }

struct Tuned {
  nlohmann::json params, yaml;
  tuning::LqCost initial, final;
  Eigen::VectorXcd poles;
  int evaluations = 0;
};

Tuned tune_pd_cascade(const tuning::LqProblem& p, const Eigen::RowVector4d& K_lqr, bool with_integral) {
  const double T = p.period_s;
  controllers::PidGains filt;
  filt.tf_s = filt.tf_x_s = 2 * T;
  controllers::PidGains g0 = controllers::pid_from_state_feedback(K_lqr, filt);
  // Start the integral at Ti = 10 s (kp / ki): slow enough not to disturb the LQR-like start.
  if (with_integral) g0.ki = g0.kp / 10.0;
  auto unpack = [&](const Eigen::VectorXd& v) {
    controllers::PidGains g = g0;
    int i = 0;
    g.kp = std::exp(v(i++));
    if (with_integral) g.ki = std::exp(v(i++));
    g.kd = std::exp(v(i++));
    g.tf_s = std::exp(v(i++));
    g.kp_x = std::exp(v(i++));
    g.kd_x = std::exp(v(i++));
    g.tf_x_s = std::exp(v(i++));
    return g;
  };
  Eigen::VectorXd v0(with_integral ? 7 : 6);
  {
    int i = 0;
    v0(i++) = std::log(g0.kp);
    if (with_integral) v0(i++) = std::log(g0.ki);
    v0(i++) = std::log(g0.kd);
    v0(i++) = std::log(g0.tf_s);
    v0(i++) = std::log(g0.kp_x);
    v0(i++) = std::log(g0.kd_x);
    v0(i++) = std::log(g0.tf_x_s);
  }
  auto cost = [&](const Eigen::VectorXd& v) {
    const controllers::PidGains g = unpack(v);
    const double pen = filter_penalty(g.tf_s, T) + filter_penalty(g.tf_x_s, T);
    if (pen > 0) return pen;
    return tuning::evaluate_lq(p, pid_discrete(g, T)).total;
  };
  Tuned t;
  t.initial = tuning::evaluate_lq(p, pid_discrete(g0, T));
  const tuning::NelderMeadResult r = tuning::nelder_mead(cost, v0, 0.5, 1e-10, 40000, 12);
  const controllers::PidGains g = unpack(r.x);
  t.final = tuning::evaluate_lq(p, pid_discrete(g, T));
  t.poles = continuous_poles(tuning::sampled_closed_loop(p, pid_discrete(g, T)), T);
  t.evaluations = r.evaluations;
  t.params = {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"tf_s", g.tf_s},
              {"kp_x", g.kp_x}, {"kd_x", g.kd_x}, {"tf_x_s", g.tf_x_s},
              {"equivalent_state_feedback_K", std::vector<double>{-g.kp * g.kp_x, -g.kp * g.kd_x, g.kp, g.kd}},
              {"initial", {{"kp", g0.kp}, {"ki", g0.ki}, {"kd", g0.kd}, {"tf_s", g0.tf_s}, {"kp_x", g0.kp_x},
                           {"kd_x", g0.kd_x}, {"tf_x_s", g0.tf_x_s}}}};
  return t;
}

// The linear part of the fsmc as the controller runs it: estimator predictor form, u[k] = -K x_hat[k].
tuning::DiscreteController fsmc_discrete(const control::KalmanFilter& e, const Eigen::RowVector4d& K) {
  tuning::DiscreteController c;
  c.Ad = e.Phi() - e.Gamma_u() * K;
  c.Bd = e.Gamma_y();
  c.C = -K;
  c.D = Eigen::MatrixXd::Zero(1, e.num_outputs());
  return c;
}

Eigen::Vector3cd sliding_poles(double omega, double zeta, double p3) {
  const double im = omega * std::sqrt(std::max(0.0, 1.0 - zeta * zeta));
  return Eigen::Vector3cd({-zeta * omega, im}, {-zeta * omega, -im}, {-p3, 0.0});
}

Tuned tune_fsmc(const tuning::LqProblem& p, const control::LqrDesign& lqr, double process_noise,
                double measurement_noise, nlohmann::json& switching) {
  const double T = p.period_s;
  const Eigen::Matrix4d A = p.plant.A;
  control::KalmanFilter est;
  est.design(p.plant, p.C, process_noise, Eigen::MatrixXd::Identity(p.C.rows(), p.C.rows()) * measurement_noise, T);
  // Start: the LQR's slow pole pair for the sliding motion, the magnitude of its fast pair for the third
  // sliding pole and for the reaching rate.
  Eigen::VectorXcd lp = lqr.care.closed_loop_poles;
  std::sort(lp.data(), lp.data() + lp.size(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  const double w0 = std::abs(lp(0)), z0 = std::min(0.99, -lp(0).real() / w0), fast = std::abs(lp(3));
  auto unpack = [](const Eigen::VectorXd& v, double& w, double& z, double& p3, double& eta) {
    w = std::exp(v(0));
    z = 1.0 / (1.0 + std::exp(-v(1)));
    p3 = std::exp(v(2));
    eta = std::exp(v(3));
  };
  auto controller = [&](const Eigen::VectorXd& v) {
    double w, z, p3, eta;
    unpack(v, w, z, p3, eta);
    const Eigen::RowVector4d c = control::sliding_surface(p.plant.A, p.plant.B, sliding_poles(w, z, p3));
    return std::make_pair(c, controllers::fsmc_linear_gain(A, c, eta));
  };
  Eigen::VectorXd v0(4);
  v0 << std::log(w0), std::log(z0 / (1 - z0)), std::log(fast), std::log(fast);
  auto cost = [&](const Eigen::VectorXd& v) {
    return tuning::evaluate_lq(p, fsmc_discrete(est, controller(v).second)).total;
  };
  Tuned t;
  t.initial = tuning::evaluate_lq(p, fsmc_discrete(est, controller(v0).second));
  const tuning::NelderMeadResult r = tuning::nelder_mead(cost, v0, 0.3, 1e-10, 20000, 12);
  double w, z, p3, eta;
  unpack(r.x, w, z, p3, eta);
  const auto [c, K] = controller(r.x);
  const tuning::DiscreteController dc = fsmc_discrete(est, K);
  t.final = tuning::evaluate_lq(p, dc);
  t.poles = continuous_poles(tuning::sampled_closed_loop(p, dc), T);
  t.evaluations = r.evaluations;
  const Eigen::Vector3cd sp = sliding_poles(w, z, p3);
  // Switching term. s = c x_hat; the noise part of s in the linear loop gives the boundary layer.
  const Eigen::MatrixXd Sigma = tuning::stationary_covariance(p, dc);
  const Eigen::RowVectorXd sel = (Eigen::RowVectorXd(8) << Eigen::RowVector4d::Zero(), c).finished();
  const double sigma_s = std::sqrt((sel * Sigma * sel.transpose())(0, 0));
  const double alpha_max = p.pulse_N, alpha_min = 0.1 * alpha_max;
  // Inside the layer the switching term adds alpha / phi to the reaching gain; the smallest phi that keeps the
  // sampled loop stable with kappa = 1 and alpha = alpha_max, found by bisection in log(phi).
  auto stable_with = [&](double phi) {
    tuning::LqProblem q = p;
    q.margin_gains.clear();
    return tuning::evaluate_lq(q, fsmc_discrete(est, K + alpha_max / phi * c)).stable;
  };
  double lo = 1e-8, hi = 1e3;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (stable_with(mid) ? hi : lo) = mid;
  }
  const double phi_stab = hi, phi = std::max(3.0 * sigma_s, 2.0 * phi_stab);
  const double gamma = (alpha_max - alpha_min) / p.pulse_duration_s;
  switching = {{"sigma_s_Ns", sigma_s}, {"phi_stability_Ns", phi_stab}, {"boundary_layer_Ns", phi},
               {"gain_min_N", alpha_min}, {"gain_max_N", alpha_max}, {"adaptation_rate_Nps", gamma},
               {"rules", "phi = max(3 sigma_s, 2 phi_stab); alpha_max = the pulse amplitude (matched disturbance "
                         "bound), alpha_min = alpha_max / 10; gamma takes alpha from alpha_min to alpha_max within "
                         "one pulse duration at |s| = 2 phi"}};
  nlohmann::json poles = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) poles.push_back({sp(i).real(), sp(i).imag()});
  t.params = {{"sliding_poles", poles}, {"omega_radps", w}, {"zeta", z}, {"real_pole_radps", p3},
              {"reaching_rate_per_s", eta}, {"surface_c", std::vector<double>{c(0), c(1), c(2), c(3)}},
              {"linear_K", std::vector<double>{K(0), K(1), K(2), K(3)}},
              {"initial", {{"omega_radps", w0}, {"zeta", z0}, {"real_pole_radps", fast}, {"reaching_rate_per_s", fast}}},
              {"switching", switching}};
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ipbench_tune: documented tuning of the pid, fuzzy and fsmc baselines (expected LQ cost of the "
               "scenario on the sampled linear loop)"};
  std::string controller, preset = "paper", scenario_path = "scenarios/impulse_1N.yaml", out_dir = "results/tuning";
  double bias_N = 0.1;
  app.add_option("--controller", controller, "pid, fuzzy or fsmc")->required()->check(CLI::IsMember({"pid", "fuzzy", "fsmc"}));
  app.add_option("--preset", preset, "plant preset")->check(CLI::IsMember({"paper", "ctms"}));
  app.add_option("--scenario", scenario_path, "scenario whose plant, sensors, period, pulse and duration define the cost");
  app.add_option("--bias", bias_N, "constant force from t = 0 in the cost [N] (what the integral action is for)");
  app.add_option("--out", out_dir, "output folder");
  CLI11_PARSE(app, argc, argv);
  try {
    const tuning::LqProblem p = tuning::problem_from_scenario(scenario_path, preset, bias_N);
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.require_controllers = false;
    const engine::Experiment ex = engine::Experiment::plant_only(sim::load_scenario(scenario_path, o));
    const ControllerContext& ctx = ex.context();
    const control::LqrDesign lqr = control::design_lqr(p.plant.A, p.plant.B, p.Q, Eigen::MatrixXd::Constant(1, 1, p.R));
    const Eigen::RowVector4d K = lqr.K.row(0);

    Tuned t;
    std::string procedure;
    if (controller == "pid") {
      procedure = "PID cascade: minimize J over (kp, ki, kd, tf, kp_x, kd_x, tf_x) by Nelder-Mead in log "
                  "coordinates, from the LQR gain of the same weights mapped onto the cascade "
                  "(kp = K3, kd = K4, kp_x = -K1/K3, kd_x = -K2/K3, tf = tf_x = 2 T, Ti = 10 s)";
      t = tune_pd_cascade(p, K, true);
      const auto& q = t.params;
      t.yaml = {{"cascade", true},
                {"theta_loop", {{"kp", q["kp"]}, {"ki", q["ki"]}, {"kd", q["kd"]}, {"derivative_filter_s", q["tf_s"]}}},
                {"cart_loop", {{"kp", q["kp_x"]}, {"kd", q["kd_x"]}, {"derivative_filter_s", q["tf_x_s"]}}}};
    } else if (controller == "fuzzy") {
      procedure = "fuzzy PD by linear equivalence: with product-sum inference and the linear rule table the rule "
                  "base interpolates linearly near the origin, so the controller's linearization is a PD cascade on "
                  "the same filters; its gains minimize J (as the pid, without integral). Universes: theta = the "
                  "paper's stable range 0.05 rad, x = 0.5 m (half the rail); output gains and velocity universes "
                  "follow from the gains and the rule base's slopes at the origin";
      t = tune_pd_cascade(p, K, false);
      controllers::FuzzyEngine engine;
      engine.load(controllers::builtin_fuzzy_rule_base(), controllers::kFuzzyInputs, controllers::kFuzzyOutputs);
      const Eigen::Matrix<double, 2, 4> J = controllers::fuzzy_jacobian_at_origin(engine);
      const auto& q = t.params;
      const double kth = q["kp"], kthd = q["kd"], kx = kth * q["kp_x"].get<double>(), kxd = kth * q["kd_x"].get<double>();
      controllers::FuzzyScaling sc;
      sc.theta_rad = 0.05;
      sc.x_m = 0.5;
      sc.pendulum_N = kth * sc.theta_rad / std::abs(J(0, 0));
      sc.theta_dot_radps = sc.pendulum_N * std::abs(J(0, 1)) / kthd;
      sc.cart_N = kx * sc.x_m / std::abs(J(1, 2));
      sc.x_dot_mps = sc.cart_N * std::abs(J(1, 3)) / kxd;
      t.params["rule_base_jacobian_at_origin"] = {{J(0, 0), J(0, 1), J(0, 2), J(0, 3)}, {J(1, 0), J(1, 1), J(1, 2), J(1, 3)}};
      const Eigen::RowVector4d Ks = controllers::fuzzy_small_signal_gain(J, sc);
      t.params["small_signal_K"] = std::vector<double>{Ks(0), Ks(1), Ks(2), Ks(3)};
      t.yaml = {{"rule_base", "builtin"},
                {"universes", {{"theta_rad", sc.theta_rad}, {"theta_dot_radps", sc.theta_dot_radps}, {"x_m", sc.x_m},
                               {"x_dot_mps", sc.x_dot_mps}}},
                {"output_gains", {{"pendulum_N", sc.pendulum_N}, {"cart_N", sc.cart_N}}},
                {"derivative_filter", {{"theta_s", q["tf_s"]}, {"x_s", q["tf_x_s"]}}}};
    } else {
      procedure = "fsmc linear part: sliding poles (omega, zeta, real pole) and reaching rate eta minimize J with the "
                  "steady-state Kalman estimate of the lqr baseline (process_noise 1, measurement_noise 1e-4), "
                  "from the LQR poles of the same weights; the surface follows by Ackermann's formula. Switching "
                  "term by the rules in result.switching";
      nlohmann::json sw;
      t = tune_fsmc(p, lqr, 1.0, 1e-4, sw);
      t.yaml = {{"sliding_poles", t.params["sliding_poles"]},
                {"reaching_rate_per_s", t.params["reaching_rate_per_s"]},
                {"switching", {{"boundary_layer_Ns", sw["boundary_layer_Ns"]}, {"gain_min_N", sw["gain_min_N"]},
                               {"gain_max_N", sw["gain_max_N"]}, {"adaptation_rate_Nps", sw["adaptation_rate_Nps"]}}}};
    }
    nlohmann::json out = {{"controller", controller},
                          {"preset", preset},
                          {"scenario", scenario_path},
                          {"procedure", procedure},
                          {"cost", "J = sum_k T (x^T Q x + R u^2) over duration_s on the ZOH-sampled linear loop: "
                                   "deterministic response to the scenario's pulse and to a constant bias force, "
                                   "plus duration_s times the stationary cost rate of the sensor noise"},
                          {"weights", {{"Q_diag", {1000.0, 0.0, 1000.0, 0.0}}, {"R", 1.0}}},
                          {"bias_N", bias_N},
                          {"pulse", {{"start_s", p.pulse_start_s}, {"duration_s", p.pulse_duration_s}, {"amplitude_N", p.pulse_N}}},
                          {"noise_std", ctx.noise_std},
                          {"control_period_s", p.period_s},
                          {"design_model", ctx.design_model},
                          {"lqr_K", std::vector<double>{K(0), K(1), K(2), K(3)}},
                          {"lqr_poles", app::complex_json(lqr.care.closed_loop_poles)},
                          {"initial_cost", cost_json(t.initial)},
                          {"final_cost", cost_json(t.final)},
                          {"evaluations", t.evaluations},
                          {"result", t.params},
                          {"sampled_closed_loop_poles_continuous_equivalent", app::complex_json(t.poles)},
                          {"default_yaml", t.yaml},
                          {"provenance", app::provenance_json()}};
    fs::create_directories(out_dir);
    const std::string path = (fs::path(out_dir) / (controller + "_" + preset + ".json")).string();
    app::write_file_atomic(path, out.dump(2) + "\n");
    std::cout << fmt::format("{} {}: J {:.6g} -> {:.6g} (pulse+bias {:.6g}, noise {:.6g}), {} evaluations\n",
                             controller, preset, t.initial.total, t.final.total, t.final.deterministic,
                             t.final.noise, t.evaluations);
    YAML::Node y = YAML::Load(t.yaml.dump());
    YAML::Emitter e;
    e << y;
    std::cout << "by_preset." << preset << ":\n" << e.c_str() << "\nwrote " << path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ipbench_tune: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
