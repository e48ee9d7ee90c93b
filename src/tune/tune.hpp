#pragma once
// `ipbench tune`: every controller tuned by the same optimizer (pagmo's CMA-ES; NSGA-II for fronts), with the same
// budget of simulated episodes, on the same cost and the same tuning episodes, and reported on held-out test seeds.
// docs/tuning.md explains the objective, the budget accounting and what is deterministic.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/experiment.hpp"
#include "engine/process_pool.hpp"
#include "sim/simulation.hpp"
#include "outputs/output_folder.hpp"
#include "study/study.hpp"
#include "tune/tunables.hpp"

namespace ipbench::tune {

/// The integral cost every candidate of every controller is scored by (`tuning.cost`).
struct CostWeights {
  double theta_weight = 0.0;     ///< [1/(rad^2 s)]
  double x_weight = 0.0;         ///< [1/(m^2 s)], on x - r(t)
  double u_weight = 0.0;         ///< [1/(N^2 s)]
  double failure_penalty = 0.0;  ///< a failed episode adds this x (1 + fraction of the duration not reached)
};

/// What the front's NSGA-II minimizes beside the effort (`tuning.front.objectives`).
enum class FrontObjective {
  settling,    ///< mean time from the onset to the last exit from the settling band [s] (defined when unsettled too)
  peak,        ///< mean peak abs(theta) [rad]
  state_cost,  ///< mean int (w_theta theta^2 + w_x (x - r)^2) dt
};
/// The word of an objective in YAML and in the outputs.
const char* front_objective_name(FrontObjective o);

/// How the front is searched (`tuning.front.method`).
enum class FrontMethod {
  per_level,  ///< one CMA-ES run per effort level and reported metric (peak, settling), the effort a constraint
  nsga2,      ///< one NSGA-II run on `objectives` and the effort
};

/// `tuning.front`: the trade-off between what Table 4 reports (settling, peak) and the control effort.
struct FrontOptions {
  bool enabled = false;
  bool effort_is_energy = true;  ///< true: int u^2 dt [N^2 s]; false: max abs(u) [N]
  FrontMethod method = FrontMethod::per_level;
  int budget_episodes = 0;       ///< the front's episodes per controller (all its runs together)
  int population = 0;            ///< candidates per generation of the front's runs
  double effort_margin = 0.0;    ///< a per-level run's constraint is effort <= level x (1 - margin)
  std::vector<FrontObjective> objectives;  ///< NSGA-II's objectives; the effort is always the last one
  std::vector<double> levels;    ///< effort levels of the front table
  int finalists = 0;             ///< candidates re-run on the validation seeds, the pool of the front table's picks
  int max_points = 0;            ///< front points evaluated on the test seeds
};

/// A scenario's resolved `tuning:` block (defaults in src/tune/default.yaml).
struct TuningSpec {
  int budget_episodes = 0;
  std::uint64_t seed = 0;
  int restarts = 0;
  int population = 0;
  double step_size = 0.0;
  std::vector<std::uint64_t> seeds;       ///< tuning episodes
  std::vector<std::uint64_t> validation_seeds;  ///< the front table's picks are chosen on these, disjoint from both
  std::vector<std::uint64_t> test_seeds;  ///< held out: every reported number
  /// Robust tuning: each variant is a list of --set assignments over the scenario (plant side: initial state,
  /// disturbances, delays, quantization); every candidate runs each. Empty: the scenario alone.
  std::vector<std::vector<std::string>> variants;
  std::vector<int> budget_curve;  ///< budgets [episodes] at which the scalar run's best so far is test-evaluated
  int plants = 0;                 ///< Monte Carlo plants per seed (0: the scenario's plant only)
  double plant_uncertainty = 0.0; ///< each plant parameter scaled by U(1 - u, 1 + u)
  std::uint64_t plant_seed = 0;   ///< tuning plants: stream (plant_seed, k); test plants: (plant_seed + 1, k)
  CostWeights cost;
  FrontOptions front;
  YAML::Node resolved;
  /// Episodes one candidate costs: seeds x max(1, plants) x max(1, variants).
  int episodes_per_candidate() const;
  /// Episodes one validation of a finalist costs: validation seeds x max(1, plants) x max(1, variants).
  int episodes_per_validation() const;
  /// Candidates one restart evaluates within a budget (population x whole generations).
  int candidates_per_restart(int budget) const;
  /// Candidates one optimizer run (one restart) evaluates: population x generations (budget rounded down).
  int candidates_per_restart() const;
  /// Episodes every controller uses: candidates_per_restart x restarts x episodes_per_candidate (<= budget).
  int episodes_used() const;
  /// The front's optimizer runs per restart: levels x 2 metrics (per_level) or 1 (nsga2).
  int front_runs() const;
  /// Candidates one front run evaluates: population x whole generations of front.budget_episodes.
  int front_candidates_per_run() const;
  /// Episodes the front's runs use per controller (<= front.budget_episodes).
  int front_episodes_used() const;
};

/// Command-line overrides of the tuning block.
struct SpecOverrides {
  std::optional<int> budget_episodes;
  std::optional<std::uint64_t> seed;
  bool front = false;
};

/// The embedded src/tune/default.yaml.
const char* default_tuning_yaml();
/// Reads the scenario's `tuning:` block over the defaults; ConfigError "FILE:LINE: tuning.KEY: expected ...".
TuningSpec tuning_spec(const sim::Scenario& scenario, const SpecOverrides& overrides);

/// One episode's share of the objective.
struct EpisodeScore {
  double state_cost = 0.0;   ///< int (w_theta theta^2 + w_x (x - r)^2) dt
  double input_cost = 0.0;   ///< int w_u u^2 dt
  double penalty = 0.0;      ///< failure penalty (0 when the episode did not fail)
  double energy_N2s = 0.0;   ///< int u^2 dt
  double max_abs_u = 0.0;
  double last_band_exit_s = 0.0;  ///< the settling objective: Metrics::last_band_exit_s, duration_s when failed
  bool settled = false;
  bool failed = false;
};
/// Scores a finished run against the weights (its trace has one row per physics step; u is held over each).
EpisodeScore score_episode(const sim::RunResult& run, const sim::Scenario& scenario, const CostWeights& w);

/// A scenario for episode seed `seed`: the noise and the stochastic forces redrawn, all else the same.
sim::Scenario with_seed(const sim::Scenario& scenario, std::uint64_t seed);

/// One episode: a scenario (its seed set) on a plant; controllers are designed on the experiment's nominal plant.
struct Episode {
  sim::Scenario scenario;
  const plant::CartPoleModel* model = nullptr;
  int plant = -1;  ///< Monte Carlo plant index (-1: the nominal plant)
  int variant = -1;  ///< index into TuningSpec::variants (-1: the scenario alone)
};
/// The tuning, validation and test episodes of a spec, and the plants they run on (owned here).
struct EpisodeSet {
  std::vector<std::unique_ptr<plant::CartPoleModel>> plants;
  std::vector<Episode> tuning, validation, test;
};
/// Builds the episodes: variants x plants x seeds. `variant(sets)` loads the scenario with more --set assignments
/// (a variant's, then a Monte Carlo plant's parameters); ConfigError when one cannot be loaded.
EpisodeSet make_episodes(const engine::Experiment& ex, const TuningSpec& spec,
                         const std::function<sim::Scenario(const std::vector<std::string>&)>& variant);

/// What one controller is tuned from: its tunables, its block over the defaults (the base every candidate edits)
/// and the default values of the tunables.
struct TuneTarget {
  sim::ControllerEntry entry;
  std::vector<Tunable> tunables;
  YAML::Node base_block;
  std::vector<double> default_values;
};
/// Checks a scenario entry's tunables against its block; ConfigError when it has none or a key does not resolve.
TuneTarget make_target(const engine::Experiment& ex, const sim::ControllerEntry& entry);
/// Which optimizer run: the scalar J (CMA-ES), a per-level front run (CMA-ES on one metric within one effort
/// level) or the NSGA-II front.
struct RunKind {
  bool front = false;
  int level = -1;   ///< per-level runs: index into front.levels
  int metric = 0;   ///< per-level runs: 0 peak, 1 settling
};
/// One optimizer run (restart r) of one controller in this process: the log of every candidate in evaluation order
/// (values, cost, front_cost, effort, failed_episodes, peak_rad, settling_s, settling_worst, note) as JSON.
std::string optimize(const engine::Experiment& ex, const TuneTarget& target, const TuningSpec& spec,
                     const std::vector<Episode>& episodes, int restart, RunKind kind);

struct TuneOptions {
  std::string scenario_path;
  sim::ScenarioOverrides overrides;
  std::vector<std::string> plugins;
  SpecOverrides spec;
  std::string out_dir;  ///< default results/tuned/<scenario name>
  int jobs = 0;
  engine::Isolation isolation = engine::Isolation::process;
  std::ostream* progress = nullptr;
  int shard_index = 0;  ///< 1-based K of --shard K/N: only those optimizer runs, into DIR/shard-K-of-N.json
  int shard_count = 0;  ///< 0 = not sharded
  bool resume = false;  ///< keep the optimizer runs an interrupted tuning of the same study finished
};

/// One optimizer run of a tuning study: restart r of one controller, scalar or front.
struct OptimizerItem {
  std::size_t target;
  int restart;
  RunKind kind;
};

/// A tuning prepared before any optimizer runs (bad input fails while preparing it, exit 2): the experiment, the
/// resolved tuning block, the controllers' targets, the episodes, the optimizer runs with their ids and the study
/// key (the resolved scenario and tuning block, every override).
struct TuneStudy {
  engine::Experiment ex;
  TuningSpec spec;
  std::string out_dir;
  std::vector<TuneTarget> targets;
  EpisodeSet episodes;
  std::vector<OptimizerItem> items;
  std::vector<std::string> ids;
  study::StudyKey key;
};
/// Loads the scenario and checks everything a tuning needs. Throws ConfigError on bad input.
TuneStudy prepare_study(const TuneOptions& options);
/// Runs optimizer run i of the study: the candidate log (JSON array) it records.
nlohmann::json run_optimizer_item(const TuneStudy& study, std::size_t i);
/// From the records of every optimizer run: the test-seed evaluations, then tuning.json, the tables and figures
/// into out (committed). Returns the exit code (1 when a controller's tuning failed in its worker).
int finish_study(const TuneOptions& options, const TuneStudy& study, const study::Records& runs,
                 outputs::OutputFolder& out, std::ostream& log);

}  // namespace ipbench::tune
