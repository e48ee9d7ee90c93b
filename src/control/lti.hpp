#pragma once
// LTI helpers: zero-order-hold discretization, feedback interconnection, ranks, sliding surfaces, PSD matrices.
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

/// A plant (D = 0) under a zero-order hold of period dt_s with a controller that is already discrete at that
/// period (xc[k+1] = Ac xc[k] + Bc y[k], u[k] = Cc xc[k] + Dc y[k]): the discrete closed-loop matrix over [x; xc].
Eigen::MatrixXd discrete_closed_loop_matrix(const StateSpace& plant, const StateSpace& discrete_controller, double dt_s);

/// Largest eigenvalue modulus.
double spectral_radius(const Eigen::MatrixXd& M);

/// Eigenvalues of a real square matrix, sorted by real part then imaginary part.
Eigen::VectorXcd sorted_eigenvalues(const Eigen::MatrixXd& M);

/// Rank of the controllability matrix [B, AB, ..., A^{n-1}B] (SVD, relative tolerance).
int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rel_tol = 1e-9);
/// Rank of the observability matrix (dual of controllability_rank).
int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double rel_tol = 1e-9);

/// Poles as an n x 2 matrix of [re, im] rows (the form design reports print).
Eigen::MatrixXd poles_re_im(const Eigen::VectorXcd& poles);

/// Ackermann's formula for a sliding surface (Ackermann & Utkin, IEEE TAC 43(2), 1998): the row S =
/// e_n^T [B AB ... A^{n-1}B]^{-1} P(A), P(s) = prod_i (s - p_i) over the n - 1 given poles (closed under
/// conjugation). Then S B = 1 and the sliding motion x' = (I - B S) A x on S x = 0 has exactly those poles.
/// Throws DesignError if (A, B) is not controllable, B is not one column or the poles are not n - 1 conjugate pairs
/// and reals.
Eigen::RowVectorXd sliding_surface(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles);

/// Whether M is square, symmetric (Eigen's isApprox with its transpose) and positive semi-definite up to rounding:
/// smallest eigenvalue >= -rel_tol ||M||_F.
bool is_symmetric_psd(const Eigen::MatrixXd& M, double rel_tol = 1e-12);

/// Symmetric square root of a positive semi-definite matrix, from the eigen-decomposition of (M + M^T) / 2;
/// eigenvalues <= rel_floor max|eig| (rounding on a singular M, negative ones included) count as 0.
Eigen::MatrixXd psd_sqrt(const Eigen::MatrixXd& M, double rel_floor = 0.0);

}  // namespace ipbench::control
