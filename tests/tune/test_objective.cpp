// The tuning objective: the `tuning:` block over its defaults (errors name file, key and what was expected) and the
// episode cost against integrals computed by hand on a synthetic trace.
#include <gtest/gtest.h>

#include "docs_table.hpp"
#include <cmath>
#include <fstream>
#include <functional>
#include <map>

#include "sim/scenario.hpp"
#include "tune/tune.hpp"

using namespace ipbench;
using namespace ipbench::tune;

namespace {

sim::Scenario scenario(const std::string& extra) {
  auto source = std::make_shared<ConfigSource>();
  source->file = "tune_test.yaml";
  const YAML::Node root = load_yaml_string("controllers: {lqr: {}}\n" + extra, source->file);
  return sim::parse_scenario(root, source, {});
}

std::string spec_error(const std::string& extra, const SpecOverrides& o = {}) {
  try {
    tuning_spec(scenario(extra), o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TuningSpec, DefaultsComeFromTheEmbeddedFileAndTheBudgetIsWholeGenerations) {
  const TuningSpec t = tuning_spec(scenario(""), {});
  const YAML::Node d = load_yaml_string(default_tuning_yaml(), "default.yaml");
  EXPECT_EQ(t.budget_episodes, d["budget_episodes"].as<int>());
  EXPECT_EQ(t.population, d["population"].as<int>());
  EXPECT_EQ(t.seeds.size(), d["episodes"]["seeds"].size());
  EXPECT_EQ(t.cost.theta_weight, d["cost"]["theta_weight"].as<double>());
  EXPECT_FALSE(t.front.enabled);
  // Whole generations of the population per restart, the same count for every controller.
  EXPECT_EQ(t.candidates_per_restart() % t.population, 0);
  EXPECT_LE(t.episodes_used(), t.budget_episodes);
  EXPECT_GT(t.episodes_used() + t.population * t.restarts * static_cast<int>(t.seeds.size()), t.budget_episodes);
  SpecOverrides o;
  o.budget_episodes = 100;
  o.front = true;
  const TuningSpec u = tuning_spec(scenario("tuning: {restarts: 2, population: 8, episodes: {seeds: [5]}}"), o);
  EXPECT_EQ(u.candidates_per_restart(), 48);  // 100 / (2 x 1) = 50 -> 6 generations of 8
  EXPECT_EQ(u.episodes_used(), 96);
  EXPECT_TRUE(u.front.enabled);
  EXPECT_EQ(u.resolved["budget_episodes"].as<int>(), 100);
}

TEST(TuningSpec, BadBlocksAreOneLineErrors) {
  EXPECT_NE(spec_error("tuning: {test_seeds: [1001]}").find("tuning.test_seeds: expected seeds disjoint from episodes.seeds"),
            std::string::npos);
  EXPECT_NE(spec_error("tuning: {population: 10}").find("tuning.population: expected a multiple of 4"), std::string::npos);
  EXPECT_NE(spec_error("tuning: {budget_episodes: 20}").find("tuning.budget_episodes: expected at least 2 generations"),
            std::string::npos);
  EXPECT_NE(spec_error("tuning: {cost: {theta_weight: -1}}").find("tuning.cost.theta_weight"), std::string::npos);
  EXPECT_NE(spec_error("tuning: {front: {effort: power}}").find("tuning.front.effort"), std::string::npos);
  EXPECT_NE(spec_error("tuning: {budget: 3}").find("tuning.budget"), std::string::npos);  // an unknown key
  EXPECT_NE(spec_error("tuning: [1, 2]").find("tuning: expected a mapping"), std::string::npos);
  for (const std::string& e : {spec_error("tuning: {population: 10}"), spec_error("tuning: {budget: 3}")}) {
    EXPECT_NE(e.find("tune_test.yaml"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(EpisodeScore, IntegralsMatchAConstantTraceAndThePenaltyIsGraded) {
  const sim::Scenario s = scenario("duration_s: 2.0\nplant: {timestep_s: 0.001}\n");
  sim::RunResult r;
  r.columns = {"t", "x", "x_dot", "theta", "theta_dot", "u", "F", "x_ref"};
  const std::size_t rows = 2000;
  for (std::size_t k = 0; k < rows; ++k) {
    const double row[] = {k * 0.001, 0.05, 0.0, 0.01, 0.0, -2.0, 0.0, 0.02};
    r.data.insert(r.data.end(), row, row + 8);
  }
  r.rows = rows;
  const CostWeights w{1e4, 100.0, 1.0, 100.0};
  const EpisodeScore e = score_episode(r, s, w);
  // 2 s of theta = 0.01 rad, x - r = 0.03 m, u = -2 N.
  EXPECT_NEAR(e.state_cost, (1e4 * 1e-4 + 100.0 * 9e-4) * 2.0, 1e-9);
  EXPECT_NEAR(e.energy_N2s, 8.0, 1e-9);
  EXPECT_NEAR(e.input_cost, 8.0, 1e-9);
  EXPECT_EQ(e.max_abs_u, 2.0);
  EXPECT_FALSE(e.failed);
  EXPECT_EQ(e.penalty, 0.0);
  // Failing at t = 0.5 s of 2 s: P (1 + 0.75); failing later costs less.
  r.failure = sim::FailureReason::theta_limit;
  r.failure_time_s = 0.5;
  EXPECT_NEAR(score_episode(r, s, w).penalty, 175.0, 1e-12);
  r.failure_time_s = 1.5;
  EXPECT_NEAR(score_episode(r, s, w).penalty, 125.0, 1e-12);
}

TEST(EpisodeScore, WithSeedRedrawsOnlyTheSeed) {
  const sim::Scenario s = scenario("seed: 3\n");
  const sim::Scenario t = with_seed(s, 77);
  EXPECT_EQ(t.seed, 77u);
  EXPECT_EQ(t.duration_s, s.duration_s);
  EXPECT_EQ(t.controllers.size(), s.controllers.size());
}

// docs/tuning.md's table of defaults and src/tune/default.yaml stay in step: every leaf is documented with its value.
TEST(TuningSpec, TheDocumentedDefaultsAreTheEmbeddedOnes) {
  std::map<std::string, std::string> documented =
      ipbench::test::documented_defaults(std::string(IPBENCH_SOURCE_DIR) + "/docs/tuning.md", "tuning-defaults");
  std::function<void(const YAML::Node&, const std::string&)> check = [&](const YAML::Node& n, const std::string& path) {
    for (const auto& kv : n) {
      const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
      if (kv.second.IsMap()) {
        check(kv.second, key);
        continue;
      }
      ASSERT_TRUE(documented.count(key)) << key << " is not in docs/tuning.md's table";
      const YAML::Node doc = load_yaml_string(documented[key], "docs/tuning.md");
      if (kv.second.IsSequence()) {
        ASSERT_TRUE(doc.IsSequence()) << key;
        ASSERT_EQ(doc.size(), kv.second.size()) << key;
        for (std::size_t i = 0; i < doc.size(); ++i) {
          try {
            EXPECT_EQ(doc[i].as<double>(), kv.second[i].as<double>()) << key;
          } catch (const YAML::Exception&) {  // a list of words
            EXPECT_EQ(doc[i].as<std::string>(), kv.second[i].as<std::string>()) << key;
          }
        }
      } else if (kv.second.IsNull()) {
        EXPECT_TRUE(doc.IsNull()) << key << ": documented " << documented[key] << ", the default is ~";
      } else {
        try {
          EXPECT_EQ(doc.as<double>(), kv.second.as<double>()) << key;
        } catch (const YAML::Exception&) {
          EXPECT_EQ(doc.as<std::string>(), kv.second.as<std::string>()) << key;
        }
      }
      documented.erase(key);
    }
  };
  check(load_yaml_string(default_tuning_yaml(), "default.yaml"), "");
  for (const auto& [k, v] : documented) ADD_FAILURE() << "docs/tuning.md documents " << k << ", which has no default";
}
