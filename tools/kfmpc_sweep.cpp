// The sweep behind kfmpc's defaults (controllers/kfmpc/README.md): Laguerre pole p, number of functions N,
// horizon T_p, exponential weighting, estimator weight Q2 and control period, on both plant presets. Each row is
// a design (gain, conditioning, quadrature, closed-loop poles) and two closed-loop runs with the project's own
// runner and metrics: scenarios/impulse_1N.yaml and scenarios/track_step_0p2m.yaml.
// Usage: kfmpc_sweep [--out DIR]   (default results/kfmpc_sweep); writes one CSV per sweep and summary.json.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "controllers/kfmpc/kfmpc.hpp"
#include "host/catalog.hpp"
#include "engine/work_pool.hpp"
#include "commands/commands.hpp"
#include "outputs/writers.hpp"

using namespace ipbench;

namespace {

const std::string kSource = IPBENCH_SOURCE_DIR;

/// One point of a sweep: the controller keys set on top of default.yaml (with its preset section).
struct Point {
  std::string preset;
  std::map<std::string, std::string> set;  // controllers.kfmpc.<key> = value
  double period_s = 0.01;
};

struct Row {
  Point point;
  bool design_ok = false;
  std::string error;
  double design_ms = 0, cond_Omega = NAN, quad_err_K = NAN, intervals = NAN, lqr_gap = NAN, eq30 = NAN;
  double sampled_radius = NAN, max_re_pole = NAN;
  std::string K;
  bool imp_failed = true, imp_settled = false;
  double imp_max_theta = NAN, imp_settling = NAN, imp_ss_theta = NAN, imp_max_u = NAN, imp_max_x = NAN;
  bool trk_failed = true;
  double trk_ss_err_pct = NAN, trk_max_theta = NAN;
  bool pass = false;
};

std::vector<std::string> overrides(const Point& p) {
  std::vector<std::string> o = {"control.period_s=" + std::to_string(p.period_s)};
  for (const auto& [k, v] : p.set) o.push_back("controllers.kfmpc." + k + "=" + v);
  return o;
}

sim::Metrics run(const std::string& scenario, const Point& p, bool* failed) {
  sim::ScenarioOverrides o;
  o.preset = p.preset;
  o.controllers = {"kfmpc"};
  o.set = overrides(p);
  const sim::RunResult r = host::load_experiment(kSource + "/scenarios/" + scenario, o).run(0);
  *failed = r.failure != sim::FailureReason::none;
  return r.metrics;
}

Row evaluate(const Point& p, bool simulate = true) {
  Row row;
  row.point = p;
  try {
    sim::ScenarioOverrides o;
    o.preset = p.preset;
    o.controllers = {"kfmpc"};
    o.set = overrides(p);
    const engine::Experiment ex = host::load_experiment(kSource + "/scenarios/impulse_1N.yaml", o);
    // The design alone, timed on a second configuration of the same entry.
    const auto t0 = std::chrono::steady_clock::now();
    const engine::ConfiguredController cc = ex.configure(ex.scenario().controllers.front());
    const auto t1 = std::chrono::steady_clock::now();
    row.design_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const nlohmann::json j = outputs::design_json(ex, cc);
    row.cond_Omega = j["scalars"]["cond_Omega"];
    row.quad_err_K = j["scalars"]["quadrature_error_K"];
    row.intervals = j["scalars"]["quadrature_intervals"];
    row.lqr_gap = j["scalars"]["lqr_gap"].is_number() ? j["scalars"]["lqr_gap"].get<double>() : NAN;
    row.eq30 = j["scalars"]["eq30_discrepancy"].is_number() ? j["scalars"]["eq30_discrepancy"].get<double>() : NAN;
    row.sampled_radius = j["scalars"]["sampled_spectral_radius"];
    double re = -std::numeric_limits<double>::infinity();
    for (const auto& pole : j["closed_loop_poles"]) re = std::max(re, pole[0].get<double>());
    row.max_re_pole = re;
    std::ostringstream k;
    k.precision(8);
    for (const auto& v : j["gains"]["K_mpc"][0]) k << (k.tellp() > 0 ? " " : "") << v.get<double>();
    row.K = k.str();
    row.design_ok = true;
  } catch (const std::exception& e) {
    row.error = e.what();
    return row;
  }
  if (!simulate) return row;
  try {
    const sim::Metrics m = run("impulse_1N.yaml", p, &row.imp_failed);
    row.imp_max_theta = m.max_abs_theta_rad;
    row.imp_settled = m.settled;
    row.imp_settling = m.settling_time_s;
    row.imp_ss_theta = m.steady_state_error_rad;
    row.imp_max_u = m.max_abs_u;
    row.imp_max_x = m.max_abs_x_m;
    const sim::Metrics t = run("track_step_0p2m.yaml", p, &row.trk_failed);
    row.trk_ss_err_pct = 100.0 * t.steady_state_error_x_m / 0.2;
    row.trk_max_theta = t.max_abs_theta_rad;
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  // The acceptance of issue 3, plus a stable sampled loop.
  row.pass = row.design_ok && !row.imp_failed && row.imp_settled && row.imp_max_theta <= 0.05 && !row.trk_failed &&
             row.trk_ss_err_pct < 2.0 && row.trk_max_theta <= 0.05 && row.sampled_radius < 1.0;
  return row;
}

std::string csv_header(const std::vector<std::string>& keys) {
  std::string h = "preset,period_s";
  for (const auto& k : keys) h += "," + k;
  return h + ",design_ok,pass,design_ms,K_mpc,lqr_gap,cond_Omega,quadrature_error_K,quadrature_intervals,"
             "eq30_discrepancy,sampled_spectral_radius,max_real_closed_loop_pole,impulse_failed,impulse_max_abs_theta_rad,"
             "impulse_settled,impulse_settling_time_s,impulse_steady_state_theta_rad,impulse_max_abs_u,"
             "impulse_max_abs_x_m,track_failed,track_steady_state_error_pct,track_max_abs_theta_rad,error\n";
}

std::string num(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string csv_row(const Row& r, const std::vector<std::string>& keys) {
  std::string s = r.point.preset + "," + num(r.point.period_s);
  for (const auto& k : keys) s += "," + r.point.set.at(k);
  std::string err = r.error;
  for (char& c : err)
    if (c == ',' || c == '\n' || c == '"') c = ' ';
  s += std::string(",") + (r.design_ok ? "1" : "0") + "," + (r.pass ? "1" : "0") + "," + num(r.design_ms) + "," + r.K +
       "," + num(r.lqr_gap) + "," + num(r.cond_Omega) + "," + num(r.quad_err_K) + "," + num(r.intervals) + "," +
       num(r.eq30) + "," + num(r.sampled_radius) + "," + num(r.max_re_pole) + "," + (r.imp_failed ? "1" : "0") + "," +
       num(r.imp_max_theta) + "," + (r.imp_settled ? "1" : "0") + "," + num(r.imp_settling) + "," +
       num(r.imp_ss_theta) + "," + num(r.imp_max_u) + "," + num(r.imp_max_x) + "," + (r.trk_failed ? "1" : "0") +
       "," + num(r.trk_ss_err_pct) + "," + num(r.trk_max_theta) + "," + err + "\n";
  return s;
}

nlohmann::json row_json(const Row& r) {
  nlohmann::json j = {{"preset", r.point.preset}, {"period_s", r.point.period_s}, {"pass", r.pass},
                      {"impulse_max_abs_theta_rad", r.imp_max_theta}, {"impulse_settling_time_s", r.imp_settling},
                      {"track_steady_state_error_pct", r.trk_ss_err_pct}, {"lqr_gap", r.lqr_gap},
                      {"cond_Omega", r.cond_Omega}, {"sampled_spectral_radius", r.sampled_radius}};
  for (const auto& [k, v] : r.point.set) j["set"][k] = v;
  return j;
}

/// Runs the points and writes DIR/name.csv.
std::vector<Row> sweep(const std::string& dir, const std::string& name, const std::vector<std::string>& keys,
                       const std::vector<Point>& points, bool simulate = true) {
  // One worker: the rows hold design wall times (design_ms), which parallel runs would inflate.
  const std::vector<Row> rows = engine::map_work<Row>(
      points.size(), [&](std::size_t i) { return evaluate(points[i], simulate); },
      {.jobs = 1, .unit = name + " points", .progress = &std::cerr});
  std::string out = csv_header(keys);
  for (const auto& r : rows) out += csv_row(r, keys);
  outputs::write_file_atomic(dir + "/" + name + ".csv", out);
  std::cerr << name << ": " << rows.size() << " points\n";
  return rows;
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = kSource + "/results/kfmpc_sweep";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) dir = argv[++i];
    else {
      std::cerr << "usage: kfmpc_sweep [--out DIR]\n";
      return 2;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> presets = {"paper", "ctms"};
  nlohmann::json summary;
  summary["description"] =
      "kfmpc parameter sweep (tools/kfmpc_sweep.cpp). Every row: design on the analytic model, then "
      "scenarios/impulse_1N.yaml and scenarios/track_step_0p2m.yaml with the project's runner and metrics. pass = no "
      "failure, impulse settled with max |theta| <= 0.05 rad, tracking steady-state error < 2 % with |theta| <= 0.05 "
      "rad, sampled-loop spectral radius < 1. Keys not swept keep controllers/kfmpc/default.yaml (with by_preset).";

  // 1. Estimator weight Q2 (Table 3: 0.01) at the default Laguerre parameters, R2 = 0.0025 as in Table 3.
  std::vector<Point> est;
  for (const auto& pr : presets)
    for (const char* q2 : {"0.01", "1", "100", "1e3", "1e4", "3e4", "1e5", "3e5", "1e6"})
      est.push_back({pr, {{"estimator.Q2", q2}}, 0.01});
  const auto est_rows = sweep(dir, "estimator", {"estimator.Q2"}, est);

  // 2. Laguerre grid: p, N, T_p, with and without exponential weighting (alpha from by_preset, or 0).
  std::vector<Point> lag;
  for (const auto& pr : presets)
    for (const char* p : {"3", "6", "9", "12"})
      for (const char* N : {"2", "4", "6", "8", "10"})
        for (const char* Tp : {"1", "2", "3"})
          for (const char* weighted : {"yes", "no"}) {
            Point pt{pr, {{"laguerre.p", p}, {"laguerre.N", N}, {"horizon_s", Tp}}, 0.01};
            const char* alpha = std::string(weighted) == "yes" ? (pr == "ctms" ? "6" : "2") : "0";
            pt.set.emplace("weighting.alpha", alpha);  // (not operator=: GCC 12 warns falsely, PR 105329)
            lag.push_back(pt);
          }
  const auto lag_rows =
      sweep(dir, "laguerre", {"laguerre.p", "laguerre.N", "horizon_s", "weighting.alpha"}, lag);

  // 3. Control period at the defaults.
  std::vector<Point> per;
  for (const auto& pr : presets)
    for (double T : {0.001, 0.002, 0.005, 0.01, 0.02, 0.04}) per.push_back({pr, {}, T});
  const auto per_rows = sweep(dir, "period", {}, per);

  // 4. Convergence to the LQR gain and conditioning, without and with weighting (designs only, no runs).
  std::vector<Point> lim;
  for (const auto& pr : presets)
    for (const char* N : {"4", "8", "12", "16", "24"})
      for (const char* Tp : {"1", "2", "3", "4", "6"})
        for (const char* weighted : {"yes", "no"}) {
          Point pt{pr, {{"laguerre.N", N}, {"horizon_s", Tp}}, 0.01};
          const char* alpha = std::string(weighted) == "yes" ? (pr == "ctms" ? "6" : "2") : "0";
            pt.set.emplace("weighting.alpha", alpha);  // (not operator=: GCC 12 warns falsely, PR 105329)
          lim.push_back(pt);
        }
  const auto lim_rows = sweep(dir, "lqr_limit", {"laguerre.N", "horizon_s", "weighting.alpha"}, lim, false);

  // Choice of Q2: the smallest value of the list (the closest to Table 3's 0.01) that passes on both presets with
  // a worst-case impulse peak of at most 0.04 rad (20 % inside the stable range).
  std::string q2_choice;
  for (const char* q2 : {"0.01", "1", "100", "1e3", "1e4", "3e4", "1e5", "3e5", "1e6"}) {
    bool ok = true;
    for (const auto& r : est_rows)
      if (r.point.set.at("estimator.Q2") == q2) ok = ok && r.pass && r.imp_max_theta <= 0.04;
    if (ok) {
      q2_choice = q2;
      break;
    }
  }
  summary["estimator_rule"] =
      "the smallest Q2 of the list that passes on both presets with worst-case impulse max |theta| <= 0.04 rad";
  summary["estimator_choice"] = {{"Q2", q2_choice}};

  // Choice of the Laguerre defaults: among the weighted grid points that pass on both presets, are within 0.1 % of
  // the LQR gain on both (the design is then its own infinite-horizon limit) with cond(Omega) < 1e6, and whose
  // worst-case impulse peak is within 2 % of the best such peak: the fewest Laguerre functions, then the shortest
  // horizon, then the smallest worst-case LQR gap.
  struct Candidate {
    std::string p, N, Tp;
    double worst_peak = 0, worst_gap = 0;
    bool ok = true;
  };
  std::map<std::string, Candidate> cand;
  for (const auto& r : lag_rows) {
    if (r.point.set.at("weighting.alpha") == "0") continue;
    const std::string key = r.point.set.at("laguerre.p") + "/" + r.point.set.at("laguerre.N") + "/" +
                            r.point.set.at("horizon_s");
    Candidate& c = cand[key];
    c.p = r.point.set.at("laguerre.p");
    c.N = r.point.set.at("laguerre.N");
    c.Tp = r.point.set.at("horizon_s");
    c.ok = c.ok && r.pass && r.lqr_gap < 1e-3 && r.cond_Omega < 1e6;
    c.worst_peak = std::max(c.worst_peak, r.imp_max_theta);
    c.worst_gap = std::max(c.worst_gap, r.lqr_gap);
  }
  double best = std::numeric_limits<double>::infinity();
  int passing = 0;
  for (const auto& [k, c] : cand)
    if (c.ok) {
      best = std::min(best, c.worst_peak);
      ++passing;
    }
  const Candidate* chosen = nullptr;
  auto before = [](const Candidate& a, const Candidate& b) {
    if (std::stoi(a.N) != std::stoi(b.N)) return std::stoi(a.N) < std::stoi(b.N);
    if (std::stod(a.Tp) != std::stod(b.Tp)) return std::stod(a.Tp) < std::stod(b.Tp);
    return a.worst_gap < b.worst_gap;
  };
  for (const auto& [k, c] : cand)
    if (c.ok && c.worst_peak <= 1.02 * best && (!chosen || before(c, *chosen))) chosen = &c;
  summary["laguerre_rule"] =
      "weighted grid points that pass on both presets with lqr_gap < 0.1 % and cond(Omega) < 1e6 on both; of those "
      "whose worst-case impulse peak is within 2 % of the best, the fewest Laguerre functions, then the shortest "
      "horizon, then the smallest worst-case lqr_gap";
  summary["laguerre_candidates_passing"] = passing;
  if (chosen)
    summary["laguerre_choice"] = {{"p", chosen->p}, {"N", chosen->N}, {"horizon_s", chosen->Tp},
                                  {"worst_case_impulse_peak_rad", chosen->worst_peak},
                                  {"worst_case_lqr_gap", chosen->worst_gap}, {"best_worst_case_peak_rad", best}};
  // Are the shipped defaults the choices of this sweep (the sweep ran with them)?
  {
    const engine::Catalog catalog = host::controller_catalog({});
    const auto kf = std::find_if(catalog.begin(), catalog.end(), [](const ControllerFactory& f) { return f.name == "kfmpc"; });
    const YAML::Node def = engine::controller_defaults(*kf, "");
    const double q2 = def["estimator"]["Q2"].as<double>();
    bool same = !q2_choice.empty() && std::abs(q2 - std::stod(q2_choice)) <= 1e-9 * q2;
    if (chosen)
      same = same && def["laguerre"]["p"].as<double>() == std::stod(chosen->p) &&
             def["laguerre"]["N"].as<int>() == std::stoi(chosen->N) &&
             def["horizon_s"].as<double>() == std::stod(chosen->Tp);
    else
      same = false;
    summary["defaults_match_choice"] = same;
  }
  nlohmann::json e = nlohmann::json::array();
  for (const auto& r : est_rows) e.push_back(row_json(r));
  summary["estimator"] = e;
  nlohmann::json pj = nlohmann::json::array();
  for (const auto& r : per_rows) pj.push_back(row_json(r));
  summary["period"] = pj;
  summary["elapsed_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["provenance"] = outputs::provenance_json();
  outputs::write_file_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  std::cerr << "wrote " << dir << " in " << fmt(summary["elapsed_s"].get<double>()) << " s\n";
  return 0;
}
