#include "control/hinf.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "control/lti.hpp"

// SLICOT 5.0 (Debian libslicot0 5.0+20101122). SB10FD has no CHARACTER arguments; AB13DD has four, each with a
// hidden size_t length appended by gfortran after the explicit arguments. LOGICAL is a 4-byte int. Both call
// XERBLA (which stops the process) on an illegal argument and accept no workspace query, so every size and
// workspace length is computed and checked here first.
extern "C" void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
                        const double* gamma, double* a, const int* lda, double* b, const int* ldb, double* c,
                        const int* ldc, double* d, const int* ldd, double* ak, const int* ldak, double* bk,
                        const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk, double* rcond,
                        const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info);
extern "C" void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n,
                        const int* m, const int* p, double* fpeak, double* a, const int* lda, double* e,
                        const int* lde, double* b, const int* ldb, double* c, const int* ldc, double* d,
                        const int* ldd, double* gpeak, const double* tol, int* iwork, double* dwork,
                        const int* ldwork, std::complex<double>* cwork, const int* lcwork, int* info,
                        std::size_t dico_len, std::size_t jobe_len, std::size_t equil_len, std::size_t jobd_len);

namespace ipbench::control {
namespace {

std::string dims(const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

const char* sb10fd_info_text(int info) {
  switch (info) {
    case 1:
      return "[A - jwI, B2; C1, D12] loses column rank at some frequency (an invariant zero of the control "
             "channel on the imaginary axis)";
    case 2:
      return "[A - jwI, B1; C2, D21] loses row rank at some frequency (an invariant zero of the measurement "
             "channel on the imaginary axis)";
    case 3:
      return "D12 does not have full column rank (the control input is not weighted in z)";
    case 4:
      return "D21 does not have full row rank (some measurement is noise-free)";
    case 5:
      return "an SVD did not converge";
    case 6:
      return "the controller is not admissible (gamma too small)";
    case 7:
      return "the X-Riccati equation was not solved (gamma too small or numerical difficulties)";
    case 8:
      return "the Y-Riccati equation was not solved (gamma too small or numerical difficulties)";
    case 9:
      return "I + Tu D11hat Ty D22 is singular";
    default:
      return "illegal argument";
  }
}

/// SB10FD's minimum LDWORK, transcribed from its argument check (SLICOT 5.0).
int sb10fd_min_ldwork(int n, int m, int np, int ncon, int nmeas) {
  const int m1 = m - ncon, m2 = ncon, np1 = np - nmeas, np2 = nmeas;
  const int nd1 = np1 - m2, nd2 = m1 - np2;
  const int lw1 = (n + np1 + 1) * (n + m2) + std::max(3 * (n + m2) + n + np1, 5 * (n + m2));
  const int lw2 = (n + np2) * (n + m1 + 1) + std::max(3 * (n + np2) + n + m1, 5 * (n + np2));
  const int lw3 = m2 + np1 * np1 + std::max({np1 * std::max(n, m1), 3 * m2 + np1, 5 * m2});
  const int lw4 = np2 + m1 * m1 + std::max({std::max(n, np1) * m1, 3 * np2 + m1, 5 * np2});
  const int lw5 = 2 * n * n + n * (m + np) +
                  std::max({1, m * m + std::max(2 * m1, 3 * n * n + std::max(n * m, 10 * n * n + 12 * n + 5)),
                            np * np + std::max(2 * np1, 3 * n * n + std::max(n * np, 10 * n * n + 12 * n + 5))});
  const int lw6 =
      2 * n * n + n * (m + np) +
      std::max(1, m2 * np2 + np2 * np2 + m2 * m2 +
                      std::max({nd1 * nd1 + std::max(2 * nd1, (nd1 + nd2) * np2), nd2 * nd2 + std::max(2 * nd2, nd2 * m2),
                                3 * n,
                                n * (2 * np2 + m2) +
                                    std::max(2 * n * m2, m2 * np2 + std::max(m2 * m2 + 3 * m2,
                                                                             np2 * (2 * np2 + m2 + std::max(np2, n))))}));
  return n * m + np * (n + m) + m2 * m2 + np2 * np2 + std::max({1, lw1, lw2, lw3, lw4, lw5, lw6});
}

bool all_stable(const Eigen::VectorXcd& poles) { return poles.size() == 0 || poles.real().maxCoeff() < 0.0; }

}  // namespace

void GeneralizedPlant::validate(const char* who) const {
  const Eigen::Index n = A.rows(), m1 = B1.cols(), m2 = B2.cols(), p1 = C1.rows(), p2 = C2.rows();
  const bool ok = A.cols() == n && B1.rows() == n && B2.rows() == n && C1.cols() == n && C2.cols() == n &&
                  D11.rows() == p1 && D11.cols() == m1 && D12.rows() == p1 && D12.cols() == m2 &&
                  D21.rows() == p2 && D21.cols() == m1 && D22.rows() == p2 && D22.cols() == m2;
  if (!ok)
    throw DesignError(std::string(who) + ": inconsistent generalized plant sizes A " + dims(A) + ", B1 " + dims(B1) +
                      ", B2 " + dims(B2) + ", C1 " + dims(C1) + ", C2 " + dims(C2) + ", D11 " + dims(D11) + ", D12 " +
                      dims(D12) + ", D21 " + dims(D21) + ", D22 " + dims(D22));
  if (n == 0 || m1 == 0 || m2 == 0 || p1 == 0 || p2 == 0)
    throw DesignError(std::string(who) + ": the generalized plant needs at least one state, exogenous input, "
                      "control input, performance output and measurement");
  for (const Eigen::MatrixXd* M : {&A, &B1, &B2, &C1, &C2, &D11, &D12, &D21, &D22})
    if (!M->allFinite()) throw DesignError(std::string(who) + ": non-finite entry in the generalized plant");
}

StateSpace lower_lft(const GeneralizedPlant& P, const StateSpace& K) {
  P.validate("lower_lft");
  const Eigen::Index n = P.A.rows(), nk = K.A.rows(), m2 = P.B2.cols(), p2 = P.C2.rows();
  if (K.A.cols() != nk || K.B.rows() != nk || K.B.cols() != p2 || K.C.rows() != m2 || K.C.cols() != nk ||
      K.D.rows() != m2 || K.D.cols() != p2)
    throw DesignError("lower_lft: controller sizes A " + dims(K.A) + ", B " + dims(K.B) + ", C " + dims(K.C) +
                      ", D " + dims(K.D) + " do not match " + std::to_string(p2) + " measurements and " +
                      std::to_string(m2) + " control inputs");
  const Eigen::MatrixXd I_m = Eigen::MatrixXd::Identity(m2, m2);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(I_m - K.D * P.D22);
  if (!lu.isInvertible()) throw DesignError("lower_lft: I - DK D22 is singular (ill-posed loop)");
  // u = Fu [x; xk] + Gu w, y = Fy [x; xk] + Gy w.
  Eigen::MatrixXd Fu(m2, n + nk);
  Fu << K.D * P.C2, K.C;
  Fu = lu.solve(Fu);
  const Eigen::MatrixXd Gu = lu.solve(K.D * P.D21);
  Eigen::MatrixXd Fy(p2, n + nk);
  Fy << P.C2, Eigen::MatrixXd::Zero(p2, nk);
  Fy += P.D22 * Fu;
  const Eigen::MatrixXd Gy = P.D21 + P.D22 * Gu;

  StateSpace cl;
  cl.A = Eigen::MatrixXd::Zero(n + nk, n + nk);
  cl.A.topLeftCorner(n, n) = P.A;
  cl.A.bottomRightCorner(nk, nk) = K.A;
  cl.A.topRows(n) += P.B2 * Fu;
  cl.A.bottomRows(nk) += K.B * Fy;
  cl.B.resize(n + nk, P.B1.cols());
  cl.B << P.B1 + P.B2 * Gu, K.B * Gy;
  cl.C = P.D12 * Fu;
  cl.C.leftCols(n) += P.C1;
  cl.D = P.D11 + P.D12 * Gu;
  return cl;
}

HinfStatus hinf_synthesize(const GeneralizedPlant& P, double gamma, HinfController& out, int* info_out) {
  P.validate("hinf_synthesize");
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    throw DesignError("hinf_synthesize: gamma = " + num(gamma) + " must be positive and finite");
  const int n = P.states(), m1 = P.exogenous_inputs(), m2 = P.control_inputs();
  const int p1 = P.performance_outputs(), p2 = P.measurements();
  const int m = m1 + m2, np = p1 + p2;
  // SB10FD's own conditions (else XERBLA): NP - NMEAS >= NCON and M - NCON >= NMEAS.
  if (p1 < m2 || m1 < p2)
    throw DesignError("hinf_synthesize: SB10FD needs at least as many performance outputs as control inputs (" +
                      std::to_string(p1) + " < " + std::to_string(m2) +
                      "?) and at least as many exogenous inputs as measurements (" + std::to_string(m1) + " < " +
                      std::to_string(p2) + "?)");
  Eigen::MatrixXd a = P.A;
  Eigen::MatrixXd b(n, m), c(np, n), d(np, m);
  b << P.B1, P.B2;
  c << P.C1, P.C2;
  d << P.D11, P.D12, P.D21, P.D22;
  Eigen::MatrixXd ak(n, n), bk(n, p2), ck(m2, n), dk(m2, p2);
  double rcond[4] = {0, 0, 0, 0};
  const double tol = 0.0;  // SB10PD's default sqrt(eps) for the normalizing transformations
  const int liwork = std::max(2 * std::max({n, m1, p1, m2}), n * n);
  const int ldwork = 2 * sb10fd_min_ldwork(n, m, np, m2, p2) + 64 * (n + m + np);
  std::vector<int> iwork(static_cast<std::size_t>(liwork)), bwork(static_cast<std::size_t>(2 * n));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  int info = 0;
  const int ld_np = std::max(1, np), ld_m2 = std::max(1, m2);
  sb10fd_(&n, &m, &np, &m2, &p2, &gamma, a.data(), &n, b.data(), &n, c.data(), &ld_np, d.data(), &ld_np, ak.data(),
          &n, bk.data(), &n, ck.data(), &ld_m2, dk.data(), &ld_m2, rcond, &tol, iwork.data(), dwork.data(), &ldwork,
          bwork.data(), &info);
  if (info_out) *info_out = info;
  if (info < 0) throw DesignError("hinf_synthesize: SB10FD rejected argument " + std::to_string(-info));
  if (info >= 1 && info <= 5)
    return HinfStatus::structural;
  if (info != 0) return HinfStatus::gamma_too_small;
  if (!ak.allFinite() || !bk.allFinite() || !ck.allFinite() || !dk.allFinite()) return HinfStatus::gamma_too_small;
  out.K.A = ak;
  out.K.B = bk;
  out.K.C = ck;
  out.K.D = dk;
  out.gamma = gamma;
  out.rcond = Eigen::Vector4d(rcond[0], rcond[1], rcond[2], rcond[3]);
  return HinfStatus::ok;
}

namespace {

struct Trial {
  HinfStatus status = HinfStatus::gamma_too_small;
  HinfController controller;
  double norm = 0.0;
  Eigen::VectorXcd poles;
};

Trial try_gamma(const GeneralizedPlant& P, double gamma) {
  Trial t;
  int info = 0;
  t.status = hinf_synthesize(P, gamma, t.controller, &info);
  if (t.status == HinfStatus::structural)
    throw DesignError(std::string("hinf_gamma_iteration: SLICOT SB10FD failed with INFO = ") + std::to_string(info) +
                      " (" + sb10fd_info_text(info) + "): the problem has no solution for any gamma");
  if (t.status != HinfStatus::ok) return t;
  const StateSpace cl = lower_lft(P, t.controller.K);
  t.poles = sorted_eigenvalues(cl.A);
  if (!all_stable(t.poles)) {
    t.status = HinfStatus::gamma_too_small;
    return t;
  }
  t.norm = hinf_norm(cl).value;
  // The central controller satisfies ||T_zw|| < gamma; a larger norm means SB10FD's solution is spurious.
  if (!(t.norm <= gamma * (1.0 + 1e-6))) t.status = HinfStatus::gamma_too_small;
  return t;
}

}  // namespace

HinfDesign hinf_gamma_iteration(const GeneralizedPlant& P, double margin, double rel_tol, double gamma_start,
                                double gamma_max) {
  P.validate("hinf_gamma_iteration");
  if (!(margin >= 0.0) || !(rel_tol > 0.0) || !(gamma_start > 0.0) || !(gamma_max >= gamma_start))
    throw DesignError("hinf_gamma_iteration: need margin >= 0, rel_tol > 0 and 0 < gamma_start <= gamma_max, got " +
                      num(margin) + ", " + num(rel_tol) + ", " + num(gamma_start) + ", " + num(gamma_max));
  HinfDesign d;
  double lo = 0.0, hi = gamma_start;
  Trial t = try_gamma(P, hi);
  ++d.iterations;
  // Bracket: double until feasible, or halve until infeasible.
  while (t.status != HinfStatus::ok) {
    lo = hi;
    hi *= 2.0;
    if (hi > gamma_max)
      throw DesignError("hinf_gamma_iteration: no stabilizing controller with ||T_zw||_inf <= gamma for gamma up to " +
                        num(gamma_max) + " (last SB10FD try at gamma = " + num(lo) + ")");
    t = try_gamma(P, hi);
    ++d.iterations;
  }
  if (lo == 0.0) {
    const double floor = gamma_start * 1e-12;
    lo = hi / 2.0;
    while (lo > floor) {
      const Trial tl = try_gamma(P, lo);
      ++d.iterations;
      if (tl.status != HinfStatus::ok) break;
      hi = lo;
      lo /= 2.0;
    }
  }
  // Bisection in log scale: lo infeasible, hi feasible.
  while (hi / lo - 1.0 > rel_tol) {
    const double mid = std::sqrt(lo * hi);
    const Trial tm = try_gamma(P, mid);
    ++d.iterations;
    if (tm.status == HinfStatus::ok) hi = mid;
    else lo = mid;
  }
  d.gamma_opt = hi;
  d.gamma_infeasible = lo;
  const double gamma = (1.0 + margin) * hi;
  t = try_gamma(P, gamma);
  ++d.iterations;
  if (t.status != HinfStatus::ok)
    throw DesignError("hinf_gamma_iteration: gamma = " + num(gamma) + " = (1 + " + num(margin) + ") gamma_opt (" +
                      num(hi) + ") is not feasible although gamma_opt was: numerical trouble in SB10FD");
  d.controller = t.controller;
  d.achieved_norm = t.norm;
  d.closed_loop_poles = t.poles;
  return d;
}

HinfNorm hinf_norm(const StateSpace& sys, double tol) {
  const int n = sys.states(), m = sys.inputs(), p = sys.outputs();
  if (sys.A.cols() != n || sys.B.rows() != n || sys.C.cols() != n || sys.D.rows() != p || sys.D.cols() != m)
    throw DesignError("hinf_norm: inconsistent sizes A " + dims(sys.A) + ", B " + dims(sys.B) + ", C " + dims(sys.C) +
                      ", D " + dims(sys.D));
  if (!sys.A.allFinite() || !sys.B.allFinite() || !sys.C.allFinite() || !sys.D.allFinite())
    throw DesignError("hinf_norm: non-finite system matrices");
  if (!(tol >= 0.0 && tol < 1.0)) throw DesignError("hinf_norm: tol = " + num(tol) + " must be in [0, 1)");
  HinfNorm r;
  if (m == 0 || p == 0) return r;
  if (n > 0 && !all_stable(sorted_eigenvalues(sys.A))) {
    r.stable = false;
    r.value = std::numeric_limits<double>::infinity();
    return r;
  }
  if (n == 0) {
    r.value = Eigen::JacobiSVD<Eigen::MatrixXd>(sys.D).singularValues()(0);
    r.peak_frequency_rad_s = 0.0;
    return r;
  }
  Eigen::MatrixXd a = sys.A, b = sys.B, c = sys.C, d = sys.D, e(1, 1);
  e(0, 0) = 1.0;
  double fpeak[2] = {0.0, 1.0}, gpeak[2] = {0.0, 1.0};
  const int minpm = std::min(p, m), maxpm = std::max(p, m);
  // AB13DD's documented upper bound on the minimum LDWORK, doubled so the blocked LAPACK paths have room.
  const int ldwork = 2 * std::max(1, 15 * n * n + p * p + m * m + (6 * n + 3) * (p + m) + 4 * p * m + n * m + 22 * n +
                                         7 * minpm) +
                     64 * (n + m + p);
  const int lcwork = 2 * std::max(1, (n + m) * (n + p) + 2 * minpm + maxpm) + 64 * (n + m + p);
  std::vector<int> iwork(static_cast<std::size_t>(n));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  int info = 0;
  const int lde = 1;
  ab13dd_("C", "I", "S", "D", &n, &m, &p, fpeak, a.data(), &n, e.data(), &lde, b.data(), &n, c.data(), &p, d.data(),
          &p, gpeak, &tol, iwork.data(), dwork.data(), &ldwork, cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0)
    throw DesignError("hinf_norm: SLICOT AB13DD failed with INFO = " + std::to_string(info) +
                      (info == 2   ? " (QR/QZ iteration did not converge)"
                       : info == 3 ? " (SVD did not converge)"
                       : info == 4 ? " (no convergence at this tolerance)"
                                   : " (illegal argument)"));
  r.value = gpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : gpeak[0];
  r.peak_frequency_rad_s = fpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : fpeak[0];
  return r;
}

StateSpace disturbance_to_state(const StateSpace& plant, const StateSpace& controller, int state) {
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows();
  if (state < 0 || state >= n)
    throw std::invalid_argument("disturbance_to_state: state " + std::to_string(state) + " out of range");
  if (plant.B.cols() != 1)
    throw std::invalid_argument("disturbance_to_state: the plant must have one input (the cart force)");
  StateSpace cl;
  cl.A = closed_loop_matrix(plant, controller);
  cl.B = Eigen::MatrixXd::Zero(n + nc, 1);
  cl.B.topRows(n) = plant.B;
  cl.C = Eigen::MatrixXd::Zero(1, n + nc);
  cl.C(0, state) = 1.0;
  cl.D = Eigen::MatrixXd::Zero(1, 1);
  return cl;
}

}  // namespace ipbench::control
