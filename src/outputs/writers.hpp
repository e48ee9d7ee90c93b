#pragma once
// What results are written as: files written atomically (a temporary name, then rename, so a reader never sees
// half a file), matrices, traces, metrics, design reports and provenance as JSON or CSV.
#include <nlohmann/json.hpp>

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "engine/experiment.hpp"
#include "sim/simulation.hpp"

namespace ipbench::outputs {

/// Writes content to path atomically (temporary file in the same folder, fsync, rename). Creates parent folders.
/// Throws IoError naming `path` and errno's text. Outputs of one run that belong together use OutputFolder.
void write_file_atomic(const std::string& path, const std::string& content);

/// Matrix as nested JSON lists (rows).
nlohmann::json matrix_json(const Eigen::MatrixXd& m);
/// Complex vector as [[re, im], ...].
nlohmann::json complex_json(const Eigen::VectorXcd& v);

/// A YAML tree as JSON: maps, lists, true/false, integers and finite numbers typed; other scalars (.inf too) as text.
nlohmann::json yaml_json(const YAML::Node& node);

/// CSV of the trace, one row every `every` physics steps, numbers with 9 significant digits.
std::string trace_csv(const sim::RunResult& result, std::size_t every);

/// The metrics of one run in the metrics.json schema.
nlohmann::json metrics_json(const sim::RunResult& result);

/// How results were made: ipbench version, the last git revision that changed anything outside results/ and README.md,
/// whether that tree had uncommitted changes, library versions.
nlohmann::json provenance_json();

/// The words as one POSIX shell command line: a word with anything but letters, digits and -_./=:,+@% in it is
/// single-quoted. Provenance records such a line as "command".
std::string shell_line(const std::vector<std::string>& words);

/// The words of the options that change what a scenario computes, in a fixed order: --plugin, --preset,
/// --controller, --tuned, --set. The options results do not depend on (--jobs, --isolation, --out, --shard,
/// --resume) are left out, so the shards, the merge, a resume and Python's call of one run record the same line.
std::vector<std::string> override_words(const sim::ScenarioOverrides& overrides, const std::vector<std::string>& plugins);

/// `ipbench --version`: "ipbench VERSION (git REVISION[, uncommitted changes])", the revision as provenance_json
/// records it ("unknown" without the source tree's git history).
std::string version_line();

/// One log line about a finished run: its peak angle, settling and peak force, or why and when it failed.
std::string run_summary_line(const std::string& controller, const sim::RunResult& result, const std::string& input_unit = "N");

/// A YAML tree as block-style text with a final newline.
std::string yaml_text(const YAML::Node& node);

/// The metrics of one run as metrics.json writes them, plus the controller's type and run statistics.
nlohmann::json controller_metrics_json(const sim::RunResult& result, const std::string& type);

/// Facts of the loaded plant that a scenario file does not show: the upright hinge qpos [rad], the actuator u goes
/// through (null: a force on the slide dof) and the effective saturation u_max_N [N] (null: unsaturated).
nlohmann::json plant_json(const sim::Scenario& scenario, const plant::CartPoleModel& model);

/// The design report of a configured controller of `experiment` as JSON (gains, poles, state_space, warnings).
nlohmann::json design_json(const engine::Experiment& experiment, const engine::ConfiguredController& configured);

}  // namespace ipbench::outputs
