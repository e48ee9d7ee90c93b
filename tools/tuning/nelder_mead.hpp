#pragma once
// Derivative-free minimization (Nelder & Mead 1965, standard coefficients 1, 2, 0.5, 0.5) with restarts.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace ipbench::tuning {

struct NelderMeadResult {
  Eigen::VectorXd x;
  double f = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  int restarts = 0;
};

/// Minimizes f from x0 with an initial simplex of edge `step` along each axis. Restarts from the best point
/// (fresh simplex) until a restart improves f by less than rel_tol, at most max_restarts times.
inline NelderMeadResult nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f, Eigen::VectorXd x0,
                                    double step, double rel_tol = 1e-9, int max_evaluations = 20000,
                                    int max_restarts = 8) {
  const int n = static_cast<int>(x0.size());
  NelderMeadResult best;
  best.x = x0;
  best.f = f(x0);
  best.evaluations = 1;
  auto value = [&](const Eigen::VectorXd& x) {
    ++best.evaluations;
    const double v = f(x);
    return std::isfinite(v) ? v : std::numeric_limits<double>::max();
  };
  for (int restart = 0; restart <= max_restarts && best.evaluations < max_evaluations; ++restart) {
    std::vector<Eigen::VectorXd> p(n + 1, best.x);
    std::vector<double> fv(n + 1, best.f);
    for (int i = 0; i < n; ++i) {
      p[i + 1](i) += step;
      fv[i + 1] = value(p[i + 1]);
    }
    std::vector<int> order(n + 1);
    for (int iter = 0; best.evaluations < max_evaluations; ++iter) {
      for (int i = 0; i <= n; ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](int a, int b) { return fv[a] < fv[b]; });
      const int lo = order[0], hi = order[n], second = order[n - 1];
      const double spread = std::abs(fv[hi] - fv[lo]);
      double size = 0.0;
      for (int i = 0; i <= n; ++i) size = std::max(size, (p[i] - p[lo]).cwiseAbs().maxCoeff());
      if (spread <= rel_tol * (std::abs(fv[lo]) + 1e-300) && size < 1e-6) break;
      if (size < 1e-10) break;
      Eigen::VectorXd centroid = Eigen::VectorXd::Zero(n);
      for (int i = 0; i <= n; ++i)
        if (i != hi) centroid += p[i];
      centroid /= n;
      const Eigen::VectorXd xr = centroid + (centroid - p[hi]);
      const double fr = value(xr);
      if (fr < fv[lo]) {
        const Eigen::VectorXd xe = centroid + 2.0 * (centroid - p[hi]);
        const double fe = value(xe);
        if (fe < fr) { p[hi] = xe; fv[hi] = fe; } else { p[hi] = xr; fv[hi] = fr; }
      } else if (fr < fv[second]) {
        p[hi] = xr;
        fv[hi] = fr;
      } else {
        const bool outside = fr < fv[hi];
        const Eigen::VectorXd xc = outside ? Eigen::VectorXd(centroid + 0.5 * (xr - centroid))
                                           : Eigen::VectorXd(centroid + 0.5 * (p[hi] - centroid));
        const double fc = value(xc);
        if (fc < std::min(fr, fv[hi])) {
          p[hi] = xc;
          fv[hi] = fc;
        } else {
          for (int i = 0; i <= n; ++i) {
            if (i == lo) continue;
            p[i] = p[lo] + 0.5 * (p[i] - p[lo]);
            fv[i] = value(p[i]);
          }
        }
      }
    }
    int lo = 0;
    for (int i = 1; i <= n; ++i)
      if (fv[i] < fv[lo]) lo = i;
    const double improvement = best.f - fv[lo];
    if (fv[lo] < best.f) {
      best.x = p[lo];
      best.f = fv[lo];
    }
    best.restarts = restart;
    if (improvement <= rel_tol * std::abs(best.f)) break;
  }
  return best;
}

}  // namespace ipbench::tuning
