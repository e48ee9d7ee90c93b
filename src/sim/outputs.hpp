#pragma once
// Result files: written to a temporary name and renamed, so a reader never sees half a file.
#include <nlohmann/json.hpp>

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <string>

#include "sim/simulation.hpp"

namespace ipbench::sim {

/// Writes content to path atomically (temporary file in the same folder, then rename). Creates parent folders.
void write_file_atomic(const std::string& path, const std::string& content);

/// Matrix as nested JSON lists (rows).
nlohmann::json matrix_json(const Eigen::MatrixXd& m);
/// Complex vector as [[re, im], ...].
nlohmann::json complex_json(const Eigen::VectorXcd& v);

/// A YAML tree as JSON: maps, lists, true/false, integers and finite numbers typed; other scalars (.inf too) as text.
nlohmann::json yaml_json(const YAML::Node& node);

/// CSV of the trace, one row every `every` physics steps, numbers with 9 significant digits.
std::string trace_csv(const RunResult& result, std::size_t every);

/// The metrics of one run in the metrics.json schema.
nlohmann::json metrics_json(const RunResult& result);

/// How results were made: ipbench version, the last git revision that changed anything outside results/ and README.md,
/// whether that tree had uncommitted changes, library versions.
nlohmann::json provenance_json();

}  // namespace ipbench::sim
