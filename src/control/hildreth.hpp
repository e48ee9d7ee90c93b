#pragma once
// Hildreth's quadratic programming (Wang 2009, sec. 2.4): minimize 1/2 eta^T E eta + eta^T F subject to
// M eta <= gamma, by coordinate ascent on the dual (one multiplier at a time, clipped at zero). Header-only and
// allocation-free: storage has compile-time maximum sizes, so it can run in a controller's hot loop.
//
// Acceleration, not a different method: consecutive samples of a receding-horizon controller usually share
// their active set, so before sweeping, solve() tries the previous sample's active set (and, failing that, the
// set of bounds the unconstrained optimum violates) by one exact solve of the dual's equality system, and keeps
// it only if it passes the full KKT test (multipliers > 0 on the set, every other bound satisfied). Otherwise
// Hildreth's sweeps run from the previous multipliers, and their active set is polished the same way.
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
    int iterations = 0;        ///< Hildreth sweeps over the multipliers (0 when no sweep was needed)
    int active = 0;            ///< constraints with a positive multiplier (the active set)
    bool converged = true;     ///< the multipliers settled within max_iterations (or an exact set was found)
    bool constrained = false;  ///< the unconstrained optimum violated a bound
    bool exact = false;        ///< the multipliers solve the KKT system of their active set exactly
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
    guess_.setConstant(M.rows(), false);
    index_.setZero(M.rows());
    trial_.setZero(M.rows());
    Pss_.setZero(M.rows(), M.rows());
    rhs_.setZero(M.rows());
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
    r.constrained = true;
    // Dual: max_{lambda >= 0} -1/2 lambda^T P lambda - lambda^T d, d = gamma - M eta0.
    d_ = gamma - d_;
    // Guesses first: the previous active set, then the violated bounds.
    for (Eigen::Index i = 0; i < nc; ++i) guess_(i) = lambda_(i) > 0.0;
    bool found = try_active_set(tolerance);
    if (!found) {
      for (Eigen::Index i = 0; i < nc; ++i) guess_(i) = d_(i) < 0.0;
      found = try_active_set(tolerance);
    }
    if (!found) {
      r.converged = sweep(max_iterations, tolerance, r.iterations);
      for (Eigen::Index i = 0; i < nc; ++i) guess_(i) = lambda_(i) > 0.0;
      found = try_active_set(tolerance);  // polish: exact multipliers for the set the sweeps found
    }
    if (found) {
      lambda_ = trial_;
      r.converged = true;
      r.exact = true;
    }
    eta.noalias() -= G_ * lambda_;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (lambda_(i) > 0.0) ++r.active;
    return r;
  }

  const ConVector& multipliers() const { return lambda_; }

 private:
  // Hildreth's coordinate ascent from lambda_; true when the largest change fell under the tolerance.
  bool sweep(int max_iterations, double tolerance, int& iterations) {
    const Eigen::Index nc = M_.rows();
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
      iterations = it;
      if (change <= tolerance * std::max(1.0, size)) return true;
    }
    return false;
  }

  // Solves P_SS lambda_S = -d_S for the set S = {i : guess_(i)} into trial_ (zero outside S) and checks the KKT
  // conditions: lambda_S > 0 and (P lambda + d)_i >= 0 elsewhere (bound i satisfied), both to the tolerance's
  // scale. A singular or degenerate P_SS (parallel rows) fails the test, and the caller falls back to sweeps.
  bool try_active_set(double tolerance) {
    const Eigen::Index nc = M_.rows();
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < nc; ++i)
      if (guess_(i)) index_(k++) = static_cast<int>(i);
    if (k == 0) return false;
    Pss_.resize(k, k);
    rhs_.resize(k);
    for (Eigen::Index a = 0; a < k; ++a) {
      rhs_(a) = -d_(index_(a));
      for (Eigen::Index b = 0; b < k; ++b) Pss_(a, b) = P_(index_(a), index_(b));
    }
    llt_.compute(Pss_);
    if (llt_.info() != Eigen::Success) return false;
    // Reject near-singular sets: the smallest pivot of the Cholesky factor against the largest.
    const auto diag = llt_.matrixLLT().diagonal();
    if (!(diag.minCoeff() > 1e-7 * diag.maxCoeff())) return false;
    rhs_ = llt_.solve(rhs_);
    trial_.setZero(nc);
    for (Eigen::Index a = 0; a < k; ++a) {
      if (!(rhs_(a) > 0.0)) return false;
      trial_(index_(a)) = rhs_(a);
    }
    for (Eigen::Index i = 0; i < nc; ++i) {
      if (guess_(i)) continue;
      double w = d_(i);
      for (Eigen::Index a = 0; a < k; ++a) w += P_(i, index_(a)) * rhs_(a);
      if (w < -tolerance * std::max(1.0, std::abs(d_(i)))) return false;  // bound i would be violated
    }
    return true;
  }


  RowMatrix M_;
  GainMatrix G_;
  ConMatrix P_;
  ConVector lambda_, d_, inv_diag_;
  // Active-set trial workspace (fixed capacity: no allocation).
  Eigen::Matrix<bool, Eigen::Dynamic, 1, 0, MaxCons, 1> guess_;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, MaxCons, 1> index_;
  ConMatrix Pss_;
  ConVector rhs_, trial_;
  Eigen::LLT<ConMatrix> llt_;
};

}  // namespace ipbench::control
