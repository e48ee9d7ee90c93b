#include "control/riccati.hpp"

#include <algorithm>
#include <complex>
#include <cstddef>
#include <sstream>
#include <vector>

#include "control/lti.hpp"

// SLICOT SB02MD (Fortran 77). gfortran appends one hidden size_t length per CHARACTER argument, in order,
// after the explicit arguments; LOGICAL is a 4-byte int. Column-major storage matches Eigen's default.
extern "C" void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal, const char* sort,
                        const int* n, double* a, const int* lda, double* g, const int* ldg, double* q, const int* ldq,
                        double* rcond, double* wr, double* wi, double* s, const int* lds, double* u, const int* ldu,
                        int* iwork, double* dwork, const int* ldwork, int* bwork, int* info, std::size_t dico_len,
                        std::size_t hinv_len, std::size_t uplo_len, std::size_t scal_len, std::size_t sort_len);

namespace ipbench::control {
namespace {

/// Symmetry tolerance relative to the matrix norm: callers build Q and R from products that round differently.
constexpr double kSymmetryTol = 1e-10;

std::string str(const Eigen::MatrixXd& M) {
  static const Eigen::IOFormat one_line(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  std::ostringstream os;
  os << M.format(one_line);
  return os.str();
}

std::string str(const Eigen::VectorXcd& v) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    os << (i ? ", " : "") << v(i).real() << (v(i).imag() < 0 ? " - " : " + ") << std::abs(v(i).imag()) << "i";
  os << "]";
  return os.str();
}

std::string dims(const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

std::string care_data(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R) {
  return "A = " + str(A) + ", B = " + str(B) + ", Q = " + str(Q) + ", R = " + str(R);
}

bool is_symmetric(const Eigen::MatrixXd& M) {
  return (M - M.transpose()).norm() <= kSymmetryTol * std::max(1.0, M.norm());
}

/// Cholesky of R after checking it is symmetric positive definite; `who` and `what` name it in the error.
Eigen::LLT<Eigen::MatrixXd> spd_factor(const Eigen::MatrixXd& R, const std::string& who, const std::string& what) {
  if (!R.allFinite() || !is_symmetric(R))
    throw DesignError(who + ": " + what + " must be symmetric positive definite but is not symmetric: " + str(R));
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (R + R.transpose()));
  if (llt.info() != Eigen::Success)
    throw DesignError(
        who + ": " + what + " must be symmetric positive definite but is not positive definite: " + str(R) +
        ", eigenvalues " +
        str(Eigen::MatrixXd(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues().transpose())));
  return llt;
}

const char* sb02md_info_text(int info) {
  switch (info) {
    case 1:
      return "A is singular (discrete case only)";
    case 2:
      return "the Hamiltonian could not be reduced to real Schur form (QR iteration failed)";
    case 3:
      return "the real Schur form of the Hamiltonian could not be reordered";
    case 4:
      return "the Hamiltonian has fewer than n stable eigenvalues: a mode on or near the imaginary axis is "
             "uncontrollable from B or unobservable from Q";
    case 5:
      return "U11 of the stable invariant subspace is singular to working precision: (A, B) is probably not "
             "stabilizable";
    default:
      return "illegal argument";
  }
}

/// Solves Ac^T D + D Ac = -E (Bartels-Stewart on the complex Schur form Ac = Z T Z^H).
Eigen::MatrixXd lyapunov_correction(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& E) {
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(Ac);
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::MatrixXcd& Z = schur.matrixU();
  // With Y = Z^H D Z and F = -Z^H E Z: T^H Y + Y T = F, solved entry by entry since T is upper triangular.
  const Eigen::MatrixXcd F = -Z.adjoint() * E * Z;
  const Eigen::Index n = Ac.rows();
  Eigen::MatrixXcd Y = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      std::complex<double> rhs = F(i, j);
      for (Eigen::Index k = 0; k < i; ++k) rhs -= std::conj(T(k, i)) * Y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) rhs -= Y(i, k) * T(k, j);
      Y(i, j) = rhs / (std::conj(T(i, i)) + T(j, j));
    }
  const Eigen::MatrixXd D = (Z * Y * Z.adjoint()).real();
  return 0.5 * (D + D.transpose());
}

bool is_stable(const Eigen::VectorXcd& poles) { return poles.size() == 0 || poles.real().maxCoeff() < 0.0; }

/// Newton (Kleinman) correction steps on a stabilizing X while they shrink the residual. The Schur solution
/// loses digits when U11 is poorly conditioned (rcond ~1e-3 for the paper's cart-pole); a step recovers them.
Eigen::MatrixXd refine(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                       Eigen::MatrixXd X) {
  const auto residual = [&](const Eigen::MatrixXd& Y) -> Eigen::MatrixXd {
    return A.transpose() * Y + Y * A - Y * G * Y + Q;
  };
  Eigen::MatrixXd E = residual(X);
  for (int step = 0; step < 3; ++step) {
    const Eigen::MatrixXd Y = X + lyapunov_correction(A - G * X, E);
    if (!Y.allFinite()) break;
    const Eigen::MatrixXd F = residual(Y);
    if (!(F.norm() < E.norm()) || !is_stable(sorted_eigenvalues(A - G * Y))) break;
    X = Y;
    E = F;
  }
  return X;
}

}  // namespace

double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd XB = X * B;
  return (A.transpose() * X + X * A - XB * R.llt().solve(XB.transpose()) + Q).norm();
}

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n == 0 || A.cols() != n || B.rows() != n || m == 0 || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m)
    throw DesignError("solve_care: inconsistent sizes A " + dims(A) + ", B " + dims(B) + ", Q " + dims(Q) + ", R " +
                      dims(R) + "; need A n x n, B n x m, Q n x n, R m x m with n, m >= 1");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite())
    throw DesignError("solve_care: non-finite data: " + care_data(A, B, Q, R));
  if (!is_symmetric(Q)) throw DesignError("solve_care: Q is not symmetric: " + str(Q));
  const auto llt = spd_factor(R, "solve_care", "R");

  Eigen::MatrixXd G = B * llt.solve(B.transpose());
  G = 0.5 * (G + G.transpose());
  // SB02MD overwrites Q with X and may overwrite A, so it gets copies.
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd x = 0.5 * (Q + Q.transpose());

  const int N = static_cast<int>(n), N2 = 2 * N;
  // SB02MD accepts no workspace query; 6N is its minimum and the rest lets DGEES run blocked.
  const int ldwork = std::max(2, 6 * N) + N2 * 64;
  std::vector<double> wr(N2), wi(N2), dwork(ldwork);
  std::vector<int> iwork(N2), bwork(N2);
  Eigen::MatrixXd S(N2, N2), U(N2, N2);
  double rcond = 0.0;
  int info = 0;
  // The sizes were validated above: an illegal argument would reach LAPACK's XERBLA, which stops the process.
  sb02md_("C", "D", "U", "G", "S", &N, a.data(), &N, G.data(), &N, x.data(), &N, &rcond, wr.data(), wi.data(), S.data(),
          &N2, U.data(), &N2, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0)
    throw DesignError("solve_care: SLICOT SB02MD failed with INFO = " + std::to_string(info) + " (" +
                      sb02md_info_text(info) + "): " + care_data(A, B, Q, R));
  if (!x.allFinite())
    throw DesignError("solve_care: SB02MD returned a non-finite X = " + str(x) + " for " + care_data(A, B, Q, R));

  x = 0.5 * (x + x.transpose());
  const Eigen::VectorXcd poles = sorted_eigenvalues(A - G * x);
  if (!is_stable(poles))
    throw DesignError("solve_care: the Riccati solution is not stabilizing, closed-loop poles " + str(poles) +
                      " ((A, B) not stabilizable?): X = " + str(x) + ", " + care_data(A, B, Q, R));

  CareSolution sol;
  sol.X = refine(A, G, Q, x);
  sol.rcond = rcond;
  sol.closed_loop_poles = sorted_eigenvalues(A - G * sol.X);
  sol.residual = care_residual(A, B, Q, R, sol.X) / std::max(1.0, Q.norm());
  return sol;
}

LqrDesign design_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R) {
  LqrDesign d;
  d.care = solve_care(A, B, Q, R);
  d.K = R.llt().solve(B.transpose() * d.care.X);
  return d;
}

KalmanDesign design_kalman(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& Qw, const Eigen::MatrixXd& Rv) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n || G.rows() != n || G.cols() == 0 || C.cols() != n || C.rows() == 0 ||
      Qw.rows() != G.cols() || Qw.cols() != G.cols() || Rv.rows() != C.rows() || Rv.cols() != C.rows())
    throw DesignError("design_kalman: inconsistent sizes A " + dims(A) + ", G " + dims(G) + ", C " + dims(C) + ", Qw " +
                      dims(Qw) + ", Rv " + dims(Rv) +
                      "; need A n x n, G n x p, C q x n, Qw p x p, Rv q x q with n, p, q >= 1");
  if (!Qw.allFinite() || !is_symmetric(Qw)) throw DesignError("design_kalman: Qw is not symmetric: " + str(Qw));
  const auto llt = spd_factor(Rv, "design_kalman", "Rv");

  Eigen::MatrixXd W = G * Qw * G.transpose();
  W = 0.5 * (W + W.transpose());
  KalmanDesign d;
  try {
    d.fare = solve_care(A.transpose(), C.transpose(), W, Rv);
  } catch (const DesignError& e) {
    throw DesignError(std::string("design_kalman: the dual CARE on (A^T, C^T, G Qw G^T, Rv) failed (is (A, C) "
                                  "detectable?): ") +
                      e.what());
  }
  d.L = llt.solve(C * d.fare.X).transpose();
  d.fare.closed_loop_poles = sorted_eigenvalues(A - d.L * C);
  return d;
}

}  // namespace ipbench::control
