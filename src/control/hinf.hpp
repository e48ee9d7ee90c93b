#pragma once
// H-infinity output-feedback synthesis (SLICOT SB10FD, gamma iteration) and the H-infinity norm of a stable
// LTI system (SLICOT AB13DD). Eigen + SLICOT only.
#include <Eigen/Dense>

#include "control/linear_model.hpp"
#include "control/riccati.hpp"

namespace ipbench::control {

/// Generalized plant P for the lower linear fractional transformation with a controller u = K(s) y:
///   x' = A x + B1 w + B2 u,   z = C1 x + D11 w + D12 u,   y = C2 x + D21 w + D22 u.
struct GeneralizedPlant {
  Eigen::MatrixXd A, B1, B2, C1, C2, D11, D12, D21, D22;
  int states() const { return static_cast<int>(A.rows()); }
  int exogenous_inputs() const { return static_cast<int>(B1.cols()); }
  int control_inputs() const { return static_cast<int>(B2.cols()); }
  int performance_outputs() const { return static_cast<int>(C1.rows()); }
  int measurements() const { return static_cast<int>(C2.rows()); }
  /// Throws DesignError unless the blocks have consistent sizes (n x n, n x m1, ...) and finite entries.
  void validate(const char* who) const;
};

/// The closed loop of P with u = K y (positive feedback, as SLICOT and MATLAB's hinfsyn write K) from w to z.
/// Throws DesignError if I - D22 DK is singular.
StateSpace lower_lft(const GeneralizedPlant& P, const StateSpace& K);

/// One central H-infinity controller for a given gamma.
struct HinfController {
  StateSpace K;            ///< u = K(s) y, same order as the plant
  double gamma = 0.0;      ///< the gamma it was synthesized for
  Eigen::Vector4d rcond;   ///< SB10FD's RCOND: control / measurement transformations, X / Y Riccati equations
};

/// Why a gamma was rejected (or not).
enum class HinfStatus : int {
  ok = 0,
  gamma_too_small,  ///< SB10FD INFO 6-9 (no admissible controller / Riccati failed), or the loop is not stable
  structural,       ///< SB10FD INFO 1-5: an assumption (A1)-(A4) of the problem fails for every gamma
};

/// SB10FD (modified Glover-Doyle 1988 formulas) for one gamma. Returns the status; on ok fills `out`.
/// Throws DesignError on inconsistent sizes. SB10FD requires D12 of full column rank and D21 of full row rank,
/// [A - jwI, B2; C1, D12] of full column rank and [A - jwI, B1; C2, D21] of full row rank for all w.
HinfStatus hinf_synthesize(const GeneralizedPlant& P, double gamma, HinfController& out, int* info = nullptr);

/// Result of the gamma iteration.
struct HinfDesign {
  HinfController controller;       ///< synthesized at gamma = (1 + margin) gamma_opt
  double gamma_opt = 0.0;          ///< smallest feasible gamma found by bisection (within rel_tol)
  double gamma_infeasible = 0.0;   ///< largest gamma found infeasible (gamma_opt / gamma_infeasible - 1 <= rel_tol)
  double achieved_norm = 0.0;      ///< ||T_zw||_inf of the closed loop with the delivered controller (AB13DD)
  int iterations = 0;              ///< SB10FD calls
  Eigen::VectorXcd closed_loop_poles;  ///< of lower_lft(P, K)
};

/// Gamma iteration: brackets the optimal gamma (doubling from gamma_start), bisects to rel_tol and synthesizes
/// the delivered controller at (1 + margin) gamma_opt. A gamma is feasible when SB10FD succeeds, the closed loop
/// is internally stable and its H-infinity norm does not exceed gamma. Throws DesignError on a structural failure
/// or when no feasible gamma is found below gamma_max.
HinfDesign hinf_gamma_iteration(const GeneralizedPlant& P, double margin = 0.1, double rel_tol = 1e-3,
                                double gamma_start = 1.0, double gamma_max = 1e12);

/// H-infinity norm of a continuous LTI system: the peak over frequency of the largest singular value of
/// C (jw I - A)^-1 B + D (SLICOT AB13DD, Bruinsma-Steinbuch). `stable` false (and value +inf) when A has an
/// eigenvalue with real part >= 0: the L-infinity norm is then no H-infinity norm.
struct HinfNorm {
  double value = 0.0;
  double peak_frequency_rad_s = 0.0;  ///< +inf when the peak is at infinite frequency
  bool stable = true;
};
HinfNorm hinf_norm(const StateSpace& sys, double tol = 1e-10);

/// The closed loop of a plant (x' = A x + B (u + F), y = C x, D = 0) and a controller u = Cc xc + Dc y,
/// xc' = Ac xc + Bc y, from a force F entering like u to plant state number `state` (2: theta).
StateSpace disturbance_to_state(const StateSpace& plant, const StateSpace& controller, int state);

}  // namespace ipbench::control
