// KFMPC costs (issue 3 targets: design under 5 ms at the defaults, online step under 100 ns unconstrained and
// under 2 us constrained). The online step is KfmpcController::compute() fed a fixed, recorded measurement
// sequence (a 0.5 Hz oscillation of x and theta), so the estimator and the QP see varying data.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "control/kfmpc.hpp"
#include "controllers/kfmpc/kfmpc.hpp"
#include "host/catalog.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

// impulse_1N with kfmpc only, prepared (kfmpc configured once).
engine::Experiment setup(const std::string& preset, std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.controllers = {"kfmpc"};
  o.set = std::move(sets);
  return host::load_experiment(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
}

// The control-layer design alone (augmented model, Laguerre gain, FARE, LTI form, ZOH matrices, sampled poles).
void BM_KfmpcDesign(benchmark::State& state, const std::string& preset) {
  const engine::Experiment ex = setup(preset);
  const engine::ConfiguredController& cc = ex.controller(0);
  const ControllerContext& context = ex.context();
  const auto* k = dynamic_cast<const controllers::KfmpcController*>(cc.controller.get());
  control::KfmpcOptions o;
  const control::KfmpcDesign& ref = k->design();
  o.mpc.networks = {control::laguerre_network(6.0, 8)};
  o.mpc.horizon_s = 2.0;
  o.mpc.Q = 1000.0 * ref.model.C.transpose() * ref.model.C;
  o.mpc.R = Eigen::VectorXd::Ones(1);
  o.mpc.alpha = preset == "ctms" ? 6.0 : 2.0;
  o.Q2 = Eigen::MatrixXd::Constant(1, 1, 1e5);
  o.R2 = 0.0025 * Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd Cm = context.output_matrix;
  for (auto _ : state) {
    control::KfmpcDesign d = control::design_kfmpc(context.plant.A, context.plant.B, Cm, context.plant.B, o);
    benchmark::DoNotOptimize(d.mpc.K.data());
  }
  state.counters["quadrature_intervals"] = ref.mpc.quadrature_intervals;
}
void BM_KfmpcDesign_Paper(benchmark::State& state) { BM_KfmpcDesign(state, "paper"); }
void BM_KfmpcDesign_Ctms(benchmark::State& state) { BM_KfmpcDesign(state, "ctms"); }

// What `ipbench run` pays per controller: YAML defaults, design, online matrices.
void BM_KfmpcConfigure_Ctms(benchmark::State& state) {
  const engine::Experiment ex = setup("ctms");
  for (auto _ : state) {
    engine::ConfiguredController cc = ex.configure(ex.scenario().controllers.front());
    benchmark::DoNotOptimize(cc.controller.get());
  }
}

void BM_KfmpcStep(benchmark::State& state, const std::string& preset, std::vector<std::string> sets) {
  engine::Experiment ex = setup(preset, std::move(sets));
  Controller& c = *ex.controller(0).controller;
  std::vector<double> y(2 * 1000);
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.01 * k;
    y[2 * k] = 0.05 * std::sin(2 * M_PI * 0.5 * t);
    y[2 * k + 1] = 0.02 * std::sin(2 * M_PI * 0.5 * t + 1.0);
  }
  // A reference preview when the scenario asks for one: a slow sine over the samples the context announces.
  std::vector<double> preview(static_cast<std::size_t>(ex.context().x_ref_preview_samples));
  for (std::size_t k = 0; k < preview.size(); ++k) preview[k] = 0.1 * std::sin(2 * M_PI * 0.05 * 0.01 * k);
  c.reset();
  StepInput in;
  in.num_outputs = 2;
  if (!preview.empty()) in.x_ref_preview_m = preview.data();
  int k = 0;
  double u = 0.0;
  for (auto _ : state) {
    in.y = &y[2 * k];
    benchmark::DoNotOptimize(c.compute(in, u));
    benchmark::DoNotOptimize(u);
    if (++k == 1000) k = 0;
  }
  if (const auto* kf = dynamic_cast<const controllers::KfmpcController*>(&c); kf && kf->constrained()) {
    const auto& q = kf->qp_statistics();
    state.counters["active_fraction"] = static_cast<double>(q.constrained_samples) / std::max(1L, q.samples);
    state.counters["sweeps_per_step"] = static_cast<double>(q.iterations) / std::max(1L, q.samples);
  }
}
void BM_KfmpcStep_Unconstrained(benchmark::State& state) { BM_KfmpcStep(state, "ctms", {}); }
// Bounds at the first sample only (the default constraint times): du/dt is clipped by a 2-row QP.
void BM_KfmpcStep_ConstrainedFirstSample(benchmark::State& state) {
  BM_KfmpcStep(state, "ctms", {"controllers.kfmpc.constraints={enabled: true, u_max: 0.3, du_max_per_s: 5}"});
}
// Bounds at 0, 0.1, 0.2, 0.4 s: a 14-row QP, active on most samples here (the worst case of the three).
void BM_KfmpcStep_ConstrainedFourPoints(benchmark::State& state) {
  BM_KfmpcStep(state, "ctms",
               {"controllers.kfmpc.constraints={enabled: true, u_max: 0.3, du_max_per_s: 5, points_s: [0, 0.1, 0.2, 0.4]}"});
}

// Reference preview over the 2 s horizon (201 samples): eta gains G r_s, du/dt gains k_preview^T r_s.
void BM_KfmpcStep_Preview(benchmark::State& state) {
  BM_KfmpcStep(state, "ctms", {"control.reference_preview_s=2", "controllers.kfmpc.reference_preview=true"});
}

BENCHMARK(BM_KfmpcDesign_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KfmpcDesign_Ctms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KfmpcConfigure_Ctms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KfmpcStep_Unconstrained);
BENCHMARK(BM_KfmpcStep_ConstrainedFirstSample);
BENCHMARK(BM_KfmpcStep_ConstrainedFourPoints);
BENCHMARK(BM_KfmpcStep_Preview);

}  // namespace

BENCHMARK_MAIN();
