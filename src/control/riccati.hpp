#pragma once
// Algebraic Riccati equations through SLICOT (SB02MD, Schur method), and the gains built on them.
#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace ipbench::control {

/// Thrown at design time when a design problem has no solution; the message prints the values involved.
class DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Stabilizing solution of the continuous algebraic Riccati equation
/// A^T X + X A - X B R^{-1} B^T X + Q = 0, with diagnostics.
struct CareSolution {
  Eigen::MatrixXd X;                      ///< symmetric solution
  Eigen::VectorXcd closed_loop_poles;     ///< eigenvalues of A - B R^{-1} B^T X
  double rcond = 0.0;                     ///< SLICOT's reciprocal condition estimate of the solve
  double residual = 0.0;                  ///< ||A^T X + X A - X B R^-1 B^T X + Q||_F / max(1, ||Q||_F)
};

/// Solves the CARE with SLICOT SB02MD. Throws DesignError (with the matrices printed) if
/// (A, B) is not stabilizable or (Q, A) has unobservable modes on the imaginary axis.
CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R);

/// Residual ||A^T X + X A - X B R^{-1} B^T X + Q||_F (absolute), for tests and reports.
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X);

/// Continuous LQR: K = R^{-1} B^T X minimizing int x^T Q x + u^T R u; u = -K x.
struct LqrDesign {
  Eigen::MatrixXd K;            ///< m x n state-feedback gain
  CareSolution care;
};
LqrDesign design_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R);

/// Steady-state continuous Kalman filter for x' = A x + G w, y = C x + v, E[w w^T] = Qw delta, E[v v^T] = Rv delta.
/// Solves the filter ARE A P + P A^T + G Qw G^T - P C^T Rv^{-1} C P = 0 (dual CARE) and returns L = P C^T Rv^{-1}.
struct KalmanDesign {
  Eigen::MatrixXd L;            ///< n x q estimator gain
  CareSolution fare;            ///< X holds P; closed_loop_poles are eig(A - L C)
};
KalmanDesign design_kalman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& Qw, const Eigen::MatrixXd& Rv);

}  // namespace ipbench::control
