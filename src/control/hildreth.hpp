#pragma once
// Hildreth's quadratic programming (Wang 2009, sec. 2.4): minimize 1/2 eta^T E eta + eta^T F subject to
// M eta <= gamma, by coordinate ascent on the dual (one multiplier at a time, clipped at zero). Header-only and
// allocation-free: storage has compile-time maximum sizes, so it can run in a controller's hot loop.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace ipbench::control {

template <int MaxVars, int MaxCons>
class HildrethQp {
 public:
  using VarVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxVars, 1>;
  using ConVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxCons, 1>;
  using ConMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxCons, MaxCons>;
  using GainMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxVars, MaxCons>;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxCons, MaxVars>;

  /// Outcome of one solve.
  struct Result {
    int iterations = 0;     ///< sweeps over the multipliers (0 when the unconstrained optimum was feasible)
    int active = 0;         ///< constraints with a positive multiplier (the active set)
    bool converged = true;  ///< the multipliers settled within max_iterations
  };

  /// Design time: E (SPD, vars x vars) and the constraint rows M (cons x vars). May allocate.
  void setup(const Eigen::MatrixXd& E, const Eigen::MatrixXd& M) {
    const Eigen::LLT<Eigen::MatrixXd> llt(E);
    M_ = M;
    G_ = llt.solve(M.transpose());  // E^-1 M^T
    P_ = M * Eigen::MatrixXd(G_);   // M E^-1 M^T, the dual Hessian
    lambda_ = ConVector::Zero(M.rows());
    d_ = ConVector::Zero(M.rows());
    inv_diag_ = ConVector::Zero(M.rows());
    for (Eigen::Index i = 0; i < M.rows(); ++i) inv_diag_(i) = P_(i, i) > 0.0 ? 1.0 / P_(i, i) : 0.0;
  }

  int constraints() const { return static_cast<int>(M_.rows()); }

  /// Forgets the warm start.
  void reset() { lambda_.setZero(); }

  /// eta holds the unconstrained optimum -E^-1 F on entry and the constrained one on return. The previous
  /// solve's multipliers are the starting point (warm start), which keeps consecutive active samples cheap.
  template <typename EtaType, typename GammaType>
  Result solve(EtaType& eta, const GammaType& gamma, int max_iterations, double tolerance) {
    Result r;
    const Eigen::Index nc = M_.rows();
    d_.noalias() = M_ * eta;
    bool feasible = true;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (d_(i) > gamma(i)) feasible = false;
    if (feasible) {
      lambda_.setZero();
      return r;
    }
    // Dual: max_{lambda >= 0} -1/2 lambda^T P lambda - lambda^T d, d = gamma - M eta0.
    d_ = gamma - d_;
    r.converged = false;
    // Plain loops over contiguous columns: at these sizes Eigen's expression set-up costs more than the arithmetic.
    const double* P = P_.data();
    const double* inv = inv_diag_.data();
    const double* d = d_.data();
    double* lam = lambda_.data();
    for (int it = 1; it <= max_iterations; ++it) {
      double change = 0.0, size = 0.0;
      for (Eigen::Index i = 0; i < nc; ++i) {
        if (inv[i] == 0.0) continue;  // a zero row constrains nothing
        const double* col = P + i * nc;  // P is symmetric: column i is row i
        double w = d[i];
        for (Eigen::Index k = 0; k < nc; ++k) w += col[k] * lam[k];
        w -= col[i] * lam[i];
        const double li = std::max(0.0, -w * inv[i]);
        change = std::max(change, std::abs(li - lam[i]));
        size = std::max(size, li);
        lam[i] = li;
      }
      r.iterations = it;
      if (change <= tolerance * std::max(1.0, size)) {
        r.converged = true;
        break;
      }
    }
    eta.noalias() -= G_ * lambda_;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (lambda_(i) > 0.0) ++r.active;
    return r;
  }

  const ConVector& multipliers() const { return lambda_; }

 private:
  RowMatrix M_;
  GainMatrix G_;
  ConMatrix P_;
  ConVector lambda_, d_, inv_diag_;
};

}  // namespace ipbench::control
