#pragma once
// The ladder rule, apart from any simulation: which levels and seeds to run next given the outcomes known so far,
// and what they conclude (verdicts, breaking points, scores). The same walk plans the adaptive runs and, over the
// records of a finished (merged, resumed) study, concludes; so the conclusions depend only on the outcomes, and the
// adaptive ladder's equal the full grid's (tests/stress/test_ladder.cpp).
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stress/spec.hpp"

namespace ipbench::stress {

/// A point of a ladder: effect index (-1: the base scenario itself, shared by every effect) and level.
struct LevelRef {
  int effect = -1;
  double level = 0.0;
  bool operator<(const LevelRef& o) const { return effect != o.effect ? effect < o.effect : level < o.level; }
  bool operator==(const LevelRef& o) const { return effect == o.effect && level == o.level; }
};

/// One side of an effect's ladder: its levels in walking order (outward from nominal).
struct Side {
  std::string name;            ///< "low", "high", or "" for a one-sided ladder
  std::vector<double> levels;  ///< outward from nominal, nominal excluded
};

/// The sides of an effect's ladder around its nominal level (the base scenario's; a ladder of words: 0).
std::vector<Side> sides_of(const Effect& effect, double nominal_level);

/// Outcome of seed k at a level: 1 success, 0 failure, -1 not known (not run yet).
using Outcome = std::function<int(const LevelRef&, int seed_index)>;

/// What the rule says about one level, from the outcomes known.
struct LevelVerdict {
  LevelRef at;
  int runs = 0, successes = 0;
  enum class State { pass, fail, open } state = State::open;
  std::vector<int> missing;  ///< seed indices to run next (open levels only)
};
/// A level's verdict: pass once all N seeds ran and at least pass_need succeeded; fail as soon as more than
/// N - pass_need failed (adaptive: nothing the other seeds do can make it pass) or all ran and too few succeeded.
/// Seeds are counted in whole batches of spec.batch (in seed order), so what ran never depends on timing.
LevelVerdict judge(const StressSpec& spec, const LevelRef& at, const Outcome& outcome);

/// One side of one effect for one controller, walked.
struct SideResult {
  std::string side;
  std::vector<LevelVerdict> levels;   ///< the ladder's levels visited, nominal first, in walking order
  std::vector<LevelVerdict> refined;  ///< the bisection's levels, in visiting order
  bool nominal_passed = false;
  std::optional<double> breaking;     ///< the largest level that passes with every level before it; none: nominal fails
  bool censored = false;              ///< every level of the ladder passed: the breaking point is beyond it
  std::optional<double> first_failing;  ///< the first level that failed (after refinement, the closest one)
  bool done = false;                  ///< no open level left
  std::vector<std::pair<LevelRef, std::vector<int>>> requests;  ///< what to run next
};

/// Walks one side: nominal, then outward level by level, stopping at the first that fails (adaptive: the levels
/// beyond are not run; full grid: they are, and ignored); then, with refine, bisection between the last passing and
/// the first failing level on the quantum grid.
SideResult walk_side(const StressSpec& spec, int effect, double nominal_level, const Side& side, const Outcome& outcome);

/// The score of one controller: the mean over categories of the share of successful runs, a category's runs being
/// N per ladder level of its effects (nominal once per effect), where a level beyond a breaking point counts as N
/// failed runs (the adaptive ladder does not run it). The 95 % interval is Wilson's at the effective sample size of
/// the stratified mean (Kish): n_eff = p (1 - p) / Var, Var = sum_c p_c (1 - p_c) / n_c / C^2.
struct Score {
  double score = 0.0, low = 0.0, high = 1.0;
  std::vector<std::pair<std::string, std::pair<int, int>>> categories;  ///< category, (successes, runs)
};
/// `sides[e]` are effect e's sides and `walks[e]` their walks, in the same order.
Score score_of(const StressSpec& spec, const std::vector<std::vector<Side>>& sides,
               const std::vector<std::vector<SideResult>>& walks);

/// Rounds a level to the quantum grid (quantum 0: unchanged).
double on_grid(double level, double quantum);

}  // namespace ipbench::stress
