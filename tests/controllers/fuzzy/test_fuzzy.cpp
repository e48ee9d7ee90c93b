// The fuzzy controller: fuzzylite inference against hand-computed memberships and centroids, the control law
// built on it, the linear-equivalence tuning behind its defaults, the acceptance scenario, and rule-base errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <thread>

#include "../baselines1_test_util.hpp"
#include "controllers/fuzzy/fuzzy.hpp"

using namespace ipbench;
using ipbench::test::configure;

namespace fs = std::filesystem;

namespace {

controllers::FuzzyEngine builtin_engine() {
  controllers::FuzzyEngine e;
  e.load(controllers::builtin_fuzzy_rule_base(), controllers::kFuzzyInputs, controllers::kFuzzyOutputs);
  return e;
}

std::array<double, 2> infer(controllers::FuzzyEngine& e, double th, double thd, double x, double xd) {
  const double in[4] = {th, thd, x, xd};
  std::array<double, 2> out{};
  EXPECT_TRUE(e.evaluate(in, out.data()));
  return out;
}

// Triangle membership with feet a, c and peak b (the rule base's terms: peaks at -1, -0.5, 0, 0.5, 1).
double tri(double v, double a, double b, double c) {
  if (v <= a || v >= c) return 0.0;
  return v < b ? (v - a) / (b - a) : (c - v) / (c - b);
}

fs::path tmp(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP);
  fs::create_directories(d);
  return d / name;
}

std::string builtin_text() { return controllers::builtin_fuzzy_rule_base().text; }

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

int line_of(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  return p == std::string::npos ? -1 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + p, '\n'));
}

// Configures the fuzzy controller with a rule-base file; returns the ConfigError message ("" if accepted).
std::string error_of(const std::string& fll_text, const std::string& file) {
  const std::string path = tmp(file).string();
  ipbench::test::write_text(path, fll_text);
  try {
    configure("fuzzy", "paper", "{rule_base: " + path + "}");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FuzzyRuleBase, InferenceMatchesHandComputedMembershipsAndCentroid) {
  controllers::FuzzyEngine e = builtin_engine();
  // theta_n = 0.3: Z = 0.4, PS = 0.6; theta_dot_n = 0.1: Z = 0.8, PS = 0.2. Product activations:
  // (Z,Z) 0.32 -> Z (centre 0), (Z,PS) 0.08 -> NS (-0.5), (PS,Z) 0.48 -> NS, (PS,PS) 0.12 -> NB (-1).
  // The output terms have equal areas, so the centroid of their activation-scaled sum is the
  // activation-weighted mean of the centres: (0.32*0 - 0.56*0.5 - 0.12*1) / 1.0 = -0.4.
  EXPECT_NEAR(tri(0.3, -0.5, 0, 0.5), 0.4, 1e-15);
  EXPECT_NEAR(tri(0.3, 0, 0.5, 1), 0.6, 1e-15);
  auto out = infer(e, 0.3, 0.1, 0.0, 0.0);
  EXPECT_NEAR(out[0], -0.4, 1e-9);
  EXPECT_NEAR(out[1], 0.0, 1e-9);
  // Cart block, same inputs, opposite sign of the table: +0.4.
  out = infer(e, 0.0, 0.0, 0.3, 0.1);
  EXPECT_NEAR(out[0], 0.0, 1e-9);
  EXPECT_NEAR(out[1], 0.4, 1e-9);
  // theta_n = -0.7: NB 0.4, NS 0.6; theta_dot_n = 0.2: Z 0.6, PS 0.4. Rules (index sum -> output):
  // (NB,Z) 0.24 -> PB (+1), (NB,PS) 0.16 -> PS (+0.5), (NS,Z) 0.36 -> PS, (NS,PS) 0.24 -> Z: 0.24 + 0.26 = 0.5.
  out = infer(e, -0.7, 0.2, 0.0, 0.0);
  EXPECT_NEAR(out[0], 0.24 * 1.0 + (0.16 + 0.36) * 0.5, 1e-9);
  // The clipped table saturates: (0.75, 0.75) fires only rules whose index sum is >= 2 -> NB, i.e. -1.
  out = infer(e, 0.75, 0.75, 0.0, 0.0);
  EXPECT_NEAR(out[0], -1.0, 1e-9);
  // lock-range clamps inputs to the universe: 5 behaves as 1.
  EXPECT_NEAR(infer(e, 5.0, 0.0, 0.0, 0.0)[0], infer(e, 1.0, 0.0, 0.0, 0.0)[0], 1e-12);
  EXPECT_NEAR(infer(e, 5.0, 0.0, 0.0, 0.0)[0], -1.0, 1e-9);
}

TEST(FuzzyRuleBase, IsLinearInsideItsTableWithUnitSlopes) {
  controllers::FuzzyEngine e = builtin_engine();
  const Eigen::Matrix<double, 2, 4> J = controllers::fuzzy_jacobian_at_origin(e);
  Eigen::Matrix<double, 2, 4> expected;
  expected << -1, -1, 0, 0, 0, 0, 1, 1;
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), 1e-9);
  for (double a : {-0.45, -0.2, 0.05, 0.33})
    for (double b : {-0.4, 0.1, 0.25}) EXPECT_NEAR(infer(e, a, b, 0, 0)[0], -(a + b), 1e-9) << a << " " << b;
}

TEST(FuzzyController, ComputesTheScaledRuleBaseOnFilteredDerivatives) {
  auto cc = configure("fuzzy", "ctms",
                      "{universes: {theta_rad: 0.1, theta_dot_radps: 2.0, x_m: 0.5, x_dot_mps: 1.0}, "
                      "output_gains: {pendulum_N: 10, cart_N: 4}, derivative_filter: {theta_s: 0.05, x_s: 0.1}}");
  auto u_at = [&](double x, double th) {
    const double y[2] = {x, th};
    StepInput in;
    in.y = y;
    in.num_outputs = 2;
    double u = 0;
    EXPECT_EQ(cc.controller->compute(in, u), StepStatus::ok);
    return u;
  };
  // First sample: derivatives start at 0 (bumpless), u = 10 * -(0.02 / 0.1) + 4 * (0.05 / 0.5) = -1.6.
  EXPECT_NEAR(u_at(0.05, 0.02), -1.6, 1e-9);
  // Second sample, theta steps to 0.03: d/dt theta_f = (0.03 - 0.02) / 0.05 = 0.2 rad/s (x unchanged).
  EXPECT_NEAR(u_at(0.05, 0.03), 10 * -(0.3 + 0.2 / 2.0) + 4 * 0.1, 1e-9);
  const Eigen::MatrixXd K = ipbench::test::gain(cc, "small_signal_state_feedback_K");
  EXPECT_NEAR(K(0, 0), -4 / 0.5, 1e-6);
  EXPECT_NEAR(K(0, 1), -4 / 1.0, 1e-6);
  EXPECT_NEAR(K(0, 2), 10 / 0.1, 1e-6);
  EXPECT_NEAR(K(0, 3), 10 / 2.0, 1e-6);
}

TEST(FuzzyController, KeepsThetaWithinTheStableRangeThroughImpulse1N) {
  for (const std::string preset : {"paper", "ctms"}) ipbench::test::expect_impulse_acceptance("fuzzy", preset);
}

TEST(FuzzyController, BadRuleBasesAreConfigErrorsNamingFileAndLine) {
  const std::string good = builtin_text();
  struct Case {
    std::string name, text, expect;
    int line;  // expected line in the message, 0 = none
  };
  const std::string bad_term = replace_once(good, "term: PS Triangle 0.000 0.500 1.000", "term: PS Triangel 0.000 0.500 1.000");
  const std::string bad_number = replace_once(good, "term: Z Triangle -0.500 0.000 0.500", "term: Z Triangle -0.500 zero 0.500");
  const std::string bad_key = replace_once(good, "  lock-range: true", "  lock-rnage: true");
  const std::string bad_rule = replace_once(good, "if theta is Z and theta_dot is Z then u_pendulum is Z",
                                            "if theta is Z and theta_dot is Z then u_pendulum is ZZ");
  const std::string missing_rule = replace_once(good, "  rule: if theta is NB and theta_dot is NB then u_pendulum is PB\n", "");
  const std::string extra = good + "InputVariable: wind\n  range: -1 1\n  term: Z Triangle -1 0 1\n";
  std::string flipped = good;  // pendulum table with the destabilizing sign
  flipped = std::regex_replace(flipped, std::regex("(then u_pendulum is )N"), "$1Q");
  flipped = std::regex_replace(flipped, std::regex("(then u_pendulum is )P"), "$1N");
  flipped = std::regex_replace(flipped, std::regex("(then u_pendulum is )Q"), "$1P");
  const std::vector<Case> cases = {
      {"bad_term.fll", bad_term, "Triangel", line_of(bad_term, "Triangel")},
      {"bad_number.fll", bad_number, "zero", line_of(bad_number, "zero")},
      {"bad_key.fll", bad_key, "lock-rnage", line_of(bad_key, "lock-rnage")},
      {"bad_rule.fll", bad_rule, "ZZ", line_of(bad_rule, "is ZZ")},
      {"missing_rule.fll", missing_rule, "no rule fires", 0},
      {"extra.fll", extra, "wind", 0},
      {"flipped.fll", flipped, "must decrease with theta", 0},
      {"empty.fll", "", "rule base", 0},
  };
  for (const auto& c : cases) {
    const std::string what = error_of(c.text, c.name);
    ASSERT_FALSE(what.empty()) << c.name << " was accepted";
    const std::string where = tmp(c.name).string() + (c.line > 0 ? ":" + std::to_string(c.line) + ":" : ":");
    EXPECT_EQ(what.rfind(where, 0), 0u) << c.name << ": " << what;
    EXPECT_NE(what.find(c.expect), std::string::npos) << c.name << ": " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << c.name << ": " << what;
  }
  // A file that does not exist names the scenario's key.
  try {
    configure("fuzzy", "paper", "{rule_base: /nonexistent/rules.fll}");
    ADD_FAILURE() << "accepted a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fuzzy_test.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rules.fll"), std::string::npos) << e.what();
  }
  // The in-tree file is the embedded default, and loading it by path gives the same controller.
  EXPECT_EQ(ipbench::test::read_text(std::string(IPBENCH_SOURCE_DIR) + "/controllers/fuzzy/rules.fll"), good);
  EXPECT_EQ(error_of(good, "copy.fll"), "");
}

TEST(FuzzyController, BadBlocksAreConfigErrors) {
  for (const std::string b : {"{universes: {theta_rad: 0}}", "{output_gains: {pendulum_N: -1}}",
                              "{derivative_filter: {theta_s: fast}}", "{universes: {phi: 1}}", "{rule_base: [a]}"})
    EXPECT_THROW(configure("fuzzy", "paper", b), ConfigError) << b;
}

TEST(FuzzyController, CommandLineExitsWith2AndOneLineOnABadRuleBase) {
  const std::string path = tmp("cli_bad.fll").string();
  ipbench::test::write_text(path, replace_once(builtin_text(), "range: -1.000 1.000", "range: -1.000 one"));
  const std::string cmd = std::string(IPBENCH_BIN) + " run " + IPBENCH_SOURCE_DIR +
                          "/scenarios/impulse_1N.yaml --controller fuzzy --out " + tmp("cli_out").string() +
                          " --set controllers.fuzzy.rule_base=" + path + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(out.find(path + ":"), std::string::npos) << out;
  EXPECT_NE(out.find("one"), std::string::npos) << out;
}

TEST(FuzzyController, ConcurrentRunsOnThreadsGiveTheSequentialResults) {
  // table4 runs controllers on a pool of threads: fuzzylite engines are per controller, so runs must not interact.
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {"fuzzy", "ctms"}, {"fsmc", "paper"}, {"fuzzy", "paper"}, {"fsmc", "ctms"}};
  std::vector<sim::RunResult> sequential, parallel(jobs.size());
  for (const auto& [c, p] : jobs) sequential.push_back(ipbench::test::run_scenario("impulse_1N.yaml", c, p));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < jobs.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = ipbench::test::run_scenario("impulse_1N.yaml", jobs[i].first, jobs[i].second); });
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(parallel[i].data, sequential[i].data) << jobs[i].first << " " << jobs[i].second;
    EXPECT_EQ(parallel[i].metrics.max_abs_theta_rad, sequential[i].metrics.max_abs_theta_rad);
  }
}
