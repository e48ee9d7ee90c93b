// The ladder rule apart from any simulation: on outcome tables drawn at random (monotone in the level, and not),
// the adaptive walk concludes exactly what the full grid concludes (breaking points, first failures, the shares at
// the breaking points, the scores) while running fewer episodes; verdicts follow the declared threshold; the score
// and its interval are checked against a hand computation; Wilson's interval against its closed form.
#include <gtest/gtest.h>

#include "docs_table.hpp"
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <yaml-cpp/yaml.h>
#include <map>
#include <random>
#include <set>

#include "stats/stats.hpp"
#include "stress/ladder.hpp"

using namespace ipbench::stress;

namespace {

StressSpec spec_with(std::vector<Effect> effects, int seeds, int batch, double threshold, bool adaptive) {
  StressSpec s;
  s.seed_count = seeds;
  s.batch = batch;
  s.threshold = threshold;
  s.adaptive = adaptive;
  s.categories = {"a", "b"};
  s.effects = std::move(effects);
  return s;
}

Effect effect(const std::string& name, const std::string& category, std::vector<double> levels, double refine = 0,
              double quantum = 0) {
  Effect e;
  e.name = name;
  e.category = category;
  e.levels = std::move(levels);
  e.refine = refine;
  e.quantum = quantum;
  return e;
}

// A table of outcomes: success below a random edge in |level|, failure above (monotone), or each level's success
// probability 0.99 or 0.3 at random (not monotone; no refinement then, whose bisection assumes monotone outcomes).
// Each outcome is a hash of (seed, effect, level, k), so it does not depend on the order the walks ask in.
struct Table {
  std::uint64_t seed;
  bool monotone;
  double edge;
  Table(std::uint64_t s, bool mono) : seed(s), monotone(mono), edge(5 + 65 * unit(s, 99, 0.0, 99)) {}
  static double unit(std::uint64_t seed, int effect, double level, int k) {
    std::uint64_t bits;
    std::memcpy(&bits, &level, sizeof bits);
    std::seed_seq q{seed, static_cast<std::uint64_t>(effect + 7), bits, static_cast<std::uint64_t>(k + 3)};
    std::mt19937_64 g(q);
    return static_cast<double>(g() >> 11) * 0x1.0p-53;
  }
  int operator()(const LevelRef& at, int k) const {
    double p;
    if (at.effect < 0) p = 0.97;
    else if (monotone) p = std::abs(at.level) < edge ? 1.0 : 0.0;  // strictly monotone: the refinement's assumption
    else p = unit(seed, at.effect, at.level, -1) < 0.7 ? 0.99 : 0.3;
    return unit(seed, at.effect, at.level, k) < p ? 1 : 0;
  }
};

struct Walked {
  std::vector<std::vector<SideResult>> walks;
  std::set<std::pair<LevelRef, int>> used;
};

// Drives the walks to completion as the command does: ask, run what they ask for, ask again.
Walked drive(const StressSpec& spec, const std::vector<double>& nominal, const Table& table) {
  Walked r;
  std::set<std::pair<LevelRef, int>> known;
  for (int round = 0; round < 10000; ++round) {
    const Outcome outcome = [&](const LevelRef& at, int k) {
      if (!known.count({at, k})) return -1;
      r.used.insert({at, k});
      return table(at, k);
    };
    r.walks.assign(spec.effects.size(), {});
    r.used.clear();
    bool asked = false;
    for (std::size_t e = 0; e < spec.effects.size(); ++e)
      for (const Side& side : sides_of(spec.effects[e], nominal[e])) {
        SideResult w = walk_side(spec, static_cast<int>(e), nominal[e], side, outcome);
        for (const auto& [at, seeds] : w.requests)
          for (int k : seeds) known.insert({at, k}), asked = true;
        r.walks[e].push_back(std::move(w));
      }
    if (!asked) return r;
  }
  ADD_FAILURE() << "the walk did not finish";
  return r;
}

std::vector<std::vector<Side>> all_sides(const StressSpec& spec, const std::vector<double>& nominal) {
  std::vector<std::vector<Side>> s;
  for (std::size_t e = 0; e < spec.effects.size(); ++e) s.push_back(sides_of(spec.effects[e], nominal[e]));
  return s;
}

}  // namespace

TEST(StressLadder, AdaptiveLadderConcludesWhatTheFullGridConcludes) {
  std::size_t adaptive_episodes = 0, full_episodes = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed)
    for (bool monotone : {true, false}) {
      const std::vector<Effect> effects = {effect("mass", "a", {-50, -30, -15, 15, 30, 50}),
                                           effect("delay", "a", {10, 20, 30, 40, 50, 60}, monotone ? 1 : 0, 1),
                                           effect("noise", "b", {2, 5, 10, 20, 40})};
      const std::vector<double> nominal = {0, 0, 1};
      for (auto [n, batch] : {std::pair{10, 5}, std::pair{10, 3}, std::pair{20, 5}, std::pair{8, 8}}) {
        const Table table(seed, monotone);
        const StressSpec adaptive = spec_with(effects, n, batch, 0.9, true), full = spec_with(effects, n, batch, 0.9, false);
        const Walked a = drive(adaptive, nominal, table), f = drive(full, nominal, table);
        adaptive_episodes += a.used.size();
        full_episodes += f.used.size();
        for (std::size_t e = 0; e < effects.size(); ++e)
          for (std::size_t s = 0; s < a.walks[e].size(); ++s) {
            const SideResult &x = a.walks[e][s], &y = f.walks[e][s];
            SCOPED_TRACE(testing::Message() << "seed " << seed << " monotone " << monotone << " N " << n << " effect " << e
                                            << " side " << x.side);
            ASSERT_TRUE(x.done && y.done);
            EXPECT_EQ(x.nominal_passed, y.nominal_passed);
            EXPECT_EQ(x.breaking, y.breaking);
            EXPECT_EQ(x.censored, y.censored);
            EXPECT_EQ(x.first_failing, y.first_failing);
          }
        const Score sa = score_of(adaptive, all_sides(adaptive, nominal), a.walks);
        const Score sf = score_of(full, all_sides(full, nominal), f.walks);
        EXPECT_EQ(sa.score, sf.score);
        EXPECT_EQ(sa.low, sf.low);
        EXPECT_EQ(sa.categories, sf.categories);
      }
    }
  // The point of the rule: fewer episodes for the same conclusions.
  EXPECT_LT(adaptive_episodes, full_episodes * 3 / 4) << adaptive_episodes << " of " << full_episodes;
}

TEST(StressLadder, ALevelPassesWithCeilOfThresholdTimesNAndFailsAsSoonAsThatIsOutOfReach) {
  Effect e = effect("x", "a", {1});
  for (auto [n, thr, need] : {std::tuple{10, 0.9, 9}, std::tuple{20, 0.9, 18}, std::tuple{10, 0.85, 9}, std::tuple{7, 1.0, 7}}) {
    StressSpec s = spec_with({e}, n, 1, thr, true);
    EXPECT_EQ(s.pass_need(), need);
    // need - 1 successes and everything else failed: the verdict is fail after n - need + 1 failures, not later.
    int asked = 0;
    const LevelVerdict v = judge(s, {0, 1.0}, [&](const LevelRef&, int k) {
      ++asked;
      return k < n - need + 1 ? 0 : 1;
    });
    EXPECT_EQ(v.state, LevelVerdict::State::fail);
    EXPECT_EQ(v.runs, n - need + 1);
    // Exactly need successes pass, with all n seeds run.
    const LevelVerdict w = judge(s, {0, 1.0}, [&](const LevelRef&, int k) { return k < n - need ? 0 : 1; });
    EXPECT_EQ(w.state, need == n ? LevelVerdict::State::pass : LevelVerdict::State::pass);
    EXPECT_EQ(w.runs, n);
    EXPECT_EQ(w.successes, need);
  }
}

TEST(StressLadder, SeedsAreAskedForInWholeBatchesSoAnInterruptedRoundAsksForTheSameOnes) {
  StressSpec s = spec_with({effect("x", "a", {1})}, 10, 4, 0.9, true);
  // Seeds 0 and 1 known (a round interrupted halfway): the rest of the first batch is asked for, nothing beyond.
  const LevelVerdict v = judge(s, {0, 1.0}, [](const LevelRef&, int k) { return k < 2 ? 1 : -1; });
  EXPECT_EQ(v.state, LevelVerdict::State::open);
  EXPECT_EQ(v.missing, (std::vector<int>{2, 3}));
  // A failure in a batch does not decide until the batch is whole.
  const LevelVerdict w = judge(s, {0, 1.0}, [](const LevelRef&, int k) { return k == 0 ? 0 : k == 1 ? 0 : -1; });
  EXPECT_EQ(w.state, LevelVerdict::State::open);
}

TEST(StressLadder, TheScoreIsTheMeanOverCategoriesWithLevelsBeyondTheBreakingPointAsFailures) {
  // Category a: one effect, nominal + levels 1, 2, 3; b: one effect, nominal + level 1. N = 4, need 4.
  const std::vector<Effect> effects = {effect("x", "a", {1, 2, 3}), effect("y", "b", {1})};
  StressSpec s = spec_with(effects, 4, 4, 1.0, true);
  // x: nominal 4/4, level 1 4/4, level 2 fails (3/4): 2 and 3 count 0 -> (4 + 4) / 16. y: nominal 4/4, level 1 4/4: 8/8.
  const Outcome o = [](const LevelRef& at, int k) {
    if (at.effect == 0 && at.level == 2) return k == 0 ? 0 : 1;
    if (at.effect == 0 && at.level == 3) return 1;  // never run: beyond the breaking point
    return 1;
  };
  std::vector<std::vector<SideResult>> walks(2);
  const std::vector<double> nominal = {0, 0};
  for (int e = 0; e < 2; ++e)
    for (const Side& side : sides_of(effects[e], 0)) walks[e].push_back(walk_side(s, e, nominal[e], side, o));
  EXPECT_EQ(*walks[0][0].breaking, 1.0);
  EXPECT_EQ(*walks[0][0].first_failing, 2.0);
  EXPECT_EQ(walks[0][0].levels.size(), 3u);  // nominal, 1, 2: level 3 was not run
  const Score sc = score_of(s, all_sides(s, nominal), walks);
  EXPECT_DOUBLE_EQ(sc.score, (8.0 / 16 + 8.0 / 8) / 2);
  ASSERT_EQ(sc.categories.size(), 2u);
  EXPECT_EQ(sc.categories[0].second, std::make_pair(8, 16));
  EXPECT_EQ(sc.categories[1].second, std::make_pair(8, 8));
  // Kish: Var = (0.5 * 0.5 / 16 + 0) / 4, n_eff = 0.75 * 0.25 / Var = 48; Wilson at p = 0.75, n = 48.
  const auto [lo, hi] = ipbench::stats::wilson_interval_share(0.75, 48.0);
  EXPECT_DOUBLE_EQ(sc.low, lo);
  EXPECT_DOUBLE_EQ(sc.high, hi);
  // The closed form at n successes of n: lower end n / (n + z^2) (the notes' 0.84 at n = 20).
  EXPECT_NEAR(ipbench::stats::wilson_interval(20, 20).first, 20.0 / (20.0 + 1.959963984540054 * 1.959963984540054), 1e-12);
}

TEST(StressLadder, RefinementBisectsOnTheQuantumGridBetweenTheLastPassAndTheFirstFailure) {
  // Passes up to 23 (on a 1-unit grid), fails from 24: the ladder 10, 20 pass, 30 fails; bisection finds 23 / 24.
  Effect e = effect("delay", "a", {10, 20, 30, 40}, 1, 1);
  StressSpec s = spec_with({e}, 3, 3, 1.0, true);
  s.categories = {"a"};
  std::set<double> visited;
  const Outcome o = [&](const LevelRef& at, int) {
    if (at.effect >= 0) visited.insert(at.level);
    return at.effect < 0 || at.level <= 23 ? 1 : 0;
  };
  const SideResult w = walk_side(s, 0, 0, sides_of(e, 0).front(), o);
  ASSERT_TRUE(w.done);
  EXPECT_EQ(*w.breaking, 23.0);
  EXPECT_EQ(*w.first_failing, 24.0);
  EXPECT_FALSE(visited.count(40.0));  // beyond the first failing ladder level
  EXPECT_LE(w.refined.size(), 4u);    // log2(10) levels, not the 9 of the grid
}

// docs/stress.md's table of defaults and src/stress/default.yaml stay in step: every leaf but the effects is
// documented with its value.
TEST(StressSpec, TheDocumentedDefaultsAreTheEmbeddedOnes) {
  std::map<std::string, std::string> documented =
      ipbench::test::documented_defaults(std::string(IPBENCH_SOURCE_DIR) + "/docs/stress.md", "stress-defaults");
  const YAML::Node defaults = YAML::Load(stress_default_text());
  std::function<void(const YAML::Node&, const std::string&)> check = [&](const YAML::Node& n, const std::string& path) {
    for (const auto& kv : n) {
      const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
      if (key == "effects") continue;
      if (kv.second.IsMap() && kv.second.size() > 0) {
        check(kv.second, key);
        continue;
      }
      ASSERT_TRUE(documented.count(key)) << key << " is not in docs/stress.md's table";
      EXPECT_EQ(YAML::Dump(YAML::Load(documented[key])), YAML::Dump(kv.second)) << key;
      documented.erase(key);
    }
  };
  check(defaults, "");
  for (const auto& [k, v] : documented) ADD_FAILURE() << "docs/stress.md documents " << k << ", which has no default";
  // Every default effect names a category of the defaults.
  std::set<std::string> categories;
  for (const auto& c : defaults["categories"]) categories.insert(c.as<std::string>());
  for (const auto& e : defaults["effects"]) EXPECT_TRUE(categories.count(e.second["category"].as<std::string>())) << e.first;
}
