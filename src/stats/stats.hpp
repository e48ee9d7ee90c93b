#pragma once
// Summary statistics of repeated runs, written once for Table 4's Monte Carlo row and for sweeps.
#include <utility>
#include <vector>

namespace ipbench::stats {

/// Wilson score interval of a binomial proportion, successes of trials, at z (1.96: 95 %); {0, 1} for no trials.
/// Unlike the normal approximation it stays inside [0, 1] and is honest at 0 and n successes.
std::pair<double, double> wilson_interval(int successes, int trials, double z = 1.959963984540054);

/// The same for a share p of n trials where n need not be whole (an effective sample size).
std::pair<double, double> wilson_interval_share(double p, double n, double z = 1.959963984540054);

/// The q-quantile (0 <= q <= 1) of sorted values, linear between order statistics (R's type 7, NumPy's default);
/// NaN for no values.
double quantile(const std::vector<double>& sorted, double q);

}  // namespace ipbench::stats
