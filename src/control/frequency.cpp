#include "control/frequency.hpp"

#include <cmath>
#include <limits>

#include "control/lti.hpp"

namespace ipbench::control {

Eigen::MatrixXcd frequency_response(const StateSpace& sys, double omega) {
  const Eigen::Index n = sys.A.rows();
  if (n == 0) return sys.D.cast<std::complex<double>>();
  const Eigen::MatrixXcd M = std::complex<double>(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) -
                             sys.A.cast<std::complex<double>>();
  return sys.C.cast<std::complex<double>>() * M.partialPivLu().solve(sys.B.cast<std::complex<double>>()) +
         sys.D.cast<std::complex<double>>();
}

std::vector<double> log_frequencies(double lo, double hi, int points) {
  std::vector<double> w(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) w[static_cast<size_t>(i)] = lo * std::pow(hi / lo, i / double(points - 1));
  return w;
}

namespace {
std::complex<double> loop_at(const StateSpace& P, const StateSpace& K, double w) {
  return -(frequency_response(K, w) * frequency_response(P, w))(0, 0);
}
// Refines a sign change of f between a and b (log scale).
template <class F>
double refine(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = std::sqrt(a * b);
    const double fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}
}  // namespace

LoopMargins loop_margins(const StateSpace& P, const StateSpace& K, double lo, double hi, int points) {
  LoopMargins m;
  m.gain_margin_dB = m.phase_margin_deg = std::numeric_limits<double>::infinity();
  const std::vector<double> w = log_frequencies(lo, hi, points);
  // Phase crossover: Im L = 0 with Re L < 0. Gain crossover: |L| = 1.
  auto im = [&](double x) { return loop_at(P, K, x).imag(); };
  auto mag = [&](double x) { return std::abs(loop_at(P, K, x)) - 1.0; };
  std::complex<double> prev = loop_at(P, K, w[0]);
  for (size_t i = 1; i < w.size(); ++i) {
    const std::complex<double> cur = loop_at(P, K, w[i]);
    if ((prev.imag() < 0) != (cur.imag() < 0)) {
      const double wc = refine(im, w[i - 1], w[i]);
      const std::complex<double> L = loop_at(P, K, wc);
      if (L.real() < 0) {
        const double gm = -20.0 * std::log10(std::abs(L));
        if (std::abs(gm) < std::abs(m.gain_margin_dB)) {
          m.gain_margin_dB = gm;
          m.gain_margin_freq_rad_s = wc;
        }
      }
    }
    if ((std::abs(prev) < 1.0) != (std::abs(cur) < 1.0)) {
      const double wc = refine(mag, w[i - 1], w[i]);
      const double phase_deg = std::arg(loop_at(P, K, wc)) * 180.0 / M_PI;  // in (-180, 180]
      const double pm = 180.0 - std::abs(phase_deg);                         // distance to -180 deg
      if (pm < m.phase_margin_deg) {
        m.phase_margin_deg = pm;
        m.phase_margin_freq_rad_s = wc;
      }
    }
    prev = cur;
  }
  return m;
}

StateSpace closed_loop_system(const StateSpace& plant, const StateSpace& controller, const Eigen::MatrixXd& Bw,
                              const Eigen::MatrixXd& Cz) {
  StateSpace cl;
  cl.A = closed_loop_matrix(plant, controller);
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows();
  cl.B = Eigen::MatrixXd::Zero(n + nc, Bw.cols());
  cl.B.topRows(n) = Bw;
  cl.C = Eigen::MatrixXd::Zero(Cz.rows(), n + nc);
  cl.C.leftCols(n) = Cz;
  cl.D = Eigen::MatrixXd::Zero(Cz.rows(), Bw.cols());
  return cl;
}

}  // namespace ipbench::control
