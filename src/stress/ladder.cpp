#include "stress/ladder.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "stats/stats.hpp"

namespace ipbench::stress {

double on_grid(double level, double quantum) {
  return quantum > 0 ? std::round(level / quantum) * quantum : level;
}

std::vector<Side> sides_of(const Effect& e, double nominal_level) {
  if (e.words()) {
    Side s;
    for (std::size_t k = 1; k < e.values.size(); ++k) s.levels.push_back(static_cast<double>(k));
    return {s};
  }
  Side low{"low", {}}, high{"high", {}};
  for (double l : e.levels) {
    if (l < nominal_level) low.levels.push_back(l);
    else if (l > nominal_level) high.levels.push_back(l);
  }
  std::sort(low.levels.rbegin(), low.levels.rend());
  std::sort(high.levels.begin(), high.levels.end());
  std::vector<Side> out;
  if (!low.levels.empty()) out.push_back(low);
  if (!high.levels.empty()) out.push_back(high);
  if (out.size() == 1) out.front().name.clear();
  return out;
}

LevelVerdict judge(const StressSpec& spec, const LevelRef& at, const Outcome& outcome) {
  LevelVerdict v;
  v.at = at;
  const int n = spec.seed_count, need = spec.pass_need(), batch = spec.adaptive ? spec.batch : n;
  int failures = 0;
  for (int start = 0; start < n; start += batch) {
    const int end = std::min(n, start + batch);
    std::vector<int> unknown;
    int s = 0, f = 0;
    for (int k = start; k < end; ++k) {
      const int o = outcome(at, k);
      if (o < 0) unknown.push_back(k);
      else if (o > 0) ++s;
      else ++f;
    }
    if (!unknown.empty()) {
      // Only whole batches count, so a resumed or sharded run decides on the same seeds as an uninterrupted one.
      v.state = LevelVerdict::State::open;
      v.missing = std::move(unknown);
      return v;
    }
    v.runs += end - start;
    v.successes += s;
    failures += f;
    if (spec.adaptive && failures > n - need) {
      v.state = LevelVerdict::State::fail;
      return v;
    }
  }
  v.state = v.successes >= need ? LevelVerdict::State::pass : LevelVerdict::State::fail;
  return v;
}

SideResult walk_side(const StressSpec& spec, int effect, double nominal_level, const Side& side, const Outcome& outcome) {
  SideResult r;
  r.side = side.name;
  const Effect& e = spec.effects.at(static_cast<std::size_t>(effect));
  auto ask = [&](const LevelVerdict& v) {
    if (v.state == LevelVerdict::State::open) r.requests.emplace_back(v.at, v.missing);
  };
  const LevelVerdict nominal = judge(spec, {-1, 0.0}, outcome);
  r.levels.push_back(nominal);
  ask(nominal);
  if (nominal.state == LevelVerdict::State::open && spec.adaptive) return r;
  r.nominal_passed = nominal.state == LevelVerdict::State::pass;
  if (!r.nominal_passed && spec.adaptive) {
    r.done = true;
    return r;
  }
  if (r.nominal_passed) r.breaking = nominal_level;
  bool failed = !r.nominal_passed;
  for (double level : side.levels) {
    const LevelVerdict v = judge(spec, {effect, level}, outcome);
    r.levels.push_back(v);
    ask(v);
    if (v.state == LevelVerdict::State::open) {
      if (spec.adaptive) return r;
      failed = true;  // the full grid concludes once everything ran
      continue;
    }
    if (failed) continue;  // the full grid runs the levels beyond the first failure; the rule ignores them
    if (v.state == LevelVerdict::State::pass) {
      r.breaking = level;
    } else {
      r.first_failing = level;
      failed = true;
      if (spec.adaptive) break;  // the levels beyond cannot change the breaking point
    }
  }
  if (!r.requests.empty()) return r;
  r.censored = r.nominal_passed && !r.first_failing;
  if (e.refine > 0 && r.breaking && r.first_failing) {
    // The refinement grid: steps of `refine` from the last passing level towards the first failing one.
    const double from = *r.breaking, to = *r.first_failing, dir = to > from ? 1.0 : -1.0;
    const int steps = static_cast<int>(std::ceil(std::abs(to - from) / e.refine - 1e-9));
    auto level_at = [&](int k) { return k >= steps ? to : on_grid(from + dir * k * e.refine, e.quantum); };
    if (spec.adaptive) {
      int lo = 0, hi = steps;
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        const LevelVerdict v = judge(spec, {effect, level_at(mid)}, outcome);
        r.refined.push_back(v);
        if (v.state == LevelVerdict::State::open) {
          ask(v);
          return r;
        }
        (v.state == LevelVerdict::State::pass ? lo : hi) = mid;
      }
      r.breaking = level_at(lo);
      r.first_failing = level_at(hi);
    } else {
      int first_fail = steps;
      for (int k = 1; k < steps; ++k) {
        const LevelVerdict v = judge(spec, {effect, level_at(k)}, outcome);
        r.refined.push_back(v);
        ask(v);
        if (v.state == LevelVerdict::State::fail && first_fail == steps) first_fail = k;
      }
      if (!r.requests.empty()) return r;
      r.breaking = level_at(first_fail - 1);
      r.first_failing = level_at(first_fail);
    }
  }
  r.done = true;
  return r;
}

Score score_of(const StressSpec& spec, const std::vector<std::vector<Side>>& sides,
               const std::vector<std::vector<SideResult>>& walks) {
  Score sc;
  const int n = spec.seed_count;
  const double k = static_cast<double>(spec.categories.size());
  double mean = 0.0, var = 0.0;
  int all_runs = 0;
  for (const auto& c : spec.categories) {
    int successes = 0, runs = 0;
    for (std::size_t e = 0; e < spec.effects.size(); ++e) {
      if (spec.effects[e].category != c) continue;
      runs += n;  // nominal, once per effect
      for (const Side& side : sides.at(e)) runs += n * static_cast<int>(side.levels.size());
      const std::vector<SideResult>& w = walks.at(e);
      if (w.empty() || !w.front().nominal_passed) continue;
      successes += w.front().levels.front().successes;
      for (const SideResult& side : w)
        for (std::size_t j = 1; j < side.levels.size(); ++j) {
          if (side.levels[j].state != LevelVerdict::State::pass) break;  // it and every level beyond: failed runs
          successes += side.levels[j].successes;
        }
    }
    sc.categories.push_back({c, {successes, runs}});
    const double p = runs ? static_cast<double>(successes) / runs : 0.0;
    mean += p / k;
    if (runs) var += p * (1 - p) / runs / (k * k);
    all_runs += runs;
  }
  sc.score = mean;
  // Kish's effective sample size of the stratified mean; with no spread at all, every run counts.
  const double n_eff = var > 0 ? mean * (1 - mean) / var : static_cast<double>(all_runs);
  std::tie(sc.low, sc.high) = stats::wilson_interval_share(mean, n_eff);
  return sc;
}

}  // namespace ipbench::stress
