#pragma once
// The seed paper's Kalman-filter Laguerre MPC (KFMPC) as a design: augmented model (eqs. 14-18, 20, 23),
// Laguerre MPC gain (eqs. 25-33), Kalman gain from the filter Riccati equation (eqs. 35-36, eq. 34 with its sign
// fixed), the controller as an LTI system (eqs. 37-38), a structural (rank) report, and the matrices of the exact
// zero-order-hold implementation. Eigen + SLICOT only.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "control/laguerre.hpp"
#include "control/linear_model.hpp"
#include "control/riccati.hpp"

namespace ipbench::control {

/// How the cart force F enters the augmented model: constant (eq. 19-20: dF/dt = 0, no disturbance term) or the
/// integral of white noise (eq. 21-23: dF/dt = eps enters through G = [B_d; 0]).
enum class DisturbanceModel { deterministic, stochastic };

/// Augmented model x_a = [dx_m/dt; y] with input du/dt (eqs. 16-18, 23): A = [[A_m, 0], [C_m, 0]],
/// B = [B_m; 0], C = [0, I_q], G = [B_d; 0] (stochastic form) or n x 0 (deterministic form).
struct AugmentedModel {
  Eigen::MatrixXd A, B, C, G;
  int plant_states = 0;  ///< n1
  int outputs = 0;       ///< q
  int states() const { return static_cast<int>(A.rows()); }
};
AugmentedModel augment_plant(const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm, const Eigen::MatrixXd& Cm,
                             const Eigen::MatrixXd& Bd, DisturbanceModel form);

/// Modes of the augmented model that feedback or the estimator cannot move, and what they mean on the plant.
struct StructureReport {
  int states = 0;                        ///< n = n1 + q
  int controllability_rank = 0;          ///< of (A, B)
  int observability_rank = 0;            ///< of (A, C)
  int noise_controllability_rank = 0;    ///< of (A, W^{1/2}), W the estimator's process-noise covariance
  Eigen::VectorXcd uncontrollable_modes; ///< eigenvalues of A on the complement of the controllable subspace
  Eigen::MatrixXd uncontrollable_directions;  ///< n x k orthonormal W_c: x_u = W_c^T x_a evolves on its own
  /// ||W_c^T [[A_m, B_m], [C_m, 0]]||: zero when x_u is identically zero on the real plant
  /// (x_a = [A_m x_m + B_m u; C_m x_m] for every x_m, u), i.e. the mode is an artefact of augmentation.
  double uncontrollable_plant_residual = 0.0;
  Eigen::VectorXcd unobservable_modes;   ///< eigenvalues of A on the unobservable subspace
  Eigen::MatrixXd unobservable_directions;
  Eigen::VectorXcd noise_uncontrollable_modes;  ///< modes the process noise never reaches
  /// Dimension of the plant states (x_m, u) the augmented state cannot represent (nullity of [[A_m, B_m], [C_m, 0]]);
  /// 1 when y = theta: a shift of the cart position is invisible in x_a.
  int plant_directions_lost = 0;
  /// Dimension of the plant-consistent subspace S = range [[A_m, B_m, B_d], [C_m, 0, 0]]: every augmented state the
  /// plant can produce (with any force F) lies in S, which is A-invariant and contains B and G.
  int consistent_dimension = 0;
  std::vector<std::string> warnings;     ///< one sentence per immovable mode, with its value
};

/// Options of a KFMPC design (weights of the paper's Table 3 and the Laguerre parameters).
struct KfmpcOptions {
  LaguerreMpcOptions mpc;                ///< networks, T_p, Q1 (n x n), R1, weighting
  Eigen::MatrixXd Q2;                    ///< intensity of eps = dF/dt, G's columns x G's columns [N^2/s]
  Eigen::MatrixXd R2;                    ///< measurement-noise intensity, q x q
  double regularization = 0.0;           ///< eps_r: the estimator uses G Q2 G^T + eps_r S S^T (see docs/kfmpc.md)
  DisturbanceModel disturbance = DisturbanceModel::stochastic;
  double control_period_s = 0.01;        ///< period of the sampled implementation
};

/// The design and every number needed to check or recompute it.
struct KfmpcDesign {
  AugmentedModel model;
  LaguerreMpcDesign mpc;                 ///< K_mpc, Omega, Psi, quadrature and conditioning figures
  /// n x s orthonormal basis of the plant-consistent subspace (StructureReport::consistent_dimension). The filter
  /// is designed on it, so the estimate never leaves it: a direction the plant cannot produce (w^T x_a = 0 with
  /// y = [x, theta]) is neither excited nor fed back.
  Eigen::MatrixXd S;
  Eigen::MatrixXd Kf;                    ///< n x q Kalman gain, eq. 35 (= S K_s)
  Eigen::MatrixXd Pi;                    ///< FARE solution, eq. 36 (= S Pi_s S^T)
  Eigen::MatrixXd process_noise;         ///< W = G Q2 G^T + eps_r S S^T used in the FARE
  double fare_residual = 0.0;            ///< ||A Pi + Pi A^T + W - Pi C^T R2^-1 C Pi||_F / max(1, ||W||_F)
  StructureReport structure;
  /// Controller from y (q) to u (m), minimal realization with states [x_hat_s = S^T x_hat; u]: eq. 38 on S followed
  /// by the integrator u = int du/dt: A_c = [[S^T (A - B K - K_f C) S, 0], [-K S, 0]], B_c = [S^T K_f; 0],
  /// C_c = [0, I], D_c = 0. Equals eq. 38 when S is the whole space.
  StateSpace controller;
  Eigen::VectorXcd augmented_loop_poles; ///< eig(A - B K_mpc)
  Eigen::VectorXcd estimator_poles;      ///< eig(A - K_f C)
  Eigen::VectorXcd plant_loop_poles;     ///< plant (A_m, B_m, C_m) closed with `controller`, continuous time
  // Sampled implementation in the coordinates x_hat_s = S^T x_hat: at each tick du/dt = -K (S x_hat_s - x_ref),
  // u += T du/dt, x_hat_s += S^T B (u - u_prev), then x_hat_s <- Phi_f x_hat_s + Gamma_f y (y held over the period:
  // the exact zero-order-hold discretization of the continuous filter).
  Eigen::MatrixXd Phi_f, Gamma_f;        ///< e^{A_f T}, int_0^T e^{A_f s} ds S^T K_f, A_f = S^T (A - K_f C) S
  Eigen::VectorXcd sampled_loop_poles;   ///< eigenvalues z of the ZOH plant closed with the sampled controller
  double sampled_spectral_radius = 0.0;  ///< max |z|: < 1 means the implemented loop is stable
  std::vector<std::string> warnings;
};

/// Designs the KFMPC for a plant x_m' = A_m x_m + B_m u + B_d F, y = C_m x_m. Throws DesignError (values printed)
/// when the problem has no solution: e.g. the FARE has no stabilizing solution because the process noise misses
/// an imaginary-axis mode and no regularization was given.
KfmpcDesign design_kfmpc(const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm, const Eigen::MatrixXd& Cm,
                         const Eigen::MatrixXd& Bd, const KfmpcOptions& options);

/// Structural analysis of an augmented model; W is the estimator's process-noise covariance (n x n).
StructureReport analyse_structure(const AugmentedModel& model, const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm,
                                  const Eigen::MatrixXd& Cm, const Eigen::MatrixXd& W);

/// Kalman gain for x' = A x + w, y = C x + v, E[w w^T] = W, E[v v^T] = R2, designed on the observable subspace
/// (so unobservable modes stay where they are instead of making the FARE unsolvable). Pi is n x n.
struct ObservableKalman {
  Eigen::MatrixXd K, Pi;
  double residual = 0.0;  ///< relative residual of the reduced FARE
};
ObservableKalman design_kalman_observable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& W,
                                          const Eigen::MatrixXd& R2);

/// Constraint rows of the Laguerre parameters (Wang 2009, ch. 7-8): for each time tau in points_s and input j,
/// rate row e^{alpha tau} L_j(tau)^T (du_j/dt(t_i + tau) = row eta: with exponential weighting the Laguerre
/// functions describe e^{-alpha tau} du/dt, so the control itself carries e^{alpha tau}) and amplitude row
/// T L_j(0)^T + int_0^tau e^{alpha s} L_j(s)^T ds (u_j(t_i + tau) = u_j(t_{i-1}) + row eta, the first sample held
/// for the period T). Rows ordered by point, then input.
struct LaguerreConstraintRows {
  Eigen::MatrixXd rate;       ///< (points x m) x sum N
  Eigen::MatrixXd amplitude;  ///< (points x m) x sum N
};
LaguerreConstraintRows laguerre_constraint_rows(const std::vector<LaguerreNetwork>& nets, double period_s,
                                                const std::vector<double>& points_s, double alpha = 0.0);

}  // namespace ipbench::control
