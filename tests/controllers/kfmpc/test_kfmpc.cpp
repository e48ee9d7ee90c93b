// The kfmpc controller as configured from YAML: design --json fields, the acceptance runs of issue 3 (impulse_1N
// on both presets, 0.2 m step tracking), bounds that bind, the sampled implementation against its own analysis,
// and the configuration errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "control/lti.hpp"
#include "controllers/kfmpc/kfmpc.hpp"
#include "experiment.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

const std::string kScenarios = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/";

struct Loaded {
  std::shared_ptr<engine::Experiment> experiment;
  test::TestController cc;
};

Loaded load(const std::string& file, const std::string& preset, std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.controllers = {"kfmpc"};
  o.set = std::move(sets);
  const auto ex = test::prepare_file(kScenarios + file, o);
  return Loaded{ex, test::first_controller(ex)};
}

sim::RunResult run(Loaded& l) { return l.experiment->run(0); }

std::string config_error(const std::string& preset, std::vector<std::string> sets) {
  try {
    load("impulse_1N.yaml", preset, std::move(sets));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(KfmpcController, DesignJsonCarriesEverythingToRecomputeTheGains) {
  for (const std::string preset : {"paper", "ctms"}) {
    const Loaded l = load("impulse_1N.yaml", preset);
    const nlohmann::json j = test::design_json(l.cc);
    SCOPED_TRACE(preset);
    ASSERT_EQ(j["gains"]["K_mpc"].size(), 1u);
    ASSERT_EQ(j["gains"]["K_mpc"][0].size(), 6u);  // [dx_m/dt (4); y = x, theta]
    ASSERT_EQ(j["gains"]["K_f"].size(), 6u);
    ASSERT_EQ(j["gains"]["K_f"][0].size(), 2u);
    const auto& p = j["parameters"];
    for (const char* key : {"p", "N", "T_p", "Q1", "R1", "Q2", "R2", "outputs", "control_period_s", "weighting",
                            "regularization", "disturbance_model", "estimator_subspace_S", "quadrature"})
      EXPECT_TRUE(p.contains(key)) << key;
    EXPECT_EQ(p["N"].get<int>(), 8);
    EXPECT_DOUBLE_EQ(p["R1"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(p["Q1"][4][4].get<double>(), 1000.0);  // Table 3: Q1 = 1000 C^T C
    EXPECT_DOUBLE_EQ(p["R2"][0][0].get<double>(), 0.0025);
    EXPECT_EQ(p["outputs"], nlohmann::json({"x", "theta"}));
    EXPECT_DOUBLE_EQ(p["control_period_s"].get<double>(), 0.01);
    EXPECT_DOUBLE_EQ(p["weighting"]["alpha"].get<double>(), preset == "ctms" ? 6.0 : 2.0);  // by_preset
    EXPECT_LT(j["scalars"]["quadrature_error_K"].get<double>(), 1e-6);
    EXPECT_GT(j["scalars"]["cond_Omega"].get<double>(), 1.0);
    EXPECT_LT(j["scalars"]["cond_Omega"].get<double>(), 1e4);
    EXPECT_LT(j["scalars"]["fare_residual"].get<double>(), 1e-9);
    EXPECT_LT(j["scalars"]["lqr_gap"].get<double>(), 1e-3);
    const auto& rank = j["rank_report"];
    EXPECT_EQ(rank["augmented_states"].get<int>(), 6);
    EXPECT_EQ(rank["controllability_rank"].get<int>(), 5);
    EXPECT_EQ(rank["observability_rank"].get<int>(), 6);
    EXPECT_TRUE(rank["uncontrollable_identically_zero_on_plant"].get<bool>());
    // Closed loop of the plant with the LTI controller (eq. 38 + integrator on the plant subspace).
    ASSERT_EQ(j["closed_loop_poles"].size(), 4u + 5u + 1u);
    for (const auto& pole : j["closed_loop_poles"]) EXPECT_LT(pole[0].get<double>(), -0.5);
    EXPECT_LT(j["poles"]["sampled_spectral_radius"].get<double>(), 1.0);
    bool warned = false;
    for (const auto& w : j["warnings"]) warned = warned || w.get<std::string>().find("cannot be moved") != std::string::npos;
    EXPECT_TRUE(warned);  // the uncontrollable mode is named, not silently passed
  }
}

TEST(KfmpcController, Impulse1NOnBothPresetsStaysInTheStableRangeAndSettles) {
  for (const std::string preset : {"paper", "ctms"}) {
    Loaded l = load("impulse_1N.yaml", preset);
    const sim::RunResult r = run(l);
    SCOPED_TRACE(preset);
    EXPECT_EQ(r.failure, sim::FailureReason::none);
    EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05);
    EXPECT_TRUE(r.metrics.settled);
  }
}

TEST(KfmpcController, TracksACartStepWithSmallSteadyStateError) {
  for (const std::string preset : {"paper", "ctms"}) {
    Loaded l = load("track_step_0p2m.yaml", preset);
    const sim::RunResult r = run(l);
    SCOPED_TRACE(preset);
    EXPECT_EQ(r.failure, sim::FailureReason::none);
    EXPECT_LT(r.metrics.steady_state_error_x_m, 0.02 * 0.2);  // under 2 % of the step
    EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05);
    // Integral action: without noise the error vanishes (measured 3e-8 m on paper, 4e-13 m on ctms at 15 s).
    Loaded q = load("track_step_0p2m.yaml", preset, {"sensors.noise_percent=0", "duration_s=15"});
    EXPECT_LT(run(q).metrics.steady_state_error_x_m, 1e-6);
  }
}

TEST(KfmpcController, TracksSquareAndSineReferences) {
  for (const std::string preset : {"paper", "ctms"}) {
    Loaded sq = load("track_square.yaml", preset);
    const sim::RunResult a = run(sq);
    EXPECT_EQ(a.failure, sim::FailureReason::none) << preset;
    EXPECT_LT(a.metrics.steady_state_error_x_m, 0.02 * 0.2) << preset;  // 2 s into a plateau
    Loaded sine = load("track_sine.yaml", preset);
    const sim::RunResult b = run(sine);
    EXPECT_EQ(b.failure, sim::FailureReason::none) << preset;
    EXPECT_LE(b.metrics.max_abs_theta_rad, 0.05) << preset;
    // It follows with a lag (about 2 s on paper): integral action cancels only piecewise-constant references.
    EXPECT_LT(b.metrics.steady_state_error_x_m, 0.1) << preset;
  }
}

TEST(KfmpcController, ReferencePreviewAnticipatesTheStepAndFollowsTheSineCloser) {
  const std::vector<std::string> preview = {"control.reference_preview_s=2", "controllers.kfmpc.reference_preview=true"};
  for (const std::string preset : {"paper", "ctms"}) {
    SCOPED_TRACE(preset);
    std::vector<std::string> sets = {"sensors.noise_percent=0", "duration_s=15"};
    Loaded plain = load("track_step_0p2m.yaml", preset, sets);
    sets.insert(sets.end(), preview.begin(), preview.end());
    Loaded ahead = load("track_step_0p2m.yaml", preset, sets);
    const sim::RunResult a = run(plain), b = run(ahead);
    ASSERT_EQ(b.failure, sim::FailureReason::none);
    // 0.1 s before the step at 1 s: without preview nothing has happened yet; with it the cart already makes
    // its non-minimum-phase move away from the target (measured -13 mm on paper, -0.66 mm on ctms).
    const std::size_t row = 900, cols = a.columns.size();
    ASSERT_EQ(a.columns[1], "x");
    EXPECT_LT(std::abs(a.data[row * cols + 1]), 1e-9);
    EXPECT_LT(b.data[row * cols + 1], -2e-4);
    EXPECT_LT(b.metrics.steady_state_error_x_m, 1e-6);  // the same zero steady-state error
    Loaded sine_plain = load("track_sine.yaml", preset);
    Loaded sine_ahead = load("track_sine.yaml", preset, preview);
    const sim::RunResult c = run(sine_plain), d = run(sine_ahead);
    EXPECT_EQ(d.failure, sim::FailureReason::none);
    EXPECT_LT(d.metrics.steady_state_error_x_m, 0.95 * c.metrics.steady_state_error_x_m);
  }
  // The preview must cover the horizon.
  const std::string e = config_error("paper", {"controllers.kfmpc.reference_preview=true"});
  EXPECT_NE(e.find("reference_preview"), std::string::npos) << e;
  EXPECT_NE(e.find("control.reference_preview_s >= horizon_s"), std::string::npos) << e;
}

TEST(KfmpcController, ConstrainedControllerNeverExceedsItsBoundsWhenTheyBind) {
  struct Case {
    std::string file, preset;
    double u_max, du_max;
    std::string points;
  };
  // Unconstrained, impulse_1N needs 0.98 N / 10.5 N/s (paper) and 1.75 N / 21 N/s (ctms), the 0.2 m step
  // 0.49 N / 8 N/s (paper) and 0.53 N (ctms): every bound below binds.
  const std::vector<Case> cases = {
      {"impulse_1N_constrained.yaml", "paper", 0.8, 8.0, "[0]"},
      {"impulse_1N_constrained.yaml", "ctms", 0.8, 8.0, "[0]"},
      {"impulse_1N.yaml", "ctms", 1.2, 12.0, "[0]"},
      {"impulse_1N.yaml", "paper", 0.7, 6.0, "[0, 0.1, 0.2, 0.4]"},  // future points: a real active set
      {"track_step_0p2m.yaml", "paper", 0.35, 3.0, "[0]"},
      {"track_step_0p2m.yaml", "ctms", 0.45, 1e9, "[0]"},
  };
  for (const Case& c : cases) {
    Loaded l = load(c.file, c.preset,
                    {"controllers.kfmpc.constraints={enabled: true, u_max: " + std::to_string(c.u_max) +
                     ", du_max_per_s: " + std::to_string(c.du_max) + ", points_s: " + c.points + "}"});
    const sim::RunResult r = run(l);
    SCOPED_TRACE(c.preset + " " + c.file + " " + c.points);
    EXPECT_EQ(r.failure, sim::FailureReason::none);
    const std::size_t cols = r.columns.size();
    double max_u = 0.0, max_rate = 0.0;
    for (std::size_t k = 0; k < r.rows; ++k) {
      const double u = r.data[k * cols + 5];
      max_u = std::max(max_u, std::abs(u));
      if (k >= 10 && k % 10 == 0) max_rate = std::max(max_rate, std::abs(u - r.data[(k - 10) * cols + 5]) / 0.01);
    }
    EXPECT_LE(max_u, c.u_max * (1 + 1e-12));
    EXPECT_GE(max_u, c.u_max * (1 - 1e-9));  // it binds
    EXPECT_LE(max_rate, c.du_max * (1 + 1e-9));
    const auto* k = dynamic_cast<const controllers::KfmpcController*>(l.cc.controller.get());
    ASSERT_NE(k, nullptr);
    EXPECT_GT(k->qp_statistics().constrained_samples, 0);
    EXPECT_GT(k->qp_statistics().max_active, 0);
    if (c.points == "[0]") {
      EXPECT_EQ(k->qp_statistics().clipped, 0);  // the 2-row QP is solved exactly
    } else {
      EXPECT_GT(k->qp_statistics().max_active, 1);
      // Hildreth stops at a 1e-6 relative change; the few first moves it leaves outside the bounds are clipped
      // (counted), which is why u above never exceeds them.
      EXPECT_LT(k->qp_statistics().clipped, k->qp_statistics().samples / 50);
    }
    // The report carries the QP counters for metrics.json.
    bool has = false;
    for (const auto& [name, v] : l.cc.controller->run_statistics())
      has = has || (name == "qp_constrained_samples" && v > 0);
    EXPECT_TRUE(has);
  }
}

TEST(KfmpcController, SampledImplementationIsTheAnalysedDiscreteLoop) {
  // The controller against the exactly discretized linear plant: its trajectory must be the one of the sampled
  // loop matrix the design reports the spectral radius of.
  Loaded l = load("impulse_1N_noisefree.yaml", "ctms");
  auto* c = dynamic_cast<controllers::KfmpcController*>(l.cc.controller.get());
  ASSERT_NE(c, nullptr);
  const control::KfmpcDesign& d = c->design();
  const control::StateSpace& plant = l.cc.context.plant;
  const double T = 0.01;
  const control::DiscreteSystem zoh = control::zoh_discretize(plant.A, plant.B, T);
  const Eigen::MatrixXd Cm = l.cc.context.output_matrix;
  const Eigen::Index ns = d.S.cols();
  const Eigen::MatrixXd KS = d.mpc.K * d.S, Bs = d.S.transpose() * d.model.B;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(4 + ns + 1, 4 + ns + 1);
  L.block(0, 0, 4, 4) = zoh.Ad;
  L.block(0, 4, 4, ns) = -T * zoh.Bd * KS;
  L.block(0, 4 + ns, 4, 1) = zoh.Bd;
  L.block(4, 0, ns, 4) = d.Gamma_f * Cm;
  L.block(4, 4, ns, ns) = d.Phi_f * (Eigen::MatrixXd::Identity(ns, ns) - T * Bs * KS);
  L.block(4 + ns, 4, 1, ns) = -T * KS;
  L(4 + ns, 4 + ns) = 1.0;
  c->reset();
  Eigen::Vector4d x(0.01, 0.0, 0.02, 0.0);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(4 + ns + 1);
  z.head(4) = x;
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd y = Cm * x;
    StepInput in;
    in.y = y.data();
    in.num_outputs = 2;
    double u = 0.0;
    ASSERT_EQ(c->compute(in, u), StepStatus::ok);
    x = zoh.Ad * x + zoh.Bd * u;
    z = L * z;
    ASSERT_LT((x - z.head(4)).norm(), 1e-9 * (1 + x.norm())) << k;
    ASSERT_NEAR(u, z(4 + ns), 1e-9 * (1 + std::abs(u))) << k;
  }
  EXPECT_LT(x.norm(), 0.01);  // and it converges
}

TEST(KfmpcController, DefaultsAreEchoedAndBadBlocksRejected) {
  const Loaded l = load("impulse_1N.yaml", "paper");
  EXPECT_DOUBLE_EQ(l.cc.resolved_block["laguerre"]["p"].as<double>(), 6.0);
  EXPECT_DOUBLE_EQ(l.cc.resolved_block["weighting"]["alpha"].as<double>(), 2.0);
  EXPECT_DOUBLE_EQ(l.cc.resolved_block["estimator"]["R2"].as<double>(), 0.0025);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.outputs=[x_dot]"}).find("controllers.kfmpc.outputs"),
            std::string::npos);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.laguerre.p=0"}).find("controllers.kfmpc.laguerre.p"),
            std::string::npos);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.laguerre.N=40"}).find("laguerre.N"), std::string::npos);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.extra=1"}).find("extra"), std::string::npos);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.constraints.enabled=true"}).find("constraints"),
            std::string::npos);
  EXPECT_NE(config_error("paper", {"controllers.kfmpc.constraints={enabled: true, u_max: 1, points_s: [5]}"})
                .find("points_s"),
            std::string::npos);
  // An impossible design is bad input too, with the reason: eq. 20 has no process noise for the filter.
  const std::string e = config_error("paper", {"controllers.kfmpc.estimator.disturbance_model=deterministic"});
  EXPECT_NE(e.find("design failed"), std::string::npos) << e;
  EXPECT_NE(e.find("regularization"), std::string::npos) << e;
}

TEST(KfmpcController, OutputsWithoutXWarnThatTheCartIsNotRegulated) {
  const Loaded l = load("impulse_1N.yaml", "paper", {"controllers.kfmpc.outputs=[theta]", "controllers.kfmpc.q1=1000"});
  const DesignReport r = l.cc.controller->design_report();
  bool lost = false, ignored = false;
  for (const auto& w : r.warnings) {
    lost = lost || w.find("cannot regulate") != std::string::npos;
    ignored = ignored || w.find("reference is ignored") != std::string::npos;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(ignored);
  EXPECT_EQ(test::design_json(l.cc)["rank_report"]["plant_directions_lost"].get<int>(), 1);
}

TEST(KfmpcController, IdealFullStateRunsTheRegulatorAlone) {
  Loaded l = load("impulse_1N_noisefree.yaml", "paper", {"controllers.kfmpc.ideal_full_state=true"});
  const sim::RunResult r = run(l);
  EXPECT_EQ(r.failure, sim::FailureReason::none);
  EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05);
  const nlohmann::json j = test::design_json(l.cc);
  for (const auto& pole : j["closed_loop_poles"]) EXPECT_LT(pole[0].get<double>(), 0.0);
  ASSERT_EQ(j["closed_loop_poles"].size(), 5u);  // plant + integrator: the augmented loop on the plant subspace
}
