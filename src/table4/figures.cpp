#include "table4/figures.hpp"

#include <fmt/format.h>
#include <mgl2/mgl.h>


#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/frequency.hpp"
#include "control/lti.hpp"
#include "engine/experiment.hpp"
#include "plot/plot.hpp"

namespace ipbench::table4 {
using ipbench::plot::Series;
using ipbench::plot::panel;
using ipbench::plot::png_from_rgb;
namespace {

// Column c of a trace, every `every` rows.
Series column(const sim::RunResult& r, size_t c, const std::string& label, size_t every = 5) {
  Series s;
  s.label = label;
  const size_t cols = r.columns.size();
  for (size_t k = 0; k < r.rows; k += every) {
    s.x.push_back(r.data[k * cols]);
    s.y.push_back(r.data[k * cols + c]);
  }
  return s;
}

// The picture from MathGL's memory, encoded and written by our code: MathGL's own WritePNG aborts the process
// through libpng when the disk is full.
void save(mglGraph& gr, const FigureInputs& in, const std::string& name) {
  in.write(name, png_from_rgb(gr.GetRGB(), gr.GetWidth(), gr.GetHeight()));
}

const size_t kX = 1, kXd = 2, kTh = 3, kThd = 4, kU = 5;

}  // namespace

namespace {

// Fig. 7 shows KFMPC, or the first controller when KFMPC is not in the table.
std::string fig7_controller(const std::vector<std::string>& controllers) {
  return std::find(controllers.begin(), controllers.end(), "kfmpc") != controllers.end() ? "kfmpc" : controllers.front();
}

std::vector<std::string> fig7_sets(double force_N) {
  return {fmt::format("disturbances=[{{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: {}}}]", force_N)};
}

}  // namespace

std::vector<FigureRun> figure_runs(const std::vector<std::string>& controllers, const std::vector<double>& forces_N) {
  std::vector<FigureRun> runs;
  for (const auto& c : controllers) runs.push_back({c, {}});
  if (controllers.empty()) return runs;
  for (double f : forces_N) runs.push_back({fig7_controller(controllers), fig7_sets(f)});
  return runs;
}

void write_figures(const FigureInputs& in) {
  const std::string pre = fmt::format(" (preset {})", in.preset);

  {  // Fig. 2: open loop under the 1 N pulse.
    const sim::RunResult r = in.simulate_open_loop({"sensors.noise_percent=0", "failure.max_abs_theta_rad=1.5"});
    mglGraph gr(0, 1200, 800);
    const char* names[4] = {"a: AP, pole angle", "b: AV, angular velocity", "c: CP, cart position", "d: CV, cart velocity"};
    const char* units[4] = {"theta [rad]", "theta dot [rad/s]", "x [m]", "x dot [m/s]"};
    const size_t cols[4] = {kTh, kThd, kX, kXd};
    for (int i = 0; i < 4; ++i) {
      gr.SubPlot(2, 2, i);
      panel(gr, {column(r, cols[i], "open loop")}, std::string("Fig. 2") + names[i], "t [s]", units[i], false);
    }
    save(gr, in, "fig2_open_loop.png");
  }

  std::vector<sim::RunResult> runs;
  for (const auto& c : in.controllers) runs.push_back(in.simulate(c, {}));
  {  // Fig. 5: states, all controllers.
    mglGraph gr(0, 1400, 900);
    const char* names[4] = {"a: AP", "b: AV", "c: CP", "d: CV"};
    const char* units[4] = {"theta [rad]", "theta dot [rad/s]", "x [m]", "x dot [m/s]"};
    const size_t cols[4] = {kTh, kThd, kX, kXd};
    for (int i = 0; i < 4; ++i) {
      std::vector<Series> s;
      for (size_t k = 0; k < runs.size(); ++k) s.push_back(column(runs[k], cols[i], in.controllers[k]));
      gr.SubPlot(2, 2, i);
      panel(gr, s, std::string("Fig. 5") + names[i] + pre, "t [s]", units[i], i == 0);
    }
    save(gr, in, "fig5_states.png");
  }
  {  // Fig. 6: control signal.
    mglGraph gr(0, 1200, 600);
    std::vector<Series> s;
    for (size_t k = 0; k < runs.size(); ++k) s.push_back(column(runs[k], kU, in.controllers[k]));
    panel(gr, s, (in.context.input_unit == "N" ? "Fig. 6: control force u(t)" : "Fig. 6: control input u(t)") + pre,
          "t [s]", "u [" + in.context.input_unit + "]", true);
    save(gr, in, "fig6_control.png");
  }
  {  // Fig. 7: KFMPC (or the first controller) under a range of pulse amplitudes.
    const std::string c = fig7_controller(in.controllers);
    std::vector<Series> ap, av;
    for (double f : in.forces_N) {
      const sim::RunResult r = in.simulate(c, fig7_sets(f));
      const std::string label = fmt::format("F = {:g} N{}", f, r.failure != sim::FailureReason::none ? " (failed)" : "");
      ap.push_back(column(r, kTh, label));
      av.push_back(column(r, kThd, label));
    }
    mglGraph gr(0, 1400, 600);
    gr.SubPlot(2, 1, 0);
    panel(gr, ap, "Fig. 7a: AP, " + c + ", 0.1 s pulses" + pre, "t [s]", "theta [rad]", true, false, "", -0.85);
    gr.SubPlot(2, 1, 1);
    panel(gr, av, "Fig. 7b: AV, " + c, "t [s]", "theta dot [rad/s]", false, false, "", -0.85);
    save(gr, in, "fig7_forces.png");
  }
  {  // Fig. 8: open- and closed-loop poles.
    mglGraph gr(0, 1400, 600);
    const Eigen::VectorXcd open = control::sorted_eigenvalues(in.context.plant.A);
    Series so;
    so.label = "open loop";
    for (Eigen::Index i = 0; i < open.size(); ++i) {
      so.x.push_back(open(i).real());
      so.y.push_back(open(i).imag());
    }
    gr.SubPlot(2, 1, 0);
    panel(gr, {so}, "Fig. 8a: open-loop poles" + pre, "Re [1/s]", "Im [1/s]", true, false, " x", -0.85);
    std::vector<Series> closed;
    for (const auto& c : in.controllers) {
      const DesignReport r = in.design(c);
      if (!r.state_space) continue;
      // A discrete controller's poles as their continuous equivalents ln(z) / T (the axes are in 1/s).
      const Eigen::VectorXcd cl = engine::closed_loop_poles(in.context, r).continuous_poles;
      Series s;
      s.label = c;
      for (Eigen::Index i = 0; i < cl.size(); ++i) {
        s.x.push_back(cl(i).real());
        s.y.push_back(cl(i).imag());
      }
      closed.push_back(s);
    }
    gr.SubPlot(2, 1, 1);
    panel(gr, closed, "Fig. 8b: closed-loop poles (linear controllers)", "Re [1/s]", "Im [1/s]", true, false, " x",
          -0.85);
    save(gr, in, "fig8_poles.png");
  }
  {  // Fig. 9: Bode magnitude and phase from F to theta, open loop and closed loop with KFMPC (or each linear one).
    const std::vector<double> w = control::log_frequencies(1e-2, 1e3, 400);
    const Eigen::MatrixXd Bw = in.context.plant.B;
    const Eigen::MatrixXd Cz = Eigen::RowVector4d(0, 0, 1, 0);
    std::vector<std::pair<std::string, control::StateSpace>> systems;
    control::StateSpace open = in.context.plant;
    open.C = Cz;
    open.D = Eigen::MatrixXd::Zero(1, 1);
    systems.emplace_back("open loop", open);
    for (const auto& c : in.controllers) {
      const DesignReport r = in.design(c);
      if (!r.state_space || r.time_base.discrete) continue;  // a continuous-time Bode plot
      const control::StateSpace p = engine::plant_seen_by(in.context, r);
      systems.emplace_back("with " + c, control::closed_loop_system(p, *r.state_space, Bw, Cz));
    }
    std::vector<Series> mag, phase;
    for (const auto& [label, sys] : systems) {
      Series m, ph;
      m.label = ph.label = label;
      double unwrap = 0, last = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        const std::complex<double> g = control::frequency_response(sys, w[i])(0, 0);
        double a = std::arg(g) * 180 / M_PI;
        if (i > 0) {
          while (a + unwrap - last > 180) unwrap -= 360;
          while (a + unwrap - last < -180) unwrap += 360;
        }
        last = a + unwrap;
        m.x.push_back(w[i]);
        m.y.push_back(20 * std::log10(std::abs(g)));
        ph.x.push_back(w[i]);
        ph.y.push_back(last);
      }
      mag.push_back(m);
      phase.push_back(ph);
    }
    mglGraph gr(0, 1400, 600);
    gr.SubPlot(2, 1, 0);
    panel(gr, mag, "Fig. 9: |theta / F|" + pre, "omega [rad/s]", "magnitude [dB]", true, true, "", -0.85);
    gr.SubPlot(2, 1, 1);
    panel(gr, phase, "Fig. 9: phase of theta / F", "omega [rad/s]", "phase [deg]", false, true, "", -0.85);
    save(gr, in, "fig9_bode.png");
  }
}

}  // namespace ipbench::table4
