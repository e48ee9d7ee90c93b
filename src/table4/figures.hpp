#pragma once
// The paper's figures (2, 5, 6, 7, 8, 9) as PNG, drawn with MathGL from runs of the same code as the tables.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "sim/simulation.hpp"

namespace ipbench::table4 {

struct FigureInputs {
  std::string preset;
  std::vector<std::string> controllers;
  std::vector<double> forces_N;   ///< Fig. 7 pulse amplitudes
  /// Writes one figure (file name, PNG bytes), e.g. into an outputs::OutputFolder; throws IoError on a write failure.
  std::function<void(const std::string& file_name, const std::string& png)> write;
  /// Runs controller c on the base scenario with --set style overrides.
  std::function<sim::RunResult(const std::string& c, const std::vector<std::string>& sets)> simulate;
  /// Runs the uncontrolled plant (u = 0) on the base scenario with overrides.
  std::function<sim::RunResult(const std::vector<std::string>& sets)> simulate_open_loop;
  ControllerContext context;      ///< the design model and measured outputs
  std::function<DesignReport(const std::string& c)> design;
};

/// A closed-loop run a figure draws: a controller on the base scenario with --set style overrides.
struct FigureRun {
  std::string controller;
  std::vector<std::string> sets;
};
/// Every closed-loop run write_figures() asks in.simulate for, so a caller can compute them beforehand (in
/// isolated workers, in parallel) and answer from those.
std::vector<FigureRun> figure_runs(const std::vector<std::string>& controllers, const std::vector<double>& forces_N);

/// Draws fig2_open_loop.png, fig5_states.png, fig6_control.png, fig7_forces.png, fig8_poles.png and
/// fig9_bode.png in memory and hands each to in.write: no library writes a file, so a full disk is our IoError.
void write_figures(const FigureInputs& in);

}  // namespace ipbench::table4
