#pragma once
// Table 4's rows from the items' results, with the paper's values beside ours. Every label is built from the
// spec and the base scenario, so changing either changes the words with the numbers.
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "table4/plan.hpp"

namespace ipbench::table4 {

/// Which value of a row is the best one, for marking it; `none` where no order is right (a gain margin of an
/// open-loop unstable plant, a count of settings, an interval end).
enum class Better { none, lower, higher };
/// "lower", "higher" or "" (table4.json's "better").
const char* better_name(Better b);

/// One row: a metric for every controller.
struct Row {
  std::string key, label, unit;
  std::string paper_key;                            ///< row of data/table4_paper.csv ("" if none)
  std::map<std::string, nlohmann::json> values;     ///< controller -> value (number, bool, string or null)
  std::string definition;                           ///< one line; docs/table4.md#rows has the whole story
  Better better = Better::none;
};

/// Rows of one preset; `results` maps item ids to the items' JSON (all the preset's items must be there). `stress`,
/// when given, is the preset's stress.json (`ipbench stress`, read by the command): its breaking input delay, mass
/// errors and score become rows.
std::vector<Row> build_rows(const Table4Spec& spec, const sim::Scenario& base, const std::string& preset,
                            const std::vector<std::string>& controllers, const std::map<std::string, nlohmann::json>& results,
                            const nlohmann::json* stress = nullptr);

/// The caption under which the rows are printed: plant, disturbance, noise, metric definitions.
std::string table_caption(const sim::Scenario& base, const std::string& preset);

/// The paper's values: row key -> paper column -> text, from data/table4_paper.csv.
using PaperValues = std::map<std::string, std::map<std::string, std::string>>;
PaperValues load_paper_values(const std::string& path);

/// The paper's column heading of a controller ("PID [5]"), "" for one the paper has not.
std::string paper_column(const std::string& controller);
/// The paper's text for a row and controller, "" when it gives none.
std::string paper_value(const PaperValues& paper, const Row& row, const std::string& controller);

/// A value as a table cell: numbers with `digits` significant digits, '-' for null, yes/no for booleans.
std::string cell(const nlohmann::json& value, int digits = 4);

}  // namespace ipbench::table4
