// src/sim/scenario_defaults.yaml and docs/scenarios.md stay in step: every default key is documented in the table
// between the "scenario-defaults" markers of docs/scenarios.md with the same default, and every documented key
// exists. On a mismatch the test prints the table as it should read (generated from the YAML and its comments).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include "test_helpers.hpp"

using namespace ipbench;

namespace {

struct Leaf {
  std::string key;      // dotted path, e.g. plant.timestep_s
  YAML::Node value;     // a scalar, a null (a computed default) or a list
  std::string comment;  // the text after '#' on its line
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The leaves of the defaults in file order, with the comment of each one's line.
void collect(const YAML::Node& n, const std::string& path, const std::vector<std::string>& lines,
             std::vector<Leaf>& out) {
  for (const auto& kv : n) {
    const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
    if (kv.second.IsMap()) {
      collect(kv.second, key, lines, out);
      continue;
    }
    const std::string& line = lines.at(static_cast<std::size_t>(kv.first.Mark().line));
    const auto hash = line.find(" #");
    std::string comment = hash == std::string::npos ? "" : line.substr(hash + 2);
    comment.erase(0, comment.find_first_not_of(' '));
    out.push_back({key, kv.second, comment});
  }
}

std::vector<Leaf> default_leaves() {
  std::vector<Leaf> leaves;
  collect(sim::scenario_defaults(), "", split_lines(sim::scenario_defaults_text()), leaves);
  return leaves;
}

// The YAML text of a default as the docs write it (flow style, one line).
std::string yaml_text(const YAML::Node& n) {
  if (n.IsNull()) return "~";
  if (n.IsScalar()) return n.Scalar().empty() ? "\"\"" : n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool as_number(const YAML::Node& n, double* v) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == ".inf") return *v = std::numeric_limits<double>::infinity(), true;
  if (s == "-.inf") return *v = -std::numeric_limits<double>::infinity(), true;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// Same default: numerically for numbers (0 and 0.0 agree), textually otherwise, item by item for lists.
bool same_value(const YAML::Node& a, const YAML::Node& b) {
  if (a.IsNull() || b.IsNull()) return a.IsNull() && b.IsNull();
  if (a.IsSequence() || b.IsSequence()) {
    if (!a.IsSequence() || !b.IsSequence() || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  double x = 0, y = 0;
  if (as_number(a, &x) && as_number(b, &y)) return x == y;
  return a.IsScalar() && b.IsScalar() && a.Scalar() == b.Scalar();
}

// key -> documented default text, from the table between the markers of docs/scenarios.md.
std::map<std::string, std::string> documented_defaults(int* rows) {
  std::ifstream in(std::string(IPBENCH_SOURCE_DIR) + "/docs/scenarios.md");
  const std::regex row(R"(^\| `([^`]+)` \| `([^`]*)` \|.*\|\s*$)");
  std::map<std::string, std::string> out;
  bool inside = false;
  *rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- scenario-defaults:begin") != std::string::npos) inside = true;
    if (line.find("<!-- scenario-defaults:end") != std::string::npos) inside = false;
    std::smatch m;
    if (inside && std::regex_match(line, m, row)) {
      out[m[1]] = m[2];
      ++*rows;
    }
  }
  return out;
}

std::string expected_table(const std::vector<Leaf>& leaves) {
  std::string t = "| key | default | meaning |\n|---|---|---|\n";
  for (const auto& l : leaves) t += "| `" + l.key + "` | `" + yaml_text(l.value) + "` | " + l.comment + " |\n";
  return t;
}

}  // namespace

TEST(ScenarioDefaults, EveryKeyIsDocumentedWithItsDefault) {
  const std::vector<Leaf> leaves = default_leaves();
  ASSERT_GT(leaves.size(), 40u);
  int rows = 0;
  const auto docs = documented_defaults(&rows);
  ASSERT_GT(rows, 0) << "no defaults table between <!-- scenario-defaults:begin --> and <!-- scenario-defaults:end -->"
                     << " in docs/scenarios.md";
  std::string problems;
  for (const auto& l : leaves) {
    const auto it = docs.find(l.key);
    if (it == docs.end())
      problems += l.key + ": missing from docs/scenarios.md\n";
    else if (!same_value(YAML::Load(it->second), l.value))
      problems += l.key + ": docs/scenarios.md says `" + it->second + "`, scenario_defaults.yaml `" + yaml_text(l.value) +
                  "`\n";
  }
  EXPECT_TRUE(problems.empty()) << problems << "The table should read:\n" << expected_table(leaves);
}

TEST(ScenarioDefaults, EveryDocumentedKeyExistsOnce) {
  const std::vector<Leaf> leaves = default_leaves();
  int rows = 0;
  const auto docs = documented_defaults(&rows);
  EXPECT_EQ(static_cast<std::size_t>(rows), docs.size()) << "a key is documented twice";
  for (const auto& [key, value] : docs) {
    const bool known = std::any_of(leaves.begin(), leaves.end(), [&](const Leaf& l) { return l.key == key; });
    EXPECT_TRUE(known) << key << " is documented in docs/scenarios.md but is not in scenario_defaults.yaml";
  }
}

TEST(ScenarioDefaults, EveryKeyHasAMeaning) {
  for (const auto& l : default_leaves()) EXPECT_FALSE(l.comment.empty()) << l.key << ": no comment in the YAML";
}

TEST(ScenarioDefaults, AScenarioWithoutKeysResolvesToThem) {
  const sim::Scenario s = ipbench::test::scenario_from("controllers: {lqr: {}}\n");
  int checked = 0;
  for (const auto& l : default_leaves()) {
    if (l.value.IsNull()) continue;  // computed
    // Walk the resolved scenario along the dotted key; type-specific defaults are not in a keyless scenario.
    YAML::Node n = YAML::Clone(s.resolved);
    std::istringstream parts(l.key);
    bool found = true;
    for (std::string part; std::getline(parts, part, '.');) {
      const YAML::Node& cn = n;
      if (!cn.IsMap() || !cn[part]) {
        found = false;
        break;
      }
      n = cn[part];
    }
    if (!found) continue;
    EXPECT_TRUE(same_value(n, l.value)) << l.key << ": resolved " << yaml_text(n) << ", default " << yaml_text(l.value);
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_EQ(s.name, "test");                   // computed: the file's name
  EXPECT_EQ(s.preset, "paper");                // computed: the built-in model's preset
  EXPECT_DOUBLE_EQ(s.trace_period_s, 0.01);    // computed: the control period
  EXPECT_TRUE(std::isinf(s.u_max_N));
}
