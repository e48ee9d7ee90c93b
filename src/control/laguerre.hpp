#pragma once
// Continuous-time Laguerre-function MPC (Wang 2009, ch. 6 and 8; seed paper eqs. 25-33).
// Eigen only. The control derivative over the horizon is du/dt(t_i + tau) = L(tau)^T eta, one Laguerre network
// per input; eta minimizes J = eta^T Omega eta + 2 eta^T Psi x(t_i) (+ const), so du/dt(t_i) = -K x(t_i) with
// K = blkdiag(L_j(0)^T) Omega^-1 Psi (eq. 26).
#include <Eigen/Dense>
#include <vector>

namespace ipbench::control {

/// One input's Laguerre network (paper eqs. 27, 31, 32): generator A_p and initial vector L(0).
struct LaguerreNetwork {
  double p = 1.0;      ///< scaling pole [1/s], > 0
  int N = 1;           ///< number of Laguerre functions, >= 1
  Eigen::MatrixXd Ap;  ///< N x N, lower triangular: -p on the diagonal, -2p everywhere below [1/s]
  Eigen::VectorXd L0;  ///< L(0) = sqrt(2p) [1 ... 1]^T [1/sqrt(s)]
};

/// Builds the network; throws DesignError for p <= 0 or N < 1.
LaguerreNetwork laguerre_network(double p, int N);

/// L(t) = e^{A_p t} L(0), the N Laguerre functions at t_s >= 0 [1/sqrt(s)]; orthonormal on [0, inf).
Eigen::VectorXd laguerre_functions(const LaguerreNetwork& net, double t_s);

/// m x sum(N_j) block row matrix blkdiag(L_1(0)^T, ..., L_m(0)^T) of eq. 26.
Eigen::MatrixXd laguerre_initial_block(const std::vector<LaguerreNetwork>& nets);

/// phi(t)^T of eq. 30 (n x sum N_j): x(t_i + t) = e^{A t} x(t_i) + phi(t)^T eta. Solves, per input j,
/// A X - X A_p^T = -B_j L_j(t)^T + e^{A t} B_j L_j(0)^T by the triangular recursion
/// X(:,i) = (A + p I)^-1 (Y(:,i) - 2p sum_{k<i} X(:,k)), which needs A + p_j I invertible.
class LaguerrePrediction {
 public:
  /// Factors A + p_j I for every input; throws DesignError (values printed) if one is singular, i.e. when
  /// -p_j is (numerically) an eigenvalue of A.
  LaguerrePrediction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, std::vector<LaguerreNetwork> nets);
  /// phi(t)^T from e^{A t} and the Laguerre vectors L_j(t) (one per input), written into phiT (resized).
  void evaluate(const Eigen::MatrixXd& eAt, const std::vector<Eigen::VectorXd>& L_t, Eigen::MatrixXd& phiT) const;
  /// phi(t)^T, computing e^{A t} and L_j(t) with matrix exponentials (for tests and one-off use).
  Eigen::MatrixXd at(double t_s) const;
  const std::vector<LaguerreNetwork>& networks() const { return nets_; }
  int parameters() const { return total_; }  ///< sum of N_j: the length of eta
  /// Bound on how much the recursion amplifies rounding errors: max_j rho_j^(N_j - 1), rho_j the spectral radius of
  /// (A - p_j I)(A + p_j I)^-1 (>= 1 whenever A has a stable eigenvalue).
  double amplification() const;
  /// Smallest reciprocal condition estimate of the A + p_j I factorizations.
  double min_rcond() const { return min_rcond_; }

 private:
  Eigen::MatrixXd A_, B_;
  std::vector<LaguerreNetwork> nets_;
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> lu_;
  int total_ = 0;
  double min_rcond_ = 1.0;
};

/// How phi(t)^T is evaluated at the quadrature nodes.
enum class PredictionMethod {
  exponential,  ///< top-right block of e^{Z t}, Z = [[A, B L0_block], [0, blkdiag(A_p,j)^T]], advanced by products
  recursion     ///< eq. 30's triangular recursion (the paper's and Wang's way)
};

/// Options of one Laguerre MPC gain design.
struct LaguerreMpcOptions {
  std::vector<LaguerreNetwork> networks;  ///< one per input (per-input p and N)
  double horizon_s = 1.0;                 ///< prediction horizon T_p [s]
  Eigen::MatrixXd Q;                      ///< n x n state weight (symmetric PSD)
  Eigen::VectorXd R;                      ///< per-input weights r_j > 0: R_L = blkdiag(r_j I_{N_j}) (eq. 33)
  /// Exponential data weighting e^{-2 alpha t} (Wang ch. 8) [1/s]: the design runs on A - alpha I, which keeps
  /// e^{A t} bounded over long horizons when alpha exceeds the plant's largest unstable pole.
  double alpha = 0.0;
  /// Prescribed degree of stability beta [1/s] (Wang ch. 8): the LQR limit has closed-loop poles left of -beta.
  double beta = 0.0;
  /// With alpha + beta != 0, replace Q by Q + 2 (alpha + beta) P, P the Riccati solution of (A + beta I, B, Q, R)
  /// on the controllable subspace, so the gain still tends to that LQR gain (Wang ch. 8). false: plain
  /// exponential weighting, whose closed loop need not be stable.
  bool correct_weight = true;
  /// Composite Simpson rule with one Richardson extrapolation (composite Boole, O(h^6)): the step is halved from a
  /// first guess until the error estimate of K, |K(B_h) - K(B_2h)| / 63 relative, is below this (at least three
  /// grids), or max_intervals is reached.
  double quadrature_tol = 1e-6;
  PredictionMethod prediction = PredictionMethod::exponential;
  int max_intervals = 1 << 14;
};

/// A Laguerre MPC gain and the numbers that show how trustworthy it is.
struct LaguerreMpcDesign {
  Eigen::MatrixXd K;          ///< m x n: du/dt = -K x (eq. 26)
  Eigen::MatrixXd Omega;      ///< sum N x sum N, eq. 28 (of the weighted problem when alpha != 0), R_L included
  Eigen::MatrixXd Psi;        ///< sum N x n, eq. 28
  Eigen::MatrixXd L0_block;   ///< m x sum N, blkdiag(L_j(0)^T)
  Eigen::MatrixXd H;          ///< sum N x n: eta = -H x, H = Omega^-1 Psi (the unconstrained optimum)
  Eigen::MatrixXd A_design;   ///< A - alpha I, the matrix the prediction used
  Eigen::MatrixXd Q_design;   ///< Q + 2 (alpha + beta) P, or Q
  Eigen::MatrixXd P;          ///< Riccati solution used in the correction (n x n; empty when none was needed)
  Eigen::MatrixXd K_lqr;      ///< the LQR gain the design tends to, R^-1 B^T P (empty when alpha + beta = 0)
  double cond_Omega = 0.0;    ///< 2-norm condition number of Omega
  double quadrature_step_s = 0.0;
  int quadrature_intervals = 0;
  double quadrature_error_K = 0.0;      ///< relative error estimate of K (step halving of the Boole values)
  double quadrature_error_Omega = 0.0;  ///< relative error estimate of Omega - R_L
  double quadrature_error_Psi = 0.0;    ///< relative error estimate of Psi
  double min_rcond_A_plus_pI = 0.0;     ///< conditioning of the eq. 30 recursion (0 when A + p I is singular)
  bool eq30_applicable = true;          ///< false when A - alpha I + p_j I is singular (e.g. p = alpha, A has a pole at 0)
  double eq30_amplification = 0.0;      ///< LaguerrePrediction::amplification() (inf when not applicable)
  double eq30_discrepancy = 0.0;        ///< max relative difference recursion vs block exponential at T_p/4 ... T_p
  Eigen::VectorXcd closed_loop_poles;   ///< eig(A - B K), sorted
};

/// Designs K by eqs. 26-33 (with the ch. 8 weighting when asked). Throws DesignError with the values when
/// the sizes disagree, a weight is invalid, A - alpha I + p_j I is singular, Omega is not positive definite,
/// or the correction Riccati equation has no solution.
LaguerreMpcDesign design_laguerre_mpc(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const LaguerreMpcOptions& options);

/// Reference preview (our extension of Wang's tracking to a known future reference): the gain G (sum N x samples)
/// such that eta = -H x(t_i) + G r_s minimizes the design's cost (weighting e^{-2 alpha tau}, Q_design, R_L) for
/// the target x_r(tau) = ref_direction r(t_i + tau), where r_s holds r(t_i + k T_s), k = 0 .. samples - 1, and r is
/// linear between the samples and held after the last. Integrated by Simpson's rule, panels_per_sample panels per
/// sample interval, with phi(t)^T from the block exponential. When A ref_direction = 0 (an equilibrium direction,
/// like the cart position) the columns of G sum to H ref_direction: a constant preview is the regulator's x_ref.
/// Throws DesignError on inconsistent sizes or samples < 1.
Eigen::MatrixXd laguerre_reference_preview(const Eigen::MatrixXd& B, const LaguerreMpcOptions& options,
                                           const LaguerreMpcDesign& design, const Eigen::VectorXd& ref_direction,
                                           double sample_period_s, int samples, int panels_per_sample = 8);

/// Orthonormal basis (columns) of the controllable subspace of (A, B), built as an orthogonalized Krylov
/// staircase; a direction counts when its norm exceeds rel_tol * max(1, ||A||, ||B||).
Eigen::MatrixXd controllable_subspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rel_tol = 1e-9);

/// Orthonormal basis of the orthogonal complement of the column span of V (V orthonormal, n x r).
Eigen::MatrixXd orthogonal_complement(const Eigen::MatrixXd& V);

/// Riccati solution of A^T X + X A - X B R^-1 B^T X + Q = 0 on the controllable subspace V, and within it on the
/// part the cost sees (observable from Q^1/2): X = V O X_o O^T V^T with X_o the stabilizing CARE solution of the
/// reduced problem. Equals the ordinary stabilizing solution when (A, B) is controllable and (Q^1/2, A) observable.
/// Throws DesignError when the reduced problem has none.
struct ReducedCare {
  Eigen::MatrixXd X;                   ///< n x n
  Eigen::MatrixXd V;                   ///< n x r basis of the controllable subspace
  Eigen::VectorXcd uncontrollable;     ///< eigenvalues of A on the complement (no feedback moves them)
  double residual = 0.0;               ///< relative residual of the reduced CARE
};
ReducedCare solve_care_controllable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R);

}  // namespace ipbench::control
