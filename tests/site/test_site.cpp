// `ipbench report` end to end on real outputs of the other commands (small: a short run, a small table4, a
// two-point sweep, a tiny video): every file the page names is in the site, copies equal their sources, the
// trace data equals trace.csv, the best marks agree with the values, every table names its command and
// revision, the same results give the same bytes, and bad input is exit 2 with one line and nothing written.
// What a browser makes of the page is tested in test_site_browser.py (headless Chromium, normal leg).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <iostream>
#include <sstream>

#include "run_binary.hpp"
#include "sim/metric_descriptors.hpp"

namespace fs = std::filesystem;
using ipbench::test::file_tree;
using ipbench::test::read_json;
using ipbench::test::run_ipbench;
using ipbench::test::slurp;
using ipbench::test::tmp_dir;
using ipbench::test::write_file;

namespace {

const std::string kData = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/";

// A stress spec of one ladder, input delay, and one category.
std::string stress_spec() {
  return write_file(fs::path(IPBENCH_TEST_TMP) / "site_stress_spec.yaml", "only: [input_delay]\ncategories: [delay]\n");
}

// The results folder every test reads. `test_site --make-results` (the ctest fixture site.results) makes it once
// with the real commands, so tests running in parallel share it and never write into it.
fs::path results() { return fs::path(IPBENCH_TEST_TMP) / "site_results"; }

int make_results() {
  const fs::path r = tmp_dir("site_results");
  const std::string base = kData + "small_base.yaml";
  const std::vector<std::string> commands = {
      "run " + base + " --controller lqr --controller pid --out " + (r / "small_base" / "paper").string(),
      "table4 --spec " + kData + "small_spec.yaml --preset ctms --controller lqr --controller pid --no-figures --out " +
          (r / "table4").string(),
      "sweep " + write_file(r.parent_path() / "site_sweep.yaml", "base_scenario: " + base +
                                                                     "\npreset: ctms\ncontrollers: [lqr, pid]\nseeds: [1]\n"
                                                                     "axes:\n  plant.pole_mass_kg: [0.15, 0.25]\n") +
          " --out " + (r / "sweeps" / "mass").string(),
      "render " + base + " --controller lqr --controller pid --size 160x120 --fps 5 --set duration_s=2 --out " +
          (r / "videos" / "small.mp4").string(),
      // The smallest tuning with a front (2 generations), then one stress ladder (input delay, 2 seeds a level) of
      // the defaults and of those tuned blocks.
      "tune " + base + " --preset ctms --budget 48 --front --set tuning.front.population=12 --controller lqr --controller pid --out " +
          (r / "tuned" / "ctms").string(),
      "stress " + base + " --spec " + stress_spec() + " --preset ctms --controller lqr --controller pid --seeds 2 --out " +
          (r / "stress" / "small_base" / "ctms").string(),
      "stress " + base + " --spec " + stress_spec() + " --preset ctms --controller lqr --controller pid --seeds 2 --tuned " +
          (r / "tuned" / "ctms").string() + " --out " + (r / "stress_tuned" / "small_base" / "ctms").string()};
  for (const auto& args : commands) {
    const auto res = run_ipbench(args);
    if (res.code != 0) {
      std::cerr << "ipbench " << args << " exited " << res.code << ":\n" << res.out;
      return 1;
    }
  }
  return 0;
}

// Every src="..." and href="..." of the page.
std::vector<std::string> references(const std::string& html) {
  std::vector<std::string> out;
  const std::regex attr("(?:src|href)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

std::string decode(const std::string& url) {
  std::string out;
  for (std::size_t i = 0; i < url.size(); ++i)
    if (url[i] == '%' && i + 2 < url.size()) {
      out += static_cast<char>(std::stoi(url.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += url[i];
    }
  return out;
}

// Text as the page writes it: &, <, >, " and ' escaped.
std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else if (c == '\'') out += "&#39;";
    else out += c;
  }
  return out;
}

// The JSON a data script assigns: window.ipbenchData["NAME"] = {...};
nlohmann::json data_script(const fs::path& p) {
  const std::string js = slurp(p);
  const auto start = js.find("] = ");
  const auto end = js.rfind(';');
  if (start == std::string::npos || end == std::string::npos) throw std::runtime_error(p.string() + ": not a data script");
  return nlohmann::json::parse(js.substr(start + 4, end - start - 4));
}

fs::path make_site(const std::string& name) {
  const fs::path out = tmp_dir(name);
  const auto res = run_ipbench("report " + results().string() + " --out " + out.string());
  EXPECT_EQ(res.code, 0) << res.out;
  EXPECT_NE(res.out.find("report: 1 tables, "), std::string::npos) << res.out;
  EXPECT_NE(res.out.find(" figures, 1 runs, 1 videos, 1 tunings, 1 sweeps, 2 stresses -> "), std::string::npos) << res.out;
  return out;
}

}  // namespace

TEST(Report, EveryReferenceResolvesInsideTheSiteAndCopiesEqualTheirSources) {
  const fs::path site = make_site("site_refs");
  const std::string html = slurp(site / "index.html");
  int files = 0, docs = 0;
  for (const auto& ref : references(html)) {
    ASSERT_EQ(ref.find("://"), std::string::npos) << "the page needs no network: " << ref;
    if (ref.rfind("data:", 0) == 0) continue;  // the empty favicon
    if (ref.rfind("#", 0) == 0) {
      EXPECT_NE(html.find("id=\"" + ref.substr(1) + "\""), std::string::npos) << "no element with id " << ref;
      continue;
    }
    const std::string path = decode(ref.substr(0, ref.find('#')));
    const fs::path target = site / path;
    EXPECT_TRUE(fs::exists(target)) << ref;
    if (path.rfind("../", 0) == 0) {
      // Only the row definitions reach out of the site, to the docs of the source tree.
      EXPECT_EQ(fs::weakly_canonical(target), fs::weakly_canonical(fs::path(IPBENCH_SOURCE_DIR) / "docs" / "table4.md")) << ref;
      EXPECT_EQ(ref.substr(ref.find('#')), "#rows");
      ++docs;
      continue;
    }
    if (path.rfind("files/", 0) == 0) {
      EXPECT_EQ(slurp(target), slurp(results() / path.substr(6))) << "copy differs from its source: " << path;
      ++files;
    }
  }
  EXPECT_GE(files, 10);
  EXPECT_GT(docs, 0);
  // Chart.js is Debian's, byte for byte, with its licence.
  EXPECT_EQ(slurp(site / "assets/chart.js/chart.min.js"), slurp("/usr/share/javascript/chart.js/chart.min.js"));
  EXPECT_NE(slurp(site / "assets/chart.js/LICENSE.txt").find("Expat"), std::string::npos);
  EXPECT_NE(html.find("<video"), std::string::npos);
  EXPECT_NE(html.find("files/videos/small.mp4"), std::string::npos);
}

TEST(Report, TraceDataEqualsTraceCsv) {
  const fs::path site = make_site("site_traces");
  const nlohmann::json d = data_script(site / "data" / "run-0.js");
  for (const std::string c : {"lqr", "pid"}) {
    std::istringstream csv(slurp(results() / "small_base" / "paper" / c / "trace.csv"));
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line.rfind("t,x,x_dot,theta,theta_dot,u,F", 0), 0u) << line;
    std::size_t row = 0;
    while (std::getline(csv, line)) {
      std::vector<double> cells;
      std::stringstream ls(line);
      std::string cell;
      while (std::getline(ls, cell, ',')) cells.push_back(std::stod(cell));
      const auto& tr = d["controllers"][c];
      ASSERT_LT(row, tr["t"].size());
      // 6 significant digits in the page, 9 in trace.csv.
      EXPECT_NEAR(tr["t"][row].get<double>(), cells[0], 1e-5 * std::max(1.0, std::abs(cells[0])));
      EXPECT_NEAR(tr["x"][row].get<double>(), cells[1], 1e-5 * std::max(1e-6, std::abs(cells[1])));
      EXPECT_NEAR(tr["theta"][row].get<double>(), cells[3], 1e-5 * std::max(1e-6, std::abs(cells[3])));
      EXPECT_NEAR(tr["u"][row].get<double>(), cells[5], 1e-5 * std::max(1e-6, std::abs(cells[5])));
      ++row;
    }
    EXPECT_EQ(row, d["controllers"][c]["t"].size());
    EXPECT_GT(row, 100u);
  }
}

TEST(Report, BestMarksAgreeWithTheValuesAndEveryRowHasItsDefinition) {
  const fs::path site = make_site("site_marks");
  const std::string html = slurp(site / "index.html");
  const nlohmann::json t = read_json(results() / "table4" / "ctms" / "table4.json");
  int marked_rows = 0;
  for (const auto& row : t["rows"]) {
    const std::string id = "table4-ctms-" + row["metric"].get<std::string>();
    const auto start = html.find("<tr id=\"" + id + "\">");
    ASSERT_NE(start, std::string::npos) << id;
    const std::string tr = html.substr(start, html.find("</tr>", start) - start);
    EXPECT_NE(tr.find(html_text(row["label"].get<std::string>())), std::string::npos) << id;
    ASSERT_FALSE(row["definition"].get<std::string>().empty()) << id;
    EXPECT_NE(tr.find("class=\"definition\""), std::string::npos) << id;
    const std::string better = row["better"];
    // Which controller should carry the star, computed here from table4.json.
    std::set<std::string> expected;
    if (better == "lower" || better == "higher") {
      double best = better == "lower" ? INFINITY : -INFINITY;
      int numbers = 0;
      for (const auto& [c, v] : row["values"].items())
        if (v["ours"].is_number()) {
          ++numbers;
          best = better == "lower" ? std::min(best, v["ours"].get<double>()) : std::max(best, v["ours"].get<double>());
        }
      for (const auto& [c, v] : row["values"].items())
        if (numbers >= 2 && v["ours"].is_number() && v["ours"].get<double>() == best) expected.insert(c);
      if (static_cast<int>(expected.size()) == numbers) expected.clear();  // all equal: nobody is better
    }
    std::set<std::string> starred;
    // Columns are in t["controllers"] order, two cells (paper, ours) each.
    std::vector<std::string> cells;
    const std::regex td("<td class=\"([^\"]*)\"[^>]*>");
    for (auto it = std::sregex_iterator(tr.begin(), tr.end(), td); it != std::sregex_iterator(); ++it) cells.push_back((*it)[1]);
    ASSERT_EQ(cells.size(), 1 + 2 * t["controllers"].size()) << id;  // the unit, then paper and ours per controller
    for (std::size_t k = 0; k < t["controllers"].size(); ++k)
      if (cells[2 + 2 * k].find("best") != std::string::npos) starred.insert(t["controllers"][k]);
    EXPECT_EQ(starred, expected) << id;
    marked_rows += !expected.empty();
  }
  EXPECT_GE(marked_rows, 8);
  // Every table and every figure says which command and revision made it.
  const std::regex made("Made by <code class=\"command\">ipbench (table4|run|sweep|render|report)[^<]*</code> at revision "
                        "<code class=\"revision\">(?:[0-9a-f]{12}|unknown)");
  const auto n = std::distance(std::sregex_iterator(html.begin(), html.end(), made), std::sregex_iterator());
  EXPECT_GE(n, 5) << "page, table, run, video and sweep";
  EXPECT_NE(html.find("ipbench table4 --preset ctms --spec"), std::string::npos);
}

TEST(Report, AnOutputWithoutTheNewerKeysStillMakesAPage) {
  // A table4.json written before rows had definitions and order, and without provenance: no marks, the
  // command's name and the preset instead of the recorded command line.
  const fs::path dir = tmp_dir("site_old");
  write_file(dir / "results" / "table4" / "ctms" / "table4.json",
             R"({"preset": "ctms", "controllers": ["lqr", "pid"], "rows": [{"metric": "settling_time_s", "label": "settling",
                 "unit": "s", "values": {"lqr": {"ours": 1.5, "paper": "0.4"}, "pid": {"ours": 0.5, "paper": null}}}]})");
  const auto r = run_ipbench("report " + (dir / "results").string() + " --out " + (dir / "site").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string html = slurp(dir / "site" / "index.html");
  EXPECT_NE(html.find("<code class=\"command\">ipbench table4 --preset ctms</code> at revision <code class=\"revision\">unknown"),
            std::string::npos);
  EXPECT_EQ(html.find("class=\"ours best\""), std::string::npos);
  EXPECT_NE(html.find(">1.5</td>"), std::string::npos);
}

TEST(Report, SameResultsGiveTheSameBytes) {
  const fs::path a = make_site("site_det_a");
  const fs::path b = make_site("site_det_b");
  const auto ta = file_tree(a), tb = file_tree(b);
  EXPECT_TRUE(ta == tb);
  EXPECT_GE(ta.size(), 15u);
}

TEST(Report, BadInputIsExitTwoWithOneLineAndNothingWritten) {
  const fs::path dir = tmp_dir("site_bad");
  fs::create_directories(dir);
  auto one_line = [](const ipbench::test::CommandResult& r, const std::string& what) {
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
  };
  one_line(run_ipbench("report " + (dir / "missing").string() + " --out " + (dir / "o1").string()), "no such folder");
  EXPECT_FALSE(fs::exists(dir / "o1"));
  fs::create_directories(dir / "empty");
  one_line(run_ipbench("report " + (dir / "empty").string() + " --out " + (dir / "o2").string()), "holds no ipbench output");
  EXPECT_FALSE(fs::exists(dir / "o2"));
  // A broken table4.json: its path and the parser's reason.
  write_file(dir / "broken" / "table4" / "ctms" / "table4.json", "{\"rows\": [");
  one_line(run_ipbench("report " + (dir / "broken").string() + " --out " + (dir / "o3").string()),
           (dir / "broken" / "table4" / "ctms" / "table4.json").string() + ": not valid JSON");
  EXPECT_FALSE(fs::exists(dir / "o3"));
  write_file(dir / "broken_stress" / "stress" / "s" / "ctms" / "stress.json", "{\"scores\": {");
  one_line(run_ipbench("report " + (dir / "broken_stress").string() + " --out " + (dir / "o4").string()),
           (dir / "broken_stress" / "stress" / "s" / "ctms" / "stress.json").string() + ": not valid JSON");
  EXPECT_FALSE(fs::exists(dir / "o4"));
  // --out naming a folder that is not a report is refused and left as it was.
  write_file(dir / "precious" / "notes.txt", "mine");
  const auto r = run_ipbench("report " + results().string() + " --out " + (dir / "precious").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(slurp(dir / "precious" / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir / "precious" / "index.html"));
}

TEST(Report, ASecondReportReplacesTheFirstAsAUnit) {
  const fs::path site = make_site("site_replace");
  write_file(site / "stale.txt", "from before");
  const auto res = run_ipbench("report " + results().string() + " --out " + site.string());
  ASSERT_EQ(res.code, 0) << res.out;
  EXPECT_FALSE(fs::exists(site / "stale.txt"));
  EXPECT_TRUE(fs::exists(site / "index.html"));
  // The default folder is RESULTS/report, and no report, its own or another, is read as an input.
  const fs::path copy = tmp_dir("site_results_copy");
  fs::copy(results(), copy, fs::copy_options::recursive);
  fs::copy(site, copy / "old_report", fs::copy_options::recursive);
  const auto def = run_ipbench("report " + copy.string());
  ASSERT_EQ(def.code, 0) << def.out;
  EXPECT_NE(def.out.find("report: 1 tables, "), std::string::npos) << def.out;
  EXPECT_TRUE(fs::exists(copy / "report" / "index.html"));
  const auto again = run_ipbench("report " + copy.string());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("report: 1 tables, "), std::string::npos) << again.out;
  EXPECT_FALSE(fs::exists(copy / "report" / "files" / "report"));
  EXPECT_FALSE(fs::exists(copy / "report" / "files" / "old_report"));
}

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--make-results") return make_results();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(Report, ARunsMetricColumnsAreTheDescriptorsHeadingsAndValues) {
  // A run's metrics table: one column per metric, headed by its descriptor's heading and unit
  // (src/sim/metric_descriptors.hpp), each cell the controller's value in metrics.json.
  using ipbench::sim::MetricId;
  const fs::path dir = tmp_dir("site_run_columns");
  nlohmann::json c = {{"type", "lqr"}};
  int v = 1;  // whole numbers, which the page prints as they are ("{:.4g}")
  for (const auto& d : ipbench::sim::metric_descriptors()) c[std::string(d.name)] = static_cast<double>(v++);
  c["failed"] = true;
  c["failure_reason"] = "rail_end";
  write_file(dir / "results" / "one" / "metrics.json",
             nlohmann::json{{"scenario", "one"}, {"preset", "ctms"}, {"controllers", {{"lqr", c}}}}.dump());
  write_file(dir / "results" / "one" / "resolved_scenario.yaml", "name: one\n");
  const auto r = run_ipbench("report " + (dir / "results").string() + " --out " + (dir / "site").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string html = slurp(dir / "site" / "index.html");
  std::string head = "<th>controller</th><th>type</th>", row = "<tr><th>lqr</th><td>lqr</td>";
  for (MetricId id : {MetricId::max_abs_theta_rad, MetricId::settling_time_s, MetricId::control_energy,
                      MetricId::max_abs_u}) {
    const auto& d = ipbench::sim::metric(id);
    head += "<th>" + ipbench::sim::metric_heading(d) + "</th>";
    row += "<td>" + std::to_string(static_cast<int>(c[std::string(d.name)].get<double>())) + "</td>";
  }
  head += "<th>failed</th><th>reason</th>";
  row += "<td class=\"bad\">yes</td><td>rail_end</td></tr>";
  EXPECT_NE(html.find(head), std::string::npos) << head;
  EXPECT_NE(html.find(row), std::string::npos) << row;
  // The headings as the page has always printed them.
  EXPECT_NE(html.find("<th>peak abs(theta) [rad]</th><th>settling [s]</th><th>energy [N^2 s]</th><th>max abs(u) [N]</th>"),
            std::string::npos);
}

namespace {

// The HTML of one element of the page: from its id to the end of the section it is in, cut before the next block
// of the same class.
std::string block(const std::string& html, const std::string& id, const std::string& next) {
  const auto start = html.find("id=\"" + id + "\"");
  if (start == std::string::npos) return "";
  auto end = html.find("</section>", start);
  const auto other = html.find(next, start + 1);
  if (other != std::string::npos && other < end) end = other;
  return html.substr(start, end - start);
}

std::string g3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string plain_g(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The cells (their text, tags removed) of each row of the pipe tables of a markdown file, as the test reads it.
std::vector<std::vector<std::string>> md_rows(const std::string& md) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(md);
  std::string line;
  bool after_rule = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      after_rule = false;
      continue;
    }
    if (line.rfind("|---", 0) == 0) {
      after_rule = true;
      continue;
    }
    if (!after_rule) continue;  // a header
    std::vector<std::string> cells;
    std::stringstream ls(line.substr(1, line.size() - 2));
    std::string cell;
    while (std::getline(ls, cell, '|')) cells.push_back(cell.substr(cell.find_first_not_of(' '), cell.find_last_not_of(' ') - cell.find_first_not_of(' ') + 1));
    rows.push_back(cells);
  }
  return rows;
}

std::string strip_tags(const std::string& s) { return std::regex_replace(s, std::regex("<[^>]*>"), ""); }

// The At-a-glance cell of `row` under group `group` for `preset`: its <td ...> ... </td>, "" when absent.
std::string glance_cell(const std::string& html, const std::string& group, const std::string& row, const std::string& preset) {
  const auto section = html.find("<section id=\"glance\">");
  if (section == std::string::npos) return "";
  const std::string glance = html.substr(section, html.find("</section>", section) - section);
  std::vector<std::string> presets;
  const std::regex head("<th>preset <code>([^<]+)</code></th>");
  for (auto it = std::sregex_iterator(glance.begin(), glance.end(), head); it != std::sregex_iterator(); ++it) presets.push_back((*it)[1]);
  const auto col = std::find(presets.begin(), presets.end(), preset);
  if (col == presets.end()) return "";
  const auto g = glance.find(">" + html_text(group) + "</th></tr>");
  if (g == std::string::npos) return "";
  // The row's heading is its label, then its unit when every value of the row has the same one.
  auto r = glance.find(">" + html_text(row), g);
  while (r != std::string::npos && glance.compare(r + 1 + html_text(row).size(), 5, "</th>") != 0 &&
         glance.compare(r + 1 + html_text(row).size(), 2, " [") != 0)
    r = glance.find(">" + html_text(row), r + 1);
  const auto next_group = glance.find("<tr class=\"group\">", g + 1);
  if (r == std::string::npos || (next_group != std::string::npos && r > next_group)) return "";
  const std::string tr = glance.substr(r, glance.find("</tr>", r) - r);
  std::vector<std::string> cells;
  const std::regex td("<td[^>]*>.*?</td>");
  for (auto it = std::sregex_iterator(tr.begin(), tr.end(), td); it != std::sregex_iterator(); ++it) cells.push_back((*it)[0]);
  const std::size_t k = static_cast<std::size_t>(col - presets.begin());
  return k < cells.size() ? cells[k] : "";
}

std::string attr(const std::string& td, const std::string& name) {
  std::smatch m;
  return std::regex_search(td, m, std::regex(name + "=\"([^\"]*)\"")) ? std::string(m[1]) : std::string("?");
}

}  // namespace

TEST(Report, EachStressFolderHasItsTableFiguresEpisodesAndFiles) {
  const fs::path site = make_site("site_stress");
  const std::string html = slurp(site / "index.html");
  ASSERT_NE(html.find("<section id=\"stress\">"), std::string::npos);
  for (const std::string rel : {"stress/small_base/ctms", "stress_tuned/small_base/ctms"}) {
    const nlohmann::json j = read_json(results() / rel / "stress.json");
    std::string id = "stress-" + rel;
    std::replace(id.begin(), id.end(), '/', '-');
    std::replace(id.begin(), id.end(), '_', '-');
    const std::string b = block(html, id, "<div class=\"stress ");
    ASSERT_FALSE(b.empty()) << id;
    // Labelled defaults or tuned as stress.json says, and the tuned one is the tuned one.
    EXPECT_EQ(j["tuned"].get<bool>(), rel.rfind("stress_tuned", 0) == 0);
    EXPECT_NE(b.find(j["tuned"].get<bool>() ? "<span class=\"kind\">tuned controllers</span>" : "<span class=\"kind\">defaults</span>"),
              std::string::npos) << id;
    EXPECT_NE(html.find("class=\"stress " + std::string(j["tuned"].get<bool>() ? "tuned" : "defaults") + "\" id=\"" + id + "\""),
              std::string::npos);
    // The episodes against the full grid, from stress.json.
    EXPECT_NE(b.find("<strong>" + std::to_string(j["episodes"]["run"].get<int>()) + "</strong> run, against <strong>" +
                     std::to_string(j["episodes"]["full_grid"].get<int>()) + "</strong> for the full grid"),
              std::string::npos) << b.substr(0, 2000);
    // Its files, copied in.
    for (const char* f : {"stress.csv", "stress.json", "breaking_points.csv", "summary.md"})
      EXPECT_NE(b.find("href=\"files/" + rel + "/" + f + "\""), std::string::npos) << f;
    EXPECT_NE(b.find("Made by <code class=\"command\">ipbench stress "), std::string::npos);
    // summary.md's tables: every body row, cell for cell.
    const auto rows = md_rows(slurp(results() / rel / "summary.md"));
    ASSERT_EQ(rows.size(), 2 * j["controllers"].size()) << "breaking points and scores by category";
    std::size_t at = 0;  // the rows in order: the breaking points', then the scores'
    for (const auto& row : rows) {
      for (std::size_t k = 0; k < row.size(); ++k) {
        const std::string open = k == 0 ? "<tr><th>" + html_text(row[0]) + "</th>" : "<td";
        at = b.find(open, at);
        ASSERT_NE(at, std::string::npos) << row[0] << " cell " << k;
        const auto close = b.find(k == 0 ? "</th>" : "</td>", at);
        const std::string inner = b.substr(at, close - at);
        EXPECT_EQ(strip_tags(inner.substr(inner.find('>', k == 0 ? 4 : 0) + 1)), html_text(row[k])) << row[0] << " cell " << k;
        at = close;
      }
    }
    // The scores chart, then one figure per effect, captioned with the effect's label, decoded from the copy.
    EXPECT_NE(b.find("<img src=\"files/" + rel + "/scores.png\""), std::string::npos);
    ASSERT_EQ(j["effects"].size(), 1u);
    for (const auto& e : j["effects"]) {
      const std::string png = "files/" + rel + "/stress_" + e["name"].get<std::string>() + ".png";
      const auto f = b.find("<img src=\"" + png + "\"");
      ASSERT_NE(f, std::string::npos) << png;
      const std::string caption = b.substr(f, b.find("</figcaption>", f) - f);
      EXPECT_NE(caption.find("<figcaption>" + html_text(e["label"].get<std::string>() + " [" + e["unit"].get<std::string>() + "]")),
                std::string::npos) << caption;
      EXPECT_NE(caption.find("Made by"), std::string::npos);
      EXPECT_EQ(slurp(site / png), slurp(results() / rel / ("stress_" + e["name"].get<std::string>() + ".png")));
      EXPECT_EQ(slurp(site / png).substr(1, 3), "PNG");
    }
  }
  // The defaults before the tuned controllers of the same scenario and preset.
  EXPECT_LT(html.find("id=\"stress-stress-small-base-ctms\""), html.find("id=\"stress-stress-tuned-small-base-ctms\""));
}

TEST(Report, ThePageOpensWithWhoLeadsComputedFromTheOutputsJson) {
  const fs::path site = make_site("site_glance");
  const std::string html = slurp(site / "index.html");
  ASSERT_NE(html.find("<main>\n<section id=\"glance\">"), std::string::npos) << "the first section";
  EXPECT_NE(html.find("<li><a href=\"#glance\">At a glance</a></li>\n<li><a href=\"#table-table4\">"), std::string::npos);
  struct Entry {
    std::string c;
    double v, lo, hi;  // value and where it can lie
  };
  // Higher is better in `es`; the leader and the runner-up, and whether the leader is clearly ahead.
  auto expect_cell = [&](const std::string& td, std::vector<Entry> es, bool higher, bool half_open, const std::string& what) {
    std::stable_sort(es.begin(), es.end(), [&](const Entry& a, const Entry& b) { return higher ? a.v > b.v : a.v < b.v; });
    ASSERT_GE(es.size(), 2u) << what;
    ASSERT_FALSE(td.empty()) << what;
    const bool apart = higher ? (half_open ? es[0].lo >= es[1].hi : es[0].lo > es[1].hi)
                              : (half_open ? es[0].hi <= es[1].lo : es[0].hi < es[1].lo);
    const bool clear = es[0].v != es[1].v && apart;
    EXPECT_EQ(attr(td, "data-leader"), es[0].c) << what << ": " << td;
    EXPECT_EQ(attr(td, "data-runner-up"), es[1].c) << what << ": " << td;
    EXPECT_EQ(attr(td, "data-clear"), clear ? "yes" : "no") << what << ": " << td;
    EXPECT_EQ(td.find("no clear leader") != std::string::npos, !clear) << what << ": " << td;
  };

  // Stress: the highest score, its Wilson interval against the runner-up's; the largest input delay that passes,
  // its limit in [breaking point, first failing level).
  for (const auto& [rel, group] : std::vector<std::pair<std::string, std::string>>{
           {"stress/small_base/ctms", "Stress, small_base, defaults (ipbench stress)"},
           {"stress_tuned/small_base/ctms", "Stress, small_base, tuned controllers (ipbench stress)"}}) {
    const nlohmann::json j = read_json(results() / rel / "stress.json");
    std::vector<Entry> scores, delays;
    for (const auto& c : j["controllers"]) {
      const auto& s = j["scores"][c.get<std::string>()];
      scores.push_back({c, s["score"], s["score_wilson95"][0], s["score_wilson95"][1]});
      const auto& bp = j["breaking_points"][c.get<std::string>()]["input_delay"]["up"];
      if (!bp["nominal_passed"].get<bool>()) continue;
      const double level = bp["level"];
      const double first_failing =
          bp["every_level_passed"].get<bool>() ? INFINITY : std::stod(bp["first_failing_level"].get<std::string>());
      delays.push_back({c, level, level, first_failing});
    }
    const std::string score_td = glance_cell(html, group, "stress score [95 % interval]", "ctms");
    expect_cell(score_td, scores, true, false, rel + " score");
    // The leader's value as stress.json has it, with its interval.
    std::stable_sort(scores.begin(), scores.end(), [](const Entry& a, const Entry& b) { return a.v > b.v; });
    EXPECT_NE(score_td.find(scores[0].c + "</span> (" + g3(scores[0].v) + " [" + g3(scores[0].lo) + ", " + g3(scores[0].hi) + "])"),
              std::string::npos) << score_td;
    EXPECT_NE(score_td.find("href=\"#stress-" + std::regex_replace(rel, std::regex("[/_]"), "-") + "\""), std::string::npos);
    if (delays.size() >= 2) expect_cell(glance_cell(html, group, "largest input delay passed", "ctms"), delays, true, true, rel + " delay");
  }

  // Table 4: the peak abs(theta) of the base scenario (the larger of overshoot and undershoot), the lowest wins;
  // settling time and control effort as their rows say.
  const nlohmann::json t = read_json(results() / "table4" / "ctms" / "table4.json");
  auto row_of = [&](const std::string& metric) -> const nlohmann::json& {
    for (const auto& r : t["rows"])
      if (r["metric"] == metric) return r;
    throw std::runtime_error("no row " + metric);
  };
  std::vector<Entry> peaks, settling;
  for (const auto& c : t["controllers"]) {
    const std::string n = c;
    if (row_of("failed")["values"][n]["ours"] == true) continue;
    const double p = std::max(row_of("overshoot_peak_rad")["values"][n]["ours"].get<double>(),
                              row_of("undershoot_peak_rad")["values"][n]["ours"].get<double>());
    peaks.push_back({n, p, p, p});
    const auto& st = row_of("settling_time_s")["values"][n]["ours"];
    if (st.is_number()) settling.push_back({n, st, st, st});
  }
  const std::string group = "Table 4, the defaults";
  expect_cell(glance_cell(html, group, "peak abs(theta)", "ctms"), peaks, false, false, "table4 peak");
  if (settling.size() >= 2)
    expect_cell(glance_cell(html, group, row_of("settling_time_s")["label"], "ctms"), settling, false, false, "table4 settling");
  EXPECT_NE(glance_cell(html, group, "peak abs(theta)", "ctms").find("href=\"#table-table4-ctms\""), std::string::npos);

  // The tuned fronts: at each effort level, the smallest test-seed peak of the best-peak candidates.
  const nlohmann::json tu = read_json(results() / "tuned" / "ctms" / "tuning.json");
  std::map<double, std::vector<Entry>> by_level;
  for (const auto& [c, v] : tu["controllers"].items())
    for (const auto& l : v["front_levels"])
      if (l["best_peak"].is_object()) {
        const double p = l["best_peak"]["test"]["max_abs_theta_rad"];
        by_level[l["level"].get<double>()].push_back({c, p, p, p});
      }
  ASSERT_FALSE(by_level.empty());
  for (const auto& [level, es] : by_level)
    if (es.size() >= 2)
      expect_cell(glance_cell(html, "Tuned fronts, small_base (ipbench tune, test-seed means)",
                              "best peak abs(theta), effort <= " + plain_g(level), "ctms"),
                  es, false, false, "front at " + plain_g(level));
}

TEST(Report, WithoutStressFoldersThereIsNoStressSectionAndTheSummaryStillLeads) {
  const fs::path dir = tmp_dir("site_no_stress");
  fs::create_directories(dir);
  fs::copy(results(), dir / "results", fs::copy_options::recursive);
  fs::remove_all(dir / "results" / "stress");
  fs::remove_all(dir / "results" / "stress_tuned");
  const auto r = run_ipbench("report " + (dir / "results").string() + " --out " + (dir / "site").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(" 1 sweeps, 0 stresses -> "), std::string::npos) << r.out;
  const std::string html = slurp(dir / "site" / "index.html");
  EXPECT_EQ(html.find("id=\"stress\""), std::string::npos);
  EXPECT_EQ(html.find("Stress, "), std::string::npos);
  EXPECT_NE(html.find("<section id=\"glance\">"), std::string::npos);
  EXPECT_FALSE(glance_cell(html, "Table 4, the defaults", "peak abs(theta)", "ctms").empty());
  // And a results folder with nothing but one stress output is a report too.
  fs::create_directories(dir / "only" / "stress" / "small_base");
  fs::copy(results() / "stress" / "small_base" / "ctms", dir / "only" / "stress" / "small_base" / "ctms", fs::copy_options::recursive);
  const auto o = run_ipbench("report " + (dir / "only").string() + " --out " + (dir / "site_only").string());
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("report: 0 tables, 2 figures, 0 runs, 0 videos, 0 tunings, 0 sweeps, 1 stresses -> "), std::string::npos) << o.out;
  const std::string only = slurp(dir / "site_only" / "index.html");
  EXPECT_NE(only.find("<main>\n<section id=\"glance\">"), std::string::npos);
  EXPECT_FALSE(glance_cell(only, "Stress, small_base, defaults (ipbench stress)", "stress score [95 % interval]", "ctms").empty());
}
