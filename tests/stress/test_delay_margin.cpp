// The ladder's breaking input delay of the linear controllers (lqr, hinf, pid, kfmpc on ctms) against the delay
// margin of their linearized loops, computed here independently of ipbench's own loop analysis: the plant from
// `ipbench linearize --json`, the controller's LTI form from `ipbench design --json`, the loop broken at the plant
// input, L(jw) = -K(jw) P(jw), by Eigen's complex solves on a frequency grid; at every gain crossover w_c the delay
// that closes its phase margin, PM / w_c; the margin is the smallest. A zero-order hold at the period T adds about
// T / 2 of delay (a discrete implementation somewhat more), so a stability criterion must break within
// [margin - T - 1 ms, margin + 1 ms]; the default criterion (within 0.05 rad and settled) breaks no later than the margin.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <map>

#include "run_binary.hpp"

namespace fs = std::filesystem;
using ipbench::test::read_json;
using ipbench::test::run_ipbench;
using ipbench::test::tmp_dir;
using ipbench::test::write_file;
using cd = std::complex<double>;

namespace {

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

Eigen::MatrixXd matrix(const nlohmann::json& j, Eigen::Index rows_if_empty = 0, Eigen::Index cols_if_empty = 0) {
  if (!j.is_array() || j.empty()) return Eigen::MatrixXd::Zero(rows_if_empty, cols_if_empty);
  if (!j[0].is_array()) {  // a vector: one column
    Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), 1);
    for (std::size_t i = 0; i < j.size(); ++i) m(static_cast<Eigen::Index>(i), 0) = j[i].get<double>();
    return m;
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    for (std::size_t k = 0; k < j[i].size(); ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k].get<double>();
  return m;
}

// The smallest PM / w_c over the gain crossovers of L(jw) = -K(jw) P(jw) [s].
double delay_margin_s(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Cy, const Eigen::MatrixXd& Ak,
                      const Eigen::MatrixXd& Bk, const Eigen::MatrixXd& Ck, const Eigen::MatrixXd& Dk) {
  auto loop = [&](double w) {
    const cd s(0.0, w);
    const Eigen::MatrixXcd P = Cy.cast<cd>() * (s * Eigen::MatrixXcd::Identity(A.rows(), A.rows()) - A.cast<cd>()).partialPivLu().solve(B.cast<cd>());
    Eigen::MatrixXcd K = Dk.cast<cd>();
    if (Ak.rows() > 0)
      K += Ck.cast<cd>() * (s * Eigen::MatrixXcd::Identity(Ak.rows(), Ak.rows()) - Ak.cast<cd>()).partialPivLu().solve(Bk.cast<cd>());
    return -(K * P)(0, 0);
  };
  double margin = INFINITY, prev_w = 1e-2, prev = std::log(std::abs(loop(prev_w)));
  for (int i = 1; i <= 60000; ++i) {
    const double w = 1e-2 * std::pow(1e5, i / 60000.0), now = std::log(std::abs(loop(w)));
    if ((now > 0) != (prev > 0)) {
      double lo = prev_w, hi = w;
      for (int k = 0; k < 80; ++k) {
        const double mid = std::sqrt(lo * hi);
        ((std::log(std::abs(loop(mid))) > 0) == (prev > 0) ? lo : hi) = mid;
      }
      const double wc = std::sqrt(lo * hi);
      double pm = std::arg(loop(wc)) + M_PI;  // the phase still to go to -180 deg, in [0, 2 pi)
      pm = std::fmod(std::fmod(pm, 2 * M_PI) + 2 * M_PI, 2 * M_PI);
      margin = std::min(margin, pm / wc);
    }
    prev = now;
    prev_w = w;
  }
  return margin;
}

}  // namespace

TEST(StressDelayMargin, TheBreakingInputDelayOfLinearControllersMatchesTheirLoopsDelayMargin) {
  const fs::path dir = tmp_dir("stress_delay_margin");
  const auto lin = run_ipbench("linearize --preset ctms --json");
  ASSERT_EQ(lin.code, 0) << lin.out;
  const nlohmann::json plant = nlohmann::json::parse(lin.out);
  const Eigen::MatrixXd A = matrix(plant["analytic"]["A"]), B = matrix(plant["analytic"]["B"]);
  ASSERT_EQ(A.rows(), 4);
  const std::vector<std::string> controllers = {"lqr", "hinf", "pid", "kfmpc"};
  std::map<std::string, double> margin;
  for (const auto& c : controllers) {
    const auto d = run_ipbench("design " + kScenario + " --preset ctms --controller " + c + " --json");
    ASSERT_EQ(d.code, 0) << d.out;
    const nlohmann::json j = nlohmann::json::parse(d.out);
    ASSERT_EQ(j["state_space_time_base"]["type"], "continuous") << c;
    const std::vector<std::string> inputs = j["state_space_input"].get<std::vector<std::string>>();
    const std::map<std::string, int> state{{"x", 0}, {"x_dot", 1}, {"theta", 2}, {"theta_dot", 3}};
    Eigen::MatrixXd Cy = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(inputs.size()), 4);
    for (std::size_t i = 0; i < inputs.size(); ++i) Cy(static_cast<Eigen::Index>(i), state.at(inputs[i])) = 1;
    const nlohmann::json& ss = j["state_space"];
    const Eigen::MatrixXd Dk = matrix(ss["D"]);
    const Eigen::MatrixXd Ak = matrix(ss["A"]), Bk = matrix(ss["B"], 0, Dk.cols()), Ck = matrix(ss["C"], Dk.rows(), 0);
    margin[c] = delay_margin_s(A, B, Cy, Ak, Bk, Ck, Dk);
    EXPECT_TRUE(std::isfinite(margin[c]) && margin[c] > 0.005) << c << ": " << margin[c];
  }
  std::string ctl;
  for (const auto& c : controllers) ctl += " --controller " + c;
  const double period_ms = 10.0;
  // A stability criterion (scenarios/stress/delay_margin.yaml): the pole must not fall over 20 s.
  const std::string stability = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/stress/delay_margin.yaml";
  auto r = run_ipbench("stress " + kScenario + " --spec " + stability + " --preset ctms" + ctl +
                       " --set duration_s=20 --no-figures --out " + (dir / "stability").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json s = read_json(dir / "stability" / "stress.json")["breaking_points"];
  // The default criterion: within 0.05 rad and settled by the end of the 6 s run.
  r = run_ipbench("stress " + kScenario + " --preset ctms" + ctl + " --no-figures --seeds 4 --out " + (dir / "default").string() +
                  " --spec " + write_file(dir / "default.yaml", "only: [input_delay]\ncategories: [delay]\n"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json d = read_json(dir / "default" / "stress.json")["breaking_points"];
  for (const auto& c : controllers) {
    const nlohmann::json& b = s[c]["input_delay"]["up"];
    ASSERT_FALSE(b["every_level_passed"].get<bool>()) << c;
    const double breaking_ms = b["level"].get<double>(), margin_ms = 1000 * margin[c];
    RecordProperty(c + "_delay_margin_ms", std::to_string(margin_ms));
    RecordProperty(c + "_breaking_delay_ms", std::to_string(breaking_ms));
    EXPECT_LE(breaking_ms, margin_ms + 1.0) << c;
    EXPECT_GE(breaking_ms, margin_ms - period_ms - 1.0) << c;
    const nlohmann::json& def = d[c]["input_delay"]["up"];
    if (!def["nominal_passed"].get<bool>()) continue;
    EXPECT_LE(def["level_text"] == "nominal" ? 0.0 : def["level"].get<double>(), breaking_ms) << c;
  }
}
