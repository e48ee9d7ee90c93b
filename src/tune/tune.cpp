#include "tune/tune.hpp"

#include <fmt/format.h>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "host/catalog.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "outputs/metric_json.hpp"
#include "engine/controller_runs.hpp"
#include "engine/plant_samples.hpp"
#include "study/record.hpp"
#include "study/study.hpp"
#include "tune/tune_report.hpp"
#include "tune_default_yaml.hpp"

namespace ipbench::tune {
namespace fs = std::filesystem;
using nlohmann::json;

const char* default_tuning_yaml() { return tune_default_yaml; }

const char* front_objective_name(FrontObjective o) {
  switch (o) {
    case FrontObjective::settling: return "settling";
    case FrontObjective::peak: return "peak";
    case FrontObjective::state_cost: return "state_cost";
  }
  return "?";
}

int TuningSpec::episodes_per_candidate() const {
  return static_cast<int>(seeds.size()) * std::max(1, plants) * std::max<int>(1, static_cast<int>(variants.size()));
}

int TuningSpec::episodes_per_validation() const {
  return static_cast<int>(validation_seeds.size()) * std::max(1, plants) *
         std::max<int>(1, static_cast<int>(variants.size()));
}

int TuningSpec::candidates_per_restart(int budget) const {
  const int per_restart = budget / (restarts * episodes_per_candidate());
  return population * (per_restart / population);
}

int TuningSpec::candidates_per_restart() const { return candidates_per_restart(budget_episodes); }

int TuningSpec::episodes_used() const { return candidates_per_restart() * restarts * episodes_per_candidate(); }

int TuningSpec::front_runs() const {
  return front.method == FrontMethod::per_level ? 2 * static_cast<int>(front.levels.size()) : 1;
}

int TuningSpec::front_candidates_per_run() const {
  const int per_run = front.budget_episodes / (front_runs() * restarts * episodes_per_candidate());
  return front.population * (per_run / front.population);
}

int TuningSpec::front_episodes_used() const {
  return front.enabled ? front_candidates_per_run() * front_runs() * restarts * episodes_per_candidate() : 0;
}

namespace {

std::vector<std::uint64_t> seed_list(ConfigBlock& b, const std::string& key) {
  std::vector<std::uint64_t> out;
  for (const auto& text : b.get_string_list(key, {})) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(text, &used);
      if (used != text.size() || v < 0) throw std::invalid_argument(text);
      out.push_back(static_cast<std::uint64_t>(v));
    } catch (const std::exception&) {
      b.fail(key, "a list of non-negative integer seeds");
    }
  }
  if (out.empty()) b.fail(key, "at least one seed");
  return out;
}

std::vector<double> number_list(ConfigBlock& b, const std::string& key) {
  std::vector<double> out;
  for (const auto& text : b.get_string_list(key, {})) {
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used != text.size() || !(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(text);
      out.push_back(v);
    } catch (const std::exception&) {
      b.fail(key, "a list of positive numbers");
    }
  }
  return out;
}

}  // namespace

TuningSpec tuning_spec(const sim::Scenario& s, const SpecOverrides& o) {
  static const char* kDefaultsFile = "src/tune/default.yaml";
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = kDefaultsFile;
  const YAML::Node defaults = load_yaml_string(tune_default_yaml, kDefaultsFile);
  const YAML::Node& user = s.tuning;
  if (user.IsDefined() && !user.IsNull() && !user.IsMap())
    throw ConfigError(s.file + ":" + std::to_string(user.Mark().line + 1) +
                      ": tuning: expected a mapping of tuning settings (docs/tuning.md)");
  ConfigBlock b(s.tuning, s.source, "tuning", defaults, defaults_source);
  TuningSpec t;
  t.budget_episodes = b.get_int("budget_episodes", Range::closed(1, 100000000));
  if (o.budget_episodes) t.budget_episodes = *o.budget_episodes;
  t.seed = static_cast<std::uint64_t>(b.get_int("seed", Range::non_negative()));
  if (o.seed) t.seed = *o.seed;
  t.restarts = b.get_int("restarts", Range::closed(1, 1000));
  t.population = b.get_int("population", Range::closed(8, 10000));
  if (t.population % 4) b.fail("population", "a multiple of 4 (NSGA-II pairs its parents)");
  t.step_size = b.get_double("step_size", Range{0.0, 1.0, true});
  ConfigBlock ep = b.child("episodes");
  t.seeds = seed_list(ep, "seeds");
  t.plants = ep.get_int("plants", Range::closed(0, 10000));
  t.plant_uncertainty = ep.get_double("plant_uncertainty", Range{0.0, 1.0, true}.finite());
  t.plant_seed = static_cast<std::uint64_t>(ep.get_int("plant_seed", Range::non_negative()));
  // variants: a list of lists of KEY=VALUE assignments (each checked when its scenario is loaded).
  if (const YAML::Node v = ep.value("variants"); v.IsDefined() && !v.IsNull()) {
    if (!v.IsSequence()) ep.fail("variants", "a list of variants, each a list of KEY=VALUE assignments");
    for (const YAML::Node& item : v) {
      if (!item.IsSequence()) ep.fail("variants", "a list of variants, each a list of KEY=VALUE assignments ([] for the scenario alone)");
      std::vector<std::string> sets;
      for (const YAML::Node& a : item) {
        const std::string text = a.IsScalar() ? a.as<std::string>() : std::string();
        if (text.find('=') == std::string::npos || text.front() == '=')
          ep.fail("variants", "KEY=VALUE assignments (as for --set)");
        sets.push_back(text);
      }
      t.variants.push_back(std::move(sets));
    }
  }
  ep.finish();
  t.validation_seeds = seed_list(b, "validation_seeds");
  t.test_seeds = seed_list(b, "test_seeds");
  auto disjoint = [&](const char* key, const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& other,
                      const char* other_key) {
    for (auto v : a)
      if (std::find(other.begin(), other.end(), v) != other.end())
        b.fail(key, fmt::format("seeds disjoint from {} (both hold {})", other_key, v));
  };
  disjoint("test_seeds", t.test_seeds, t.seeds, "episodes.seeds");
  disjoint("validation_seeds", t.validation_seeds, t.seeds, "episodes.seeds");
  disjoint("validation_seeds", t.validation_seeds, t.test_seeds, "test_seeds");
  for (const auto& text : b.get_string_list("budget_curve", {})) {
    int v = 0;
    try {
      std::size_t used = 0;
      v = std::stoi(text, &used);
      if (used != text.size() || v <= 0) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      b.fail("budget_curve", "a list of positive episode counts");
    }
    t.budget_curve.push_back(v);
  }
  ConfigBlock c = b.child("cost");
  t.cost.theta_weight = c.get_double("theta_weight", Range::non_negative().finite());
  t.cost.x_weight = c.get_double("x_weight", Range::non_negative().finite());
  t.cost.u_weight = c.get_double("u_weight", Range::non_negative().finite());
  t.cost.failure_penalty = c.get_double("failure_penalty", Range::positive().finite());
  c.finish();
  ConfigBlock f = b.child("front");
  t.front.enabled = f.get_bool("enabled", false) || o.front;
  t.front.effort_is_energy = f.get_string("effort", std::vector<std::string>{"energy", "max_u"}) == "energy";
  t.front.method = f.get_string("method", std::vector<std::string>{"per_level", "nsga2"}) == "nsga2" ? FrontMethod::nsga2
                                                                                                 : FrontMethod::per_level;
  // ~ (null): twice the scalar budget.
  const YAML::Node front_budget = f.value("budget_episodes");
  t.front.budget_episodes = front_budget.IsDefined() && !front_budget.IsNull()
                                ? f.get_int("budget_episodes", Range::closed(1, 100000000))
                                : 2 * t.budget_episodes;
  t.front.effort_margin = f.get_double("effort_margin", Range{0.0, 0.5, true}.finite());
  t.front.population = f.get_int("population", Range::closed(8, 10000));
  if (t.front.population % 4) f.fail("population", "a multiple of 4 (NSGA-II pairs its parents)");
  for (const std::string& word : f.get_string_list("objectives", {}, {"settling", "peak", "state_cost"})) {
    const FrontObjective o = word == "settling" ? FrontObjective::settling
                             : word == "peak"   ? FrontObjective::peak
                                                : FrontObjective::state_cost;
    if (std::find(t.front.objectives.begin(), t.front.objectives.end(), o) != t.front.objectives.end())
      f.fail("objectives", "distinct objectives");
    t.front.objectives.push_back(o);
  }
  if (t.front.objectives.empty()) f.fail("objectives", "at least one of settling, peak, state_cost");
  t.front.levels = number_list(f, "levels");
  std::sort(t.front.levels.begin(), t.front.levels.end());
  t.front.finalists = f.get_int("finalists", Range::closed(1, 10000));
  t.front.max_points = f.get_int("max_points", Range::closed(2, 1000));
  f.finish();
  b.finish();
  for (int v : t.budget_curve)
    if (v < t.population * t.restarts * t.episodes_per_candidate())
      throw ConfigError(fmt::format("{}: tuning.budget_curve: expected budgets of at least one generation = {} episodes, got {}",
                                    s.file, t.population * t.restarts * t.episodes_per_candidate(), v));
    else if (v > t.budget_episodes)
      throw ConfigError(fmt::format("{}: tuning.budget_curve: expected budgets up to budget_episodes = {}, got {}", s.file,
                                    t.budget_episodes, v));
  const int minimum = 2 * t.population * t.restarts * t.episodes_per_candidate();
  const int front_minimum = 2 * t.front.population * t.restarts * t.episodes_per_candidate();
  if (t.front.enabled && t.front.budget_episodes < front_minimum * t.front_runs())
    throw ConfigError(fmt::format(
        "{}: tuning.front.budget_episodes: expected at least 2 generations in each of the front's {} runs = {} "
        "episodes, got {} (with --budget B the front gets 2 B unless tuning.front.budget_episodes says otherwise)",
        s.file, t.front_runs(), front_minimum * t.front_runs(), t.front.budget_episodes));
  if (t.budget_episodes < minimum)
    throw ConfigError(fmt::format(
        "{}: tuning.budget_episodes: expected at least 2 generations = 2 x population {} x restarts {} x episodes per "
        "candidate {} = {} episodes, got {}",
        s.file, t.population, t.restarts, t.episodes_per_candidate(), minimum, t.budget_episodes));
  t.resolved = b.resolved();
  t.resolved["budget_episodes"] = t.budget_episodes;
  t.resolved["seed"] = t.seed;
  t.resolved["front"]["enabled"] = t.front.enabled;
  t.resolved["front"]["budget_episodes"] = t.front.budget_episodes;
  return t;
}

EpisodeScore score_episode(const sim::RunResult& r, const sim::Scenario& s, const CostWeights& w) {
  EpisodeScore e;
  const auto col = [&](const char* name) -> int {
    const auto it = std::find(r.columns.begin(), r.columns.end(), name);
    return it == r.columns.end() ? -1 : static_cast<int>(it - r.columns.begin());
  };
  const int cx = col("x"), cth = col("theta"), cu = col("u"), cr = col("x_ref");
  const std::size_t n = r.columns.size();
  // The run's trace has one row per physics step.
  const double dt = s.plant.timestep_s ? *s.plant.timestep_s : (r.rows > 1 ? r.data[n] - r.data[0] : 0.0);
  if (cx >= 0 && cth >= 0 && cu >= 0) {
    for (std::size_t k = 0; k < r.rows; ++k) {
      const double* row = r.data.data() + k * n;
      const double ex = row[cx] - (cr >= 0 ? row[cr] : 0.0);
      e.state_cost += (w.theta_weight * row[cth] * row[cth] + w.x_weight * ex * ex) * dt;
      e.energy_N2s += row[cu] * row[cu] * dt;
      e.max_abs_u = std::max(e.max_abs_u, std::abs(row[cu]));
    }
  }
  e.input_cost = w.u_weight * e.energy_N2s;
  e.failed = r.failure != sim::FailureReason::none;
  e.settled = r.metrics.settled && !e.failed;
  e.last_band_exit_s = e.failed ? s.duration_s : r.metrics.last_band_exit_s;
  if (e.failed) {
    const double reached = std::clamp(r.failure_time_s / s.duration_s, 0.0, 1.0);
    e.penalty = w.failure_penalty * (1.0 + (1.0 - reached));
  }
  // A diverging run can leave non-finite sums: the penalty stands for it.
  if (!std::isfinite(e.state_cost) || !std::isfinite(e.energy_N2s)) {
    e.state_cost = e.energy_N2s = e.input_cost = 0.0;
    e.failed = true;
    e.penalty = 2.0 * w.failure_penalty;
  }
  return e;
}

sim::Scenario with_seed(const sim::Scenario& scenario, std::uint64_t seed) {
  sim::Scenario s = scenario;
  s.seed = seed;
  s.disturbances.prepare(seed, s.duration_s);
  return s;
}

EpisodeSet make_episodes(const engine::Experiment& ex, const TuningSpec& spec,
                         const std::function<sim::Scenario(const std::vector<std::string>&)>& variant) {
  EpisodeSet set;
  // Per variant (or the scenario alone) and Monte Carlo plant (or the nominal one), every seed.
  auto fill = [&](const std::vector<std::uint64_t>& seeds, std::uint64_t plant_seed, std::vector<Episode>& out) {
    const int variants = static_cast<int>(spec.variants.size());
    for (int v = variants ? 0 : -1; v < variants; ++v) {
      const std::vector<std::string> variant_sets = v >= 0 ? spec.variants[static_cast<std::size_t>(v)] : std::vector<std::string>{};
      const sim::Scenario base = v >= 0 ? variant(variant_sets) : ex.scenario();
      const plant::CartPoleModel* base_model = &ex.model();
      if (v >= 0 && spec.plants == 0) {
        set.plants.push_back(std::make_unique<plant::CartPoleModel>(sim::load_plant(base)));
        base_model = set.plants.back().get();
      }
      if (spec.plants == 0) {
        for (auto seed : seeds) out.push_back({with_seed(base, seed), base_model, -1, v});
        continue;
      }
      for (int k = 0; k < spec.plants; ++k) {
        std::vector<std::string> sets = variant_sets;
        const auto plant_sets = engine::perturbed_plant_sets(ex.model().parameters(), plant_seed, k, spec.plant_uncertainty);
        sets.insert(sets.end(), plant_sets.begin(), plant_sets.end());
        const sim::Scenario s = variant(sets);
        set.plants.push_back(std::make_unique<plant::CartPoleModel>(sim::load_plant(s)));
        for (auto seed : seeds) out.push_back({with_seed(s, seed), set.plants.back().get(), k, v});
      }
    }
  };
  fill(spec.seeds, spec.plant_seed, set.tuning);
  fill(spec.validation_seeds, spec.plant_seed + 2, set.validation);
  fill(spec.test_seeds, spec.plant_seed + 1, set.test);
  return set;
}

namespace {

// One candidate's scores over the tuning episodes (means per episode).
struct CandidateScore {
  double cost = 0.0;        ///< the scalar objective: state + input + penalty
  double front_cost = 0.0;  ///< front objective 1: state + penalty
  double effort = 0.0;      ///< front objective 2: energy or max |u|, + penalty
  double peak_rad = 0.0;    ///< mean peak abs(theta) (for the front table's picks, on the tuning seeds)
  double settling_s = 0.0;  ///< mean settling time; NaN unless every episode settled
  double peak_objective = 0.0;      ///< mean peak abs(theta) [rad] + penalty: the front's peak objective
  double settling_worst = 0.0;      ///< the largest last exit from the band over the episodes [s] + penalty
  int failed_episodes = 0;
  std::string note;         ///< the first failure, or why the design failed
};

// Scores candidates and keeps the log of every one (the optimizers see only the unit box).
class Evaluator {
 public:
  Evaluator(const engine::Experiment& ex, const TuneTarget& target, const TuningSpec& spec,
            const std::vector<Episode>& episodes)
      : ex_(ex), target_(target), spec_(spec), episodes_(episodes) {}

  CandidateScore score(const YAML::Node& block, bool rethrow_config_error) const {
    CandidateScore c;
    const double K = static_cast<double>(episodes_.size());
    engine::ConfiguredController cc;
    try {
      cc = ex_.configure({target_.entry.name, target_.entry.type, block});
    } catch (const ConfigError& e) {
      if (rethrow_config_error) throw;
      // A design that fails costs its episodes like a failed run: budgets stay equal.
      c.failed_episodes = static_cast<int>(episodes_.size());
      c.cost = c.front_cost = c.effort = 2.0 * spec_.cost.failure_penalty;
      c.peak_objective = c.settling_worst = 2.0 * spec_.cost.failure_penalty;
      c.settling_s = std::nan("");
      c.note = e.what();
      return c;
    }
    for (const Episode& ep : episodes_) {
      const sim::Scenario& s = ep.scenario;
      const sim::RunResult r = engine::Experiment::run(*cc.controller, s, *ep.model);
      const EpisodeScore e = score_episode(r, s, spec_.cost);
      c.cost += (e.state_cost + e.input_cost + e.penalty) / K;
      c.front_cost += (e.state_cost + e.penalty) / K;
      c.effort += ((spec_.front.effort_is_energy ? e.energy_N2s : e.max_abs_u) + e.penalty) / K;
      c.peak_rad += r.metrics.max_abs_theta_rad / K;
      c.settling_s += (e.settled ? r.metrics.settling_time_s : std::nan("")) / K;
      c.peak_objective += (r.metrics.max_abs_theta_rad + e.penalty) / K;
      c.settling_worst = std::max(c.settling_worst, e.last_band_exit_s + e.penalty);
      if (e.failed) {
        if (c.failed_episodes == 0)
          c.note = fmt::format("seed {}{}: {} at t = {:.3f} s", s.seed, ep.plant >= 0 ? fmt::format(", plant {}", ep.plant) : "",
                               sim::failure_reason_name(r.failure), r.failure_time_s);
        ++c.failed_episodes;
      }
    }
    return c;
  }

  // Physical values of a unit-box point (integers rounded), and its score, logged.
  CandidateScore evaluate_unit(const pagmo::vector_double& u) {
    std::vector<double> values(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) values[i] = from_unit(target_.tunables[i], u[i]);
    const CandidateScore c = score(with_values(target_.base_block, target_.tunables, values), false);
    log(values, c);
    return c;
  }

  CandidateScore evaluate_default() {
    const CandidateScore c = score(target_.entry.block, true);
    log(target_.default_values, c);
    return c;
  }

  const json& candidates() const { return log_; }

 private:
  void log(const std::vector<double>& values, const CandidateScore& c) {
    json j = {{"values", values}, {"cost", c.cost}, {"front_cost", c.front_cost}, {"effort", c.effort},
              {"failed_episodes", c.failed_episodes}, {"peak_rad", c.peak_rad},
              {"settling_s", std::isfinite(c.settling_s) ? json(c.settling_s) : json(nullptr)},
              {"settling_worst", c.settling_worst}};
    if (!c.note.empty()) j["note"] = c.note;
    log_.push_back(std::move(j));
  }

  const engine::Experiment& ex_;
  const TuneTarget& target_;
  const TuningSpec& spec_;
  const std::vector<Episode>& episodes_;
  json log_ = json::array();
};

// pagmo's user-defined problems: the unit box of the tunables, scored by the shared evaluator.
struct ScalarProblem {
  std::shared_ptr<Evaluator> evaluator;
  std::size_t dimension = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const { return {evaluator->evaluate_unit(u).cost}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
};

// The front's objectives of a score: the declared ones, then the effort (each with the failure penalty in it).
pagmo::vector_double front_objectives(const CandidateScore& c, const FrontOptions& front) {
  pagmo::vector_double f;
  for (FrontObjective o : front.objectives)
    f.push_back(o == FrontObjective::settling ? c.settling_worst
                : o == FrontObjective::peak   ? c.peak_objective
                                              : c.front_cost);
  f.push_back(c.effort);
  return f;
}

struct FrontProblem {
  std::shared_ptr<Evaluator> evaluator;
  std::size_t dimension = 1;
  FrontOptions front;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    return front_objectives(evaluator->evaluate_unit(u), front);
  }
  pagmo::vector_double::size_type get_nobj() const { return front.objectives.size() + 1; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
};

// A per-level front run's objective: its metric (peak or settling, penalty included), multiplied up by how far the
// mean effort exceeds the level x (1 - margin), so CMA-ES is led back inside: 1 % over doubles it. Scale-free, so
// the same rule serves a metric in rad and one in s.
double level_objective(const CandidateScore& c, const TuningSpec& spec, const RunKind& kind) {
  // Settling: the worst episode, not the mean. A pick must settle on every validation seed, and a noise-driven late
  // exit from the 2 mrad floor of the band on one seed is what makes a mean over two seeds a lucky number.
  const double m = kind.metric == 0 ? c.peak_objective : c.settling_worst;
  const double bound = spec.front.levels[static_cast<std::size_t>(kind.level)] * (1.0 - spec.front.effort_margin);
  const double excess = std::max(0.0, c.effort / bound - 1.0);
  return m * (1.0 + 100.0 * excess);
}

struct LevelProblem {
  std::shared_ptr<Evaluator> evaluator;
  std::size_t dimension = 1;
  const TuningSpec* spec = nullptr;
  RunKind kind;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    return {level_objective(evaluator->evaluate_unit(u), *spec, kind)};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
};

// The seed of restart r: the same for every controller, so all start from the same draws of the unit box.
unsigned restart_seed(const TuningSpec& spec, int restart) {
  return static_cast<unsigned>((spec.seed + static_cast<std::uint64_t>(restart)) & 0xffffffffu);
}

}  // namespace

std::string optimize(const engine::Experiment& ex, const TuneTarget& target, const TuningSpec& spec,
                     const std::vector<Episode>& episodes, int restart, RunKind kind) {
  auto evaluator = std::make_shared<Evaluator>(ex, target, spec, episodes);
  const std::size_t n = target.tunables.size();
  const bool per_level = kind.front && spec.front.method == FrontMethod::per_level;
  // Per-level runs of one restart differ in their draws too: level and metric enter the seed.
  const unsigned seed = per_level ? restart_seed(spec, restart) + 7919u * static_cast<unsigned>(1 + 2 * kind.level + kind.metric)
                                  : restart_seed(spec, restart);
  const int population = kind.front ? spec.front.population : spec.population;
  const auto lambda = static_cast<pagmo::population::size_type>(population);
  const int generations = (kind.front ? spec.front_candidates_per_run() : spec.candidates_per_restart()) / population - 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  pagmo::vector_double default_unit(n);
  for (std::size_t i = 0; i < n; ++i) default_unit[i] = to_unit(target.tunables[i], target.default_values[i]);
  auto random_point = [&] {
    pagmo::vector_double u(n);
    for (auto& v : u) v = unit(rng);
    return u;
  };
  auto fill = [&](pagmo::population& pop, const std::function<pagmo::vector_double(const CandidateScore&)>& objectives) {
    // Restart 0 starts from the controller's defaults (scored exactly as configured, not through the box), so
    // "tuned" is never worse than "default" on the tuning episodes.
    if (restart == 0) pop.push_back(default_unit, objectives(evaluator->evaluate_default()));
    while (pop.size() < lambda) pop.push_back(random_point());
  };
  // Memory on: one evolve() call per generation keeps the adapted step and covariance; the tolerances are off so
  // every run spends its whole budget.
  auto cmaes = [&] { return pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, spec.step_size, 0.0, 0.0, true, true, seed)}; };
  if (!kind.front) {
    pagmo::population pop{pagmo::problem{ScalarProblem{evaluator, n}}, 0u, seed};
    fill(pop, [](const CandidateScore& c) { return pagmo::vector_double{c.cost}; });
    pagmo::algorithm algo = cmaes();
    for (int g = 0; g < generations; ++g) pop = algo.evolve(pop);
  } else if (per_level) {
    pagmo::population pop{pagmo::problem{LevelProblem{evaluator, n, &spec, kind}}, 0u, seed};
    fill(pop, [&](const CandidateScore& c) { return pagmo::vector_double{level_objective(c, spec, kind)}; });
    pagmo::algorithm algo = cmaes();
    for (int g = 0; g < generations; ++g) pop = algo.evolve(pop);
  } else {
    pagmo::population pop{pagmo::problem{FrontProblem{evaluator, n, spec.front}}, 0u, seed};
    fill(pop, [&](const CandidateScore& c) { return front_objectives(c, spec.front); });
    pagmo::algorithm algo{pagmo::nsga2(1u, 0.95, 10.0, 1.0 / static_cast<double>(std::max<std::size_t>(n, 1)), 20.0, seed)};
    for (int g = 0; g < generations; ++g) pop = algo.evolve(pop);
  }
  return evaluator->candidates().dump();
}

namespace {

// The metrics of a test episode's row, as metrics.json has them (test_summary() reads them back).
constexpr sim::MetricId kTestMetrics[] = {sim::MetricId::failed,          sim::MetricId::max_abs_theta_rad,
                                          sim::MetricId::settled,         sim::MetricId::settling_time_s,
                                          sim::MetricId::control_energy, sim::MetricId::max_abs_u,
                                          sim::MetricId::max_abs_x_m};

// Test-episode metrics of one block, per episode.
json test_block(const engine::Experiment& ex, const TuneTarget& target, const TuningSpec& spec,
                const std::vector<Episode>& episodes, const YAML::Node& block) {
  json out = json::array();
  engine::ConfiguredController cc;
  try {
    cc = ex.configure({target.entry.name, target.entry.type, block});
  } catch (const ConfigError& e) {
    for (const Episode& ep : episodes)
      out.push_back({{"seed", ep.scenario.seed}, {"plant", ep.plant}, {std::string(sim::metric(sim::MetricId::failed).name), true},
                     {"reason", std::string("design failed: ") + e.what()}});
    return out;
  }
  for (const Episode& ep : episodes) {
    const sim::Scenario& s = ep.scenario;
    const sim::RunResult r = engine::Experiment::run(*cc.controller, s, *ep.model);
    const EpisodeScore e = score_episode(r, s, spec.cost);
    json j = {{"seed", s.seed},
              {"plant", ep.plant},
              {"variant", ep.variant},
              {"reason", sim::failure_reason_name(r.failure)},
              {"cost", e.state_cost + e.input_cost + e.penalty}};
    for (const sim::MetricId id : kTestMetrics) j[std::string(sim::metric(id).name)] = outputs::metric_json(r, id);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

TuneTarget make_target(const engine::Experiment& ex, const sim::ControllerEntry& e) {
  const sim::Scenario& s = ex.scenario();
  auto it = std::find_if(ex.catalog().begin(), ex.catalog().end(), [&](const ControllerFactory& f) { return f.name == e.type; });
  if (it == ex.catalog().end())
    throw ConfigError(s.file + ": controllers." + e.name + ": unknown controller type '" + e.type + "'");
  TuneTarget t;
  t.entry = e;
  t.tunables = controller_tunables(*it);
  if (t.tunables.empty())
    throw ConfigError(it->default_source + ": tunables: controller '" + e.type +
                      "' declares no tunables, so it cannot be tuned (docs/tuning.md)");
  t.base_block = engine::merged_block(engine::controller_defaults(*it, ex.context().preset), e.block);
  for (const Tunable& tu : t.tunables) t.default_values.push_back(read_value(t.base_block, tu, it->default_source));
  with_values(t.base_block, t.tunables, t.default_values);  // every `also` key must exist too
  return t;
}

TuneStudy prepare_study(const TuneOptions& o) {
  engine::Experiment ex = host::load_experiment(o.scenario_path, o.overrides, o.plugins, engine::ConfigureWhen::later);
  const sim::Scenario& s = ex.scenario();
  TuningSpec spec = tuning_spec(s, o.spec);
  std::string out_dir = o.out_dir.empty() ? (fs::path("results") / "tuned" / s.name).string() : o.out_dir;
  // Every controller's tunables are checked against its block before anything runs: bad input is exit 2.
  std::vector<TuneTarget> targets;
  for (const sim::ControllerEntry& e : s.controllers) targets.push_back(make_target(ex, e));
  // Monte Carlo plants are loaded here, before any worker starts: a bad perturbed plant is bad input.
  EpisodeSet episodes = make_episodes(ex, spec, [&](const std::vector<std::string>& sets) {
    sim::ScenarioOverrides v = o.overrides;
    v.set.insert(v.set.end(), sets.begin(), sets.end());
    return sim::load_scenario(o.scenario_path, v);
  });
  std::vector<OptimizerItem> items;
  std::vector<std::string> ids;
  std::vector<RunKind> kinds{RunKind{}};
  if (spec.front.enabled && spec.front.method == FrontMethod::nsga2) kinds.push_back({true, -1, 0});
  if (spec.front.enabled && spec.front.method == FrontMethod::per_level)
    for (int l = 0; l < static_cast<int>(spec.front.levels.size()); ++l)
      for (int m = 0; m < 2; ++m) kinds.push_back({true, l, m});
  for (const RunKind& kind : kinds)
    for (std::size_t c = 0; c < targets.size(); ++c)
      for (int r = 0; r < spec.restarts; ++r) {
        items.push_back({c, r, kind});
        const std::string front = !kind.front      ? ""
                                  : kind.level < 0 ? "front/"
                                                   : fmt::format("front/{:g}/{}/", spec.front.levels[static_cast<std::size_t>(kind.level)],
                                                                 kind.metric == 0 ? "peak" : "settling");
        ids.push_back(fmt::format("tune/{}/{}{}", targets[c].entry.name, front, r));
      }
  study::StudyKey key;
  key.kind = "tune";
  key.spec = {{"scenario", outputs::yaml_text(ex.resolved_with({}))}, {"tuning", outputs::yaml_text(spec.resolved)}};
  key.overrides = {{"preset", o.overrides.preset ? json(*o.overrides.preset) : json(nullptr)},
                   {"sets", o.overrides.set},
                   {"controllers", o.overrides.controllers},
                   {"plugins", o.plugins},
                   {"budget", o.spec.budget_episodes ? json(*o.spec.budget_episodes) : json(nullptr)},
                   {"seed", o.spec.seed ? json(*o.spec.seed) : json(nullptr)},
                   {"front", o.spec.front}};
  key.plugins = host::plugin_fingerprints(ex.catalog());
  key.source = {{"scenario_file", fs::absolute(o.scenario_path).lexically_normal().string()}};
  return {std::move(ex), std::move(spec), std::move(out_dir), std::move(targets), std::move(episodes),
          std::move(items), std::move(ids), std::move(key)};
}

json run_optimizer_item(const TuneStudy& p, std::size_t i) {
  const OptimizerItem& it = p.items[i];
  return json::parse(optimize(p.ex, p.targets[it.target], p.spec, p.episodes.tuning, it.restart, it.kind));
}

int finish_study(const TuneOptions& o, const TuneStudy& p, const study::Records& runs, outputs::OutputFolder& out,
                 std::ostream& log) {
  const sim::Scenario& s = p.ex.scenario();
  const TuningSpec& spec = p.spec;
  const std::vector<TuneTarget>& targets = p.targets;
  const engine::IsolationOptions iso = engine::isolation_for(s, o.isolation);
  // Per controller: the candidates of every restart in order, the best of the scalar runs and the front archive.
  std::vector<ControllerTuning> results(targets.size());
  for (std::size_t i = 0; i < p.items.size(); ++i) {
    const OptimizerItem& it = p.items[i];
    ControllerTuning& r = results[it.target];
    r.name = targets[it.target].entry.name;
    r.type = targets[it.target].entry.type;
    r.tunables = targets[it.target].tunables;
    r.default_values = targets[it.target].default_values;
    const json& j = runs.at(p.ids[i]);
    if (study::is_worker_failure(j)) {
      r.failures.push_back(fmt::format("{} restart {}: {}: {}", it.kind.front ? "front" : "tuning", it.restart,
                                       j["failure_reason"].get<std::string>(), j["failure_detail"].get<std::string>()));
      continue;
    }
    (it.kind.front ? r.front_candidates : r.candidates).push_back(j);
  }
  for (ControllerTuning& r : results) summarize(r, spec);

  struct TestItem {
    std::size_t target;
    std::vector<double> values;  ///< empty: the default block
  };
  // Runs each item's block on the episodes in a worker (per item, its rows as JSON text).
  auto evaluate = [&](const std::vector<TestItem>& items, const std::vector<Episode>& episodes, const char* what) {
    engine::IsolationOptions eval_iso = iso;
    eval_iso.label = [&](std::size_t i) { return fmt::format("{}/{}/{}", what, targets[items[i].target].entry.name, i); };
    return engine::map_contained<std::string>(
        items.size(),
        [&](std::size_t i) {
          const TestItem& t = items[i];
          const TuneTarget& target = targets[t.target];
          const YAML::Node block =
              t.values.empty() ? target.entry.block : with_values(target.base_block, target.tunables, t.values);
          return test_block(p.ex, target, spec, episodes, block).dump();
        },
        engine::text_codec([](std::size_t, const engine::WorkerFailure& f) { return study::failure_record(f).dump(); }),
        {.jobs = o.jobs, .unit = fmt::format("{} evaluations", what), .progress = o.progress}, eval_iso);
  };

  // Validation seeds: every finalist, then the front table's picks among them.
  if (spec.front.enabled) {
    std::vector<TestItem> finalists;
    for (std::size_t c = 0; c < targets.size(); ++c)
      for (const Finalist& f : results[c].finalists) finalists.push_back({c, f.values});
    const std::vector<std::string> rows = evaluate(finalists, p.episodes.validation, "validation");
    std::size_t k = 0;
    for (std::size_t c = 0; c < targets.size(); ++c) {
      for (Finalist& f : results[c].finalists) f.validation = test_summary(json::parse(rows[k++]));
      pick_levels(results[c], spec);
    }
  }

  // Test seeds: the default, the tuned block, each front point, each pick and each budget point of every controller.
  std::vector<TestItem> tests;
  std::vector<std::vector<std::size_t>> test_index(targets.size());
  for (std::size_t c = 0; c < targets.size(); ++c) {
    test_index[c].push_back(tests.size());
    tests.push_back({c, {}});
    if (results[c].best) {
      test_index[c].push_back(tests.size());
      tests.push_back({c, results[c].best->values});
    }
    for (const FrontPoint& fp : results[c].front) {
      test_index[c].push_back(tests.size());
      tests.push_back({c, fp.values});
    }
    for (const LevelPicks& l : results[c].levels)
      for (const auto* pick : {&l.best_peak, &l.best_settling})
        if (*pick) {
          test_index[c].push_back(tests.size());
          tests.push_back({c, (*pick)->values});
        }
    for (const BudgetPoint& b : results[c].budget_points) {
      test_index[c].push_back(tests.size());
      tests.push_back({c, b.values});
    }
  }
  const std::vector<std::string> test_runs = evaluate(tests, p.episodes.test, "test");
  for (std::size_t c = 0; c < targets.size(); ++c) {
    ControllerTuning& r = results[c];
    std::size_t k = 0;
    r.default_test = test_summary(json::parse(test_runs[test_index[c][k++]]));
    if (r.best) r.best->test = test_summary(json::parse(test_runs[test_index[c][k++]]));
    for (FrontPoint& fp : r.front) fp.test = test_summary(json::parse(test_runs[test_index[c][k++]]));
    for (LevelPicks& l : r.levels)
      for (auto* pick : {&l.best_peak, &l.best_settling})
        if (*pick) (*pick)->test = test_summary(json::parse(test_runs[test_index[c][k++]]));
    for (BudgetPoint& b : r.budget_points) b.test = test_summary(json::parse(test_runs[test_index[c][k++]]));
  }

  for (std::size_t c = 0; c < targets.size(); ++c)
    if (results[c].best)
      results[c].tuned_block = with_values(targets[c].base_block, targets[c].tunables, results[c].best->values);
  json provenance = outputs::provenance_json();
  provenance["plugins"] = p.key.plugins;
  std::vector<std::string> words{"ipbench", "tune", o.scenario_path};
  const auto overrides = outputs::override_words(o.overrides, o.plugins);
  words.insert(words.end(), overrides.begin(), overrides.end());
  if (o.spec.budget_episodes) words.insert(words.end(), {"--budget", std::to_string(*o.spec.budget_episodes)});
  if (o.spec.seed) words.insert(words.end(), {"--seed", std::to_string(*o.spec.seed)});
  if (o.spec.front) words.emplace_back("--front");
  provenance["command"] = outputs::shell_line(words);
  const TuneReportInputs in{s, spec, p.ex.resolved_with({}), results, provenance, &out};
  write_tune_report(in);
  out.commit();
  bool any_failed = false;
  for (const ControllerTuning& r : results) {
    log << tuned_summary_line(r, s.input_unit) << "\n";
    any_failed = any_failed || !r.failures.empty() || !r.best;
  }
  log << "wrote " << p.out_dir << "/tuning.json\n";
  return any_failed ? 1 : 0;
}

}  // namespace ipbench::tune
