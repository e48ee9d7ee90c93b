#pragma once
// LTI helpers: zero-order-hold discretization, feedback interconnection, ranks.
#include <Eigen/Dense>

#include "control/linear_model.hpp"

namespace ipbench::control {

/// Exact zero-order-hold discretization of x' = A x + B u over period dt_s: returns Ad = e^{A dt}
/// and Bd = int_0^dt e^{A s} ds B, from the exponential of the block matrix [[A, B], [0, 0]] dt.
struct DiscreteSystem {
  Eigen::MatrixXd Ad, Bd;
};
DiscreteSystem zoh_discretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt_s);

/// Continuous system matrix from a discrete transition: A = log(Ad) / dt (principal matrix logarithm).
Eigen::MatrixXd continuous_from_discrete(const Eigen::MatrixXd& Ad, double dt_s);

/// Negative-feedback-free interconnection of a plant (D must be 0) with a controller u = Cc xc + Dc y,
/// xc' = Ac xc + Bc y: returns the closed-loop A over [x; xc].
Eigen::MatrixXd closed_loop_matrix(const StateSpace& plant, const StateSpace& controller);

/// The same loop run digitally: the plant under a zero-order hold of period dt_s and the controller discretized
/// with y held over each period (xc[k+1] = Acd xc[k] + Bcd y[k], u[k] = Cc xc[k] + Dc y[k]); returns the discrete
/// closed-loop matrix over [x; xc]. Its spectral radius < 1 means the sampled loop is stable.
Eigen::MatrixXd sampled_closed_loop_matrix(const StateSpace& plant, const StateSpace& controller, double dt_s);

/// Largest eigenvalue modulus.
double spectral_radius(const Eigen::MatrixXd& M);

/// Eigenvalues of a real square matrix, sorted by real part then imaginary part.
Eigen::VectorXcd sorted_eigenvalues(const Eigen::MatrixXd& M);

/// Rank of the controllability matrix [B, AB, ..., A^{n-1}B] (SVD, relative tolerance).
int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rel_tol = 1e-9);
/// Rank of the observability matrix (dual of controllability_rank).
int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double rel_tol = 1e-9);

}  // namespace ipbench::control
