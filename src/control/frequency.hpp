#pragma once
// Frequency responses and stability margins of LTI loops.
#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "control/linear_model.hpp"

namespace ipbench::control {

/// G(j omega) = C (j omega I - A)^{-1} B + D at one frequency [rad/s].
Eigen::MatrixXcd frequency_response(const StateSpace& sys, double omega_rad_s);

/// Classical margins of the loop broken at the plant input: L(s) = -K(s) P(s), P from u to the controller's
/// input y, K from y to u (single input). Computed on a log grid with crossings refined by bisection.
struct LoopMargins {
  double gain_margin_dB = 0.0;        ///< 20 log10(1/|L|) at the phase crossover nearest 0 dB; +inf if none
  double gain_margin_freq_rad_s = 0.0;
  double phase_margin_deg = 0.0;      ///< smallest |180 + arg L| over gain crossovers (wrapped); +inf if none
  double phase_margin_freq_rad_s = 0.0;
};
LoopMargins loop_margins(const StateSpace& plant_u_to_y, const StateSpace& controller_y_to_u,
                         double omega_min_rad_s = 1e-3, double omega_max_rad_s = 1e3, int points = 4000);

/// Log-spaced frequencies [rad/s].
std::vector<double> log_frequencies(double omega_min_rad_s, double omega_max_rad_s, int points);

/// The closed loop of plant and controller as an LTI system from an extra plant input (columns of Bw, entering
/// the plant state) to plant states picked by Cz: x' = A x + B u + Bw w, y = C x, u = K(s) y.
StateSpace closed_loop_system(const StateSpace& plant, const StateSpace& controller, const Eigen::MatrixXd& Bw,
                              const Eigen::MatrixXd& Cz);

}  // namespace ipbench::control
