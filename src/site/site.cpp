#include "site/site.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include "api/config.hpp"
#include "host/data_files.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "sim/metric_descriptors.hpp"
#include "report_css.hpp"
#include "report_js.hpp"

namespace ipbench::site {
namespace fs = std::filesystem;
using nlohmann::json;
using sim::MetricId;

namespace {

// ---------------------------------------------------------------------------------------------------------------
// Small text helpers.

std::string esc(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

// A path in a URL: every byte but unreserved ones and '/' percent-encoded.
std::string url_path(const std::string& p) {
  std::string out;
  for (unsigned char c : p) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

std::string slug(const std::string& s) {
  std::string out;
  for (unsigned char c : s) out += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '-';
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ConfigError(p.string() + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json read_json(const fs::path& p) {
  try {
    return json::parse(read_text(p));
  } catch (const json::exception& e) {
    throw ConfigError(p.string() + ": not valid JSON: " + e.what());
  }
}

// A JSON value, null when a key on the way is missing. Every read of an output's JSON goes through here:
// operator[] of a const json with a missing key is undefined behaviour, and older outputs lack newer keys.
const json& at(const json& j, std::initializer_list<const char*> keys) {
  static const json null_value;
  const json* cur = &j;
  for (const char* k : keys) {
    if (!cur->is_object()) return null_value;
    const auto it = cur->find(k);
    if (it == cur->end()) return null_value;
    cur = &*it;
  }
  return *cur;
}

std::string text_of(const json& j, const std::string& fallback = "") { return j.is_string() ? j.get<std::string>() : fallback; }

// A metric's key in the outputs' JSON (the descriptors' names are string literals, so data() ends in '\0').
const char* key(MetricId id) { return sim::metric(id).name.data(); }

// A number as a table shows it: 4 significant digits; '-' for null; yes/no; text as is.
std::string cell_text(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump();
}

// Numbers for the charts' data: 6 significant digits (the traces are written with 9), null for NaN and inf.
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("null"); }

// CSV as rows of cells; double quotes group a cell and "" is a quote inside it.
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  const std::string text = read_text(p);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = any = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      any = true;
    } else if (c == '\n') {
      row.push_back(cell);
      rows.push_back(row);
      row.clear();
      cell.clear();
      any = false;
    } else if (c != '\r') {
      cell += c;
      any = true;
    }
  }
  if (any) {
    row.push_back(cell);
    rows.push_back(row);
  }
  if (quoted) throw ConfigError(p.string() + ": unterminated quoted CSV cell");
  return rows;
}

std::optional<double> parse_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// ---------------------------------------------------------------------------------------------------------------
// What the results folder holds.

struct Found {
  std::map<std::string, std::vector<fs::path>> table_sets;  ///< set folder name -> preset folders
  std::vector<fs::path> runs, tunings, sweeps, videos;      ///< folders (videos: the .mp4 files)
  std::vector<fs::path> stresses;                           ///< `ipbench stress` folders (stress.json)
};

const std::vector<std::string> kPresetOrder = {"paper", "ctms", "ip02"};

// Sort key of a preset folder: the paper's presets first, in the paper's order.
std::pair<int, std::string> preset_key(const fs::path& p) {
  const std::string name = p.filename().string();
  const auto it = std::find(kPresetOrder.begin(), kPresetOrder.end(), name);
  return {it == kPresetOrder.end() ? 99 : static_cast<int>(it - kPresetOrder.begin()), name};
}

Found scan(const fs::path& root, const fs::path& skip) {
  Found f;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw ConfigError(root.string() + ": cannot be read: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    // Staging folders, locks and journals of the commands start with a dot; the site itself is not an input.
    if (!name.empty() && name[0] == '.') {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory()) {
      // A report (this one or another) holds copies of its inputs: reading them would show everything twice.
      const bool report = fs::equivalent(p, skip, ec) ||
                          (fs::is_regular_file(p / "index.html") && fs::is_regular_file(p / "assets" / "report.js"));
      if (report || it.depth() >= 3) it.disable_recursion_pending();
      if (report) continue;
      if (fs::is_regular_file(p / "table4.json")) f.table_sets[p.parent_path().lexically_relative(root).string()].push_back(p);
      if (fs::is_regular_file(p / "tuning.json")) f.tunings.push_back(p);
      if (fs::is_regular_file(p / "runs.json") && fs::is_regular_file(p / "summary.csv")) f.sweeps.push_back(p);
      if (fs::is_regular_file(p / "stress.json")) f.stresses.push_back(p);
      if (fs::is_regular_file(p / "metrics.json") && fs::is_regular_file(p / "resolved_scenario.yaml")) f.runs.push_back(p);
      continue;
    }
    if (p.extension() == ".mp4" && fs::is_regular_file(fs::path(p).replace_extension(".json"))) f.videos.push_back(p);
  }
  for (auto& [set, presets] : f.table_sets)
    std::sort(presets.begin(), presets.end(), [](const fs::path& a, const fs::path& b) { return preset_key(a) < preset_key(b); });
  for (auto* v : {&f.runs, &f.tunings, &f.sweeps, &f.videos, &f.stresses}) std::sort(v->begin(), v->end());
  return f;
}

// ---------------------------------------------------------------------------------------------------------------
// The site being built: HTML, data scripts and the files it copies in.

class Site {
 public:
  Site(fs::path results, fs::path out_final) : results_(std::move(results)), out_final_(std::move(out_final)) {}

  /// The site's URL of a results file, which is copied in under files/ (same relative path).
  std::string file(const fs::path& source) {
    const std::string rel = "files/" + source.lexically_relative(results_).generic_string();
    copies_[rel] = source;
    return url_path(rel);
  }
  /// A link to a results file, named by its file name.
  std::string file_link(const fs::path& source) {
    return fmt::format("<a href=\"{}\">{}</a>", file(source), esc(source.filename().string()));
  }
  /// Links to those of `names` that exist in `dir`.
  std::string file_links(const fs::path& dir, std::initializer_list<const char*> names) {
    std::string out;
    for (const char* n : names)
      if (fs::is_regular_file(dir / n)) out += (out.empty() ? "" : " · ") + file_link(dir / n);
    return out;
  }
  /// The results-relative name of a folder, for headings.
  std::string shown(const fs::path& p) const {
    const std::string r = p.lexically_relative(results_).generic_string();
    return r.empty() || r == "." ? results_.filename().string() : r;
  }
  /// A link from the site to a file of the ipbench source or installation (docs), "" when it is not there.
  std::string doc_link(const std::string& relative) const {
    const fs::path doc = fs::path(host::data_dir()) / relative;
    std::error_code ec;
    if (!fs::is_regular_file(doc, ec)) return "";
    const fs::path rel = fs::weakly_canonical(doc, ec).lexically_relative(fs::weakly_canonical(out_final_, ec));
    return url_path(rel.generic_string());
  }
  void data(const std::string& name, const std::string& js) { data_[name] = js; }

  const std::map<std::string, fs::path>& copies() const { return copies_; }
  const std::map<std::string, std::string>& data_scripts() const { return data_; }

  std::string html;
  std::vector<std::pair<std::string, std::string>> toc;  ///< section id, title

 private:
  fs::path results_, out_final_;
  std::map<std::string, fs::path> copies_;
  std::map<std::string, std::string> data_;
};

// "Made by `COMMAND` at revision REV (ipbench V, MuJoCo M)" from an output's provenance.
std::string made_by(const json& provenance, const std::string& fallback_command) {
  const std::string command = text_of(at(provenance, {"command"}), fallback_command);
  const std::string rev = text_of(at(provenance, {"git_revision"}), "unknown");
  std::string extra;
  if (at(provenance, {"git_tree_dirty"}) == json(true)) extra += ", with uncommitted changes";
  return fmt::format(
      "Made by <code class=\"command\">{}</code> at revision <code class=\"revision\">{}</code>{} (ipbench {}, MuJoCo "
      "{}, {}).",
      esc(command), esc(rev.substr(0, 12)), extra, esc(text_of(at(provenance, {"ipbench_version"}), "?")),
      esc(text_of(at(provenance, {"mujoco_version"}), "?")), esc(text_of(at(provenance, {"compiler"}), "?")));
}

// ---------------------------------------------------------------------------------------------------------------
// Table 4.

struct Ranked {
  std::set<std::string> ours, paper;  ///< controllers holding the best value of the row
};

// The best of ours and of the paper's in a row, by the row's "better"; equal values share the mark, and a row
// where every value is equal is not marked. A controller whose nominal run failed is not ranked: its peak or
// effort would be cut short by the failure.
Ranked rank_row(const json& row, const std::vector<std::string>& controllers, const std::set<std::string>& failed) {
  Ranked r;
  const std::string better = text_of(at(row, {"better"}));
  if (better != "lower" && better != "higher") return r;
  const double sign = better == "lower" ? 1.0 : -1.0;
  auto pick = [&](auto value_of, std::set<std::string>& marked) {
    std::optional<double> best;
    std::map<std::string, double> values;
    for (const auto& c : controllers) {
      if (failed.count(c)) continue;
      const std::optional<double> v = value_of(c);
      if (!v) continue;
      values[c] = sign * *v;
      if (!best || sign * *v < *best) best = sign * *v;
    }
    if (values.size() < 2) return;  // one value is not a ranking
    std::set<std::string> tied;
    for (const auto& [c, v] : values)
      if (std::abs(v - *best) <= 1e-12 * std::max(1.0, std::abs(*best))) tied.insert(c);
    // Everyone equal (no faults anywhere, every plant within range) says nothing about who is better.
    if (tied.size() < values.size()) marked = std::move(tied);
  };
  const json& values = at(row, {"values"});
  pick(
      [&](const std::string& c) -> std::optional<double> {
        const json& v = at(values, {c.c_str(), "ours"});
        return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
      },
      r.ours);
  pick(
      [&](const std::string& c) -> std::optional<double> {
        const json& v = at(values, {c.c_str(), "paper"});
        return v.is_string() ? parse_number(v.get<std::string>()) : std::nullopt;
      },
      r.paper);
  return r;
}

std::string table_set_title(const std::string& set) {
  if (set == "table4") return "Table 4, the defaults";
  if (set == "table4_tuned") return "Table 4, every controller tuned with the same budget";
  if (set == "table4_ideal_impulse") return "Table 4, the other reading of \"1 N impulsive\": an ideal 1 N s impulse";
  return "Table 4: " + set;
}

std::string table_html(Site& site, const fs::path& dir, const json& t, const std::string& rows_doc) {
  std::vector<std::string> controllers;
  for (const auto& c : at(t, {"controllers"})) controllers.push_back(c.get<std::string>());
  std::set<std::string> failed;
  for (const auto& row : at(t, {"rows"}))
    if (text_of(at(row, {"metric"})) == key(MetricId::failed))
      for (const auto& c : controllers)
        if (at(at(row, {"values"}), {c.c_str(), "ours"}) == json(true)) failed.insert(c);
  std::string h = "<div class=\"table-wrap\"><table class=\"table4\">\n<thead><tr><th rowspan=\"2\">row</th>"
                  "<th rowspan=\"2\">unit</th>";
  for (const auto& c : controllers) h += fmt::format("<th colspan=\"2\" class=\"controller\">{}</th>", esc(c));
  h += "</tr>\n<tr>";
  for (std::size_t i = 0; i < controllers.size(); ++i) h += "<th class=\"paper\">paper</th><th class=\"ours\">ours</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& row : at(t, {"rows"})) {
    const Ranked ranked = rank_row(row, controllers, failed);
    const std::string definition = text_of(at(row, {"definition"}));
    const std::string better = text_of(at(row, {"better"}));
    h += fmt::format("<tr id=\"{}-{}\"><th class=\"row\"><span class=\"label\">{}</span>", slug(site.shown(dir)),
                     esc(text_of(at(row, {"metric"}))), esc(text_of(at(row, {"label"}))));
    if (!definition.empty() || !better.empty()) {
      h += "<div class=\"definition\">" + esc(definition);
      if (!better.empty()) h += fmt::format(" <em>({} is better)</em>", esc(better));
      if (!rows_doc.empty()) h += fmt::format(" <a href=\"{}#rows\">docs/table4.md</a>", rows_doc);
      h += "</div>";
    }
    h += fmt::format("</th><td class=\"unit\">{}</td>", esc(text_of(at(row, {"unit"}))));
    for (const auto& c : controllers) {
      const json& paper = at(at(row, {"values"}), {c.c_str(), "paper"});
      const json& ours = at(at(row, {"values"}), {c.c_str(), "ours"});
      std::string paper_class = "paper", ours_class = "ours";
      if (ranked.paper.count(c)) paper_class += " paper-best";
      if (ranked.ours.count(c)) ours_class += " best";
      if (ours == json(true) || (text_of(at(row, {"metric"})) == key(MetricId::failure_reason) && ours.is_string()))
        ours_class += " bad";
      const std::string title = ours.is_number() ? fmt::format(" title=\"{:.9g}\"", ours.get<double>()) : "";
      h += fmt::format("<td class=\"{}\">{}</td><td class=\"{}\"{}>{}{}</td>", paper_class, esc(cell_text(paper)), ours_class,
                       title, ranked.ours.count(c) ? "&#9733; " : "", esc(cell_text(ours)));
    }
    h += "</tr>\n";
  }
  h += "</tbody></table></div>\n";
  if (!failed.empty()) {
    std::string names;
    for (const auto& c : failed) names += (names.empty() ? "" : ", ") + c;
    h += "<p class=\"note\">Not ranked (their nominal run failed): " + esc(names) + ".</p>\n";
  }
  return h;
}

// The captions of the figures `ipbench table4` draws (src/report/figures.cpp).
std::string figure_caption(const std::string& file) {
  static const std::map<std::string, std::string> captions = {
      {"fig2_open_loop.png", "Fig. 2: the open-loop plant (u = 0) after the disturbance"},
      {"fig5_states.png", "Fig. 5: the states of every controller in the base scenario"},
      {"fig6_control.png", "Fig. 6: the control force u(t) of every controller"},
      {"fig7_forces.png", "Fig. 7: the pole angle under pulses of several amplitudes"},
      {"fig8_poles.png", "Fig. 8: closed-loop poles of the linearized loops"},
      {"fig9_bode.png", "Fig. 9: Bode plot of the loop broken at the plant input"},
      {"front.png", "The tuned fronts: peak and settling time against control effort"},
      {"convergence.png", "Tuning convergence: the best cost after each episode"},
  };
  const auto it = captions.find(file);
  return it == captions.end() ? file : it->second;
}

std::string figures_html(Site& site, const std::vector<fs::path>& pngs, const std::string& made) {
  std::string h = "<div class=\"figures\">\n";
  for (const auto& png : pngs)
    h += fmt::format(
        "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1} ({2}). {3}</figcaption></figure>\n",
        site.file(png), esc(figure_caption(png.filename().string())), esc(site.shown(png)), made);
  return h + "</div>\n";
}

std::vector<fs::path> pngs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Where the videos go: beside the numbers, right after the defaults' table.
constexpr const char* kAfterMainTable = "<!-- videos -->\n";

// "presets paper and ctms" of a table set's folders.
std::string plural_presets(const std::vector<fs::path>& dirs) {
  std::string names;
  for (std::size_t i = 0; i < dirs.size(); ++i)
    names += (i == 0 ? "" : i + 1 == dirs.size() ? " and " : ", ") + dirs[i].filename().string();
  return (dirs.size() == 1 ? "preset " : "presets ") + names;
}

int table_sections(Site& site, const Found& found, int& figure_count) {
  const std::string rows_doc = site.doc_link("docs/table4.md");
  std::vector<std::string> sets;
  for (const auto& [set, presets] : found.table_sets) sets.push_back(set);
  // The defaults' table first: it is the one the README shows.
  std::stable_sort(sets.begin(), sets.end(), [](const std::string& a, const std::string& b) {
    return (a == "table4" ? 0 : 1) < (b == "table4" ? 0 : 1);
  });
  int tables = 0;
  std::string figures;
  for (const auto& set : sets) {
    const std::string id = "table-" + slug(set);
    // The first set (the defaults) is open; the others are one click away, so the page stays short.
    const bool open = set == sets.front();
    site.toc.emplace_back(id, table_set_title(set));
    site.html += fmt::format("<section id=\"{}\" class=\"table-set\">\n<h2>{}</h2>\n", id, esc(table_set_title(set)));
    if (!open)
      site.html += fmt::format("<details><summary>Show the tables of {} (<code>{}/</code>)</summary>\n", esc(plural_presets(found.table_sets.at(set))), esc(set));
    site.html += "<p class=\"legend\">Each cell reads <span class=\"paper\">paper</span> | <span class=\"ours\">ours</span>. "
                 "<span class=\"best\">&#9733; ours</span>: the best of our measured values in the row; "
                 "<span class=\"paper-best\">underlined</span>: the best of the paper's values (copied by the paper "
                 "from other papers and other plants). Rows without an order (a count, a margin of an open-loop "
                 "unstable plant) are not marked. Hover over a value for all its digits.</p>\n";
    for (const auto& dir : found.table_sets.at(set)) {
      const json t = read_json(dir / "table4.json");
      const std::string preset = text_of(at(t, {"preset"}), dir.filename().string());
      const std::string made = made_by(at(t, {"provenance"}), "ipbench table4 --preset " + preset);
      site.html += fmt::format("<div class=\"preset\" id=\"{}-{}\"><h3>Preset <code>{}</code></h3>\n", id, slug(preset),
                               esc(preset));
      site.html += "<p class=\"made\">" + made + " " +
                   site.file_links(dir, {"table4.md", "table4.csv", "table4.json", "provenance.json", "resolved_scenario.yaml",
                                         "resolved_table4_spec.yaml"}) +
                   "</p>\n";
      site.html += "<p class=\"caption\">" + esc(text_of(at(t, {"caption"}))) + "</p>\n";
      site.html += table_html(site, dir, t, rows_doc);
      site.html += "</div>\n";
      ++tables;
      std::vector<fs::path> pngs = pngs_in(dir / "figures");
      for (const auto& p : pngs_in(dir / "tuning")) pngs.push_back(p);
      if (!pngs.empty()) {
        const std::string heading = fmt::format("{}, preset <code>{}</code>", esc(table_set_title(set)), esc(preset));
        figures += open ? fmt::format("<h3 id=\"figures-{}-{}\">{}</h3>\n", slug(set), slug(preset), heading)
                        : fmt::format("<details id=\"figures-{}-{}\"><summary>{}</summary>\n", slug(set), slug(preset), heading);
        figures += figures_html(site, pngs, made);
        if (!open) figures += "</details>\n";
        figure_count += static_cast<int>(pngs.size());
      }
    }
    if (!open) site.html += "</details>\n";
    site.html += "</section>\n";
    if (open) site.html += kAfterMainTable;
  }
  if (!figures.empty()) {
    site.toc.emplace_back("figures", "The paper's figures, regenerated");
    site.html += "<section id=\"figures\">\n<h2>The paper's figures, regenerated</h2>\n"
                 "<p>Drawn by <code>ipbench table4</code> from runs of the same code as the tables (click for full size).</p>\n" +
                 figures + "</section>\n";
  }
  return tables;
}

// ---------------------------------------------------------------------------------------------------------------
// Runs: interactive traces.

// One controller's trace: the columns the charts draw, from trace.csv.
std::string trace_js(const fs::path& csv) {
  const auto rows = read_csv(csv);
  if (rows.empty()) throw ConfigError(csv.string() + ": empty trace");
  const std::vector<std::string>& header = rows.front();
  std::string js = "{";
  bool first = true;
  for (const char* col : {"t", "theta", "x", "u", "x_ref"}) {
    const auto it = std::find(header.begin(), header.end(), col);
    if (it == header.end()) {
      if (std::string(col) == "t" || std::string(col) == "theta")
        throw ConfigError(csv.string() + ": no '" + col + "' column (is it an ipbench trace.csv?)");
      continue;
    }
    const std::size_t k = static_cast<std::size_t>(it - header.begin());
    std::string values;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::optional<double> v = k < rows[r].size() ? parse_number(rows[r][k]) : std::nullopt;
      values += (r > 1 ? "," : "") + (v ? num(*v) : std::string("null"));
    }
    js += fmt::format("{}\"{}\":[{}]", first ? "" : ",", col, values);
    first = false;
  }
  return js + "}";
}

// The number columns of a run's metrics table, one per controller row, before its failed and reason columns.
constexpr MetricId kRunColumns[] = {MetricId::max_abs_theta_rad, MetricId::settling_time_s, MetricId::control_energy,
                                    MetricId::max_abs_u};

void run_section(Site& site, const std::vector<fs::path>& runs) {
  if (runs.empty()) return;
  site.toc.emplace_back("traces", "Responses, interactive");
  site.html += "<section id=\"traces\">\n<h2>Responses, interactive</h2>\n"
               "<p>Every controller of each <code>ipbench run</code> output on one plot (the true state, as trace.csv "
               "records it). Click a legend entry to hide or show a controller; "
               "hover for values.</p>\n";
  int index = 0;
  for (const auto& dir : runs) {
    const json m = read_json(dir / "metrics.json");
    const json& controllers = at(m, {"controllers"});
    if (!controllers.is_object()) throw ConfigError((dir / "metrics.json").string() + ": controllers: expected an object");
    std::string data = "{\"controllers\":{";
    std::string rows;
    bool first = true;
    for (const auto& [name, c] : controllers.items()) {
      const fs::path trace = dir / name / "trace.csv";
      if (fs::is_regular_file(trace)) {
        data += fmt::format("{}\"{}\":{}", first ? "" : ",", name, trace_js(trace));
        first = false;
      }
      const bool failed = at(c, {key(MetricId::failed)}) == json(true);
      rows += fmt::format("<tr><th>{}</th><td>{}</td>", esc(name), esc(text_of(at(c, {"type"}))));
      for (const MetricId column : kRunColumns) rows += "<td>" + esc(cell_text(at(c, {key(column)}))) + "</td>";
      rows += fmt::format("<td class=\"{}\">{}</td><td>{}</td></tr>\n", failed ? "bad" : "", failed ? "yes" : "no",
                          esc(text_of(at(c, {key(MetricId::failure_reason)}))));
    }
    data += "}}";
    const std::string id = fmt::format("run-{}", index++);
    site.data(id, data);
    const std::string title = fmt::format("{}, preset {}", text_of(at(m, {"scenario"}), site.shown(dir)), text_of(at(m, {"preset"}), "?"));
    site.html += fmt::format("<div class=\"run\" id=\"{}\">\n<h3>{} <span class=\"folder\">({})</span></h3>\n", id, esc(title),
                             esc(site.shown(dir)));
    site.html += "<p class=\"made\">" +
                 made_by(at(m, {"provenance"}), "ipbench run " + text_of(at(m, {"scenario_file"}), "?")) + " " +
                 site.file_links(dir, {"metrics.json", "resolved_scenario.yaml"}) + "</p>\n";
    site.html += fmt::format("<p class=\"caption\">{} Disturbance: {}.</p>\n", esc(text_of(at(m, {"description"}))),
                             esc(text_of(at(m, {"disturbance"}))));
    std::string head = "<th>controller</th><th>type</th>";
    const std::string input_unit = text_of(at(m, {"input_unit"}), "N");  // runs before the unit was recorded: forces
    for (const MetricId column : kRunColumns)
      head += "<th>" + esc(sim::metric_heading(sim::metric(column), input_unit)) + "</th>";
    for (const MetricId column : {MetricId::failed, MetricId::failure_reason})
      head += "<th>" + esc(sim::metric_heading(sim::metric(column))) + "</th>";
    site.html += "<details><summary>Metrics</summary><div class=\"table-wrap\"><table class=\"metrics\"><thead><tr>" + head +
                 "</tr></thead>\n<tbody>\n" + rows + "</tbody></table></div></details>\n";
    site.html += "<div class=\"charts\">\n";
    for (const auto& [signal, axis] : std::vector<std::pair<std::string, std::string>>{
             {"theta", "theta [rad]"}, {"x", "x [m]"}, {"u", "u [" + input_unit + "]"}}) {
      site.html += fmt::format(
          "<div class=\"chart\"><canvas class=\"ipbench-chart\" id=\"{0}-{1}\" data-kind=\"trace\" data-source=\"{0}\" "
          "data-signal=\"{1}\" data-axis=\"{2}\" aria-label=\"{2} against time\"></canvas></div>\n",
          id, signal, esc(axis));
    }
    site.html += "</div>\n</div>\n";
  }
  site.html += "</section>\n";
}

// ---------------------------------------------------------------------------------------------------------------
// Videos.

int video_section(Site& site, const std::vector<fs::path>& videos) {
  if (videos.empty()) return 0;
  site.toc.emplace_back("videos", "Videos");
  site.html += "<section id=\"videos\">\n<h2>Videos</h2>\n";
  for (const auto& mp4 : videos) {
    const fs::path side = fs::path(mp4).replace_extension(".json");
    const json j = read_json(side);
    const std::string codec = text_of(at(j, {"codec"}));
    site.html += fmt::format("<div class=\"video\" id=\"video-{}\">\n<h3>{}, preset {}</h3>\n", slug(site.shown(mp4)),
                             esc(text_of(at(j, {"scenario"}), mp4.stem().string())), esc(text_of(at(j, {"preset"}), "?")));
    site.html += "<p class=\"made\">" + made_by(at(j, {"provenance"}), "ipbench render " + text_of(at(j, {"scenario_file"}), "?")) + " " +
                 site.file_link(mp4) + " · " + site.file_link(side) + "</p>\n";
    site.html += fmt::format("<video controls muted loop preload=\"auto\" playsinline src=\"{}\"></video>\n", site.file(mp4));
    // OpenCV falls back to MPEG-4 Part 2 where H.264 is missing; browsers play neither that nor its container.
    if (codec != "avc1" && codec != "vp09" && codec != "vp80" && !codec.empty())
      site.html += fmt::format("<p class=\"bad\">This video is encoded with {}, which browsers do not play; render it "
                               "where OpenCV's FFmpeg has H.264 (docs/render.md).</p>\n",
                               esc(codec));
    std::string peaks;
    for (const auto& [name, c] : at(j, {"controllers"}).items())
      peaks += fmt::format("{}{}: {}", peaks.empty() ? "" : "; ", name,
                           at(c, {key(MetricId::failed)}) == json(true)
                               ? "FAILED (" + text_of(at(c, {key(MetricId::failure_reason)})) + ")"
                               : "peak " + cell_text(at(c, {key(MetricId::max_abs_theta_rad)})) + " " +
                                     std::string(sim::metric(MetricId::max_abs_theta_rad).unit));
    site.html += fmt::format("<p class=\"caption\">Disturbance: {}. Codec {}. {}.</p>\n</div>\n", esc(text_of(at(j, {"disturbance"}))),
                             esc(codec), esc(peaks));
  }
  site.html += "</section>\n";
  return static_cast<int>(videos.size());
}

// ---------------------------------------------------------------------------------------------------------------
// Tuning.

// The metric columns of the tuning table, each with its default and its tuned value (test-seed means).
constexpr MetricId kTuningColumns[] = {MetricId::max_abs_theta_rad, MetricId::settling_time_s, MetricId::control_energy};

void tuning_section(Site& site, const std::vector<fs::path>& tunings, int& figure_count) {
  if (tunings.empty()) return;
  site.toc.emplace_back("tuning", "Tuning with one optimizer, one budget, one cost");
  site.html += "<section id=\"tuning\">\n<h2>Tuning with one optimizer, one budget, one cost</h2>\n";
  int index = 0;
  for (const auto& dir : tunings) {
    const json t = read_json(dir / "tuning.json");
    const std::string tuning_unit = text_of(at(t, {"input_unit"}), "N");
    const std::string id = fmt::format("tuning-{}", index++);
    site.html += fmt::format("<div class=\"tuning\" id=\"{}\">\n<h3>{}, preset {} <span class=\"folder\">({})</span></h3>\n", id,
                             esc(text_of(at(t, {"scenario"}), "?")), esc(text_of(at(t, {"preset"}), "?")), esc(site.shown(dir)));
    const std::string made = made_by(at(t, {"provenance"}), "ipbench tune " + text_of(at(t, {"scenario_file"}), "?"));
    site.html += "<p class=\"made\">" + made + " " +
                 site.file_links(dir, {"tuned.md", "front.md", "tuning.json", "tuned.csv", "resolved_scenario.yaml"}) + "</p>\n";
    // A tuning without a front (a budget curve, a robust tuning) has no front chart, and its caption, table and
    // figures are one click away, so the page stays short.
    bool has_front = false;
    for (const auto& [name, c] : at(t, {"controllers"}).items())
      has_front = has_front || (c.contains("front") && at(c, {"front"}).is_array() && !at(c, {"front"}).empty());
    if (!has_front) site.html += "<details><summary>Show how it was made, the table and the figures</summary>\n";
    site.html += "<p class=\"caption\">" + esc(text_of(at(t, {"how_made"}))) + "</p>\n";
    std::string head = "<th>controller</th><th>J default</th><th>J tuned</th>";
    for (const MetricId column : kTuningColumns) {
      const sim::MetricDescriptor& d = sim::metric(column);
      // The peak is "peak" here: the table is wide.
      const std::string word = column == MetricId::max_abs_theta_rad ? std::string("peak") : std::string(d.heading);
      for (const char* which : {"default", "tuned"})
        head += "<th>" + esc(word + " " + which + (d.unit.empty() ? "" : " [" + sim::metric_unit(d, tuning_unit) + "]")) + "</th>";
    }
    for (const char* which : {"default", "tuned"})
      head += "<th>" + esc(std::string(sim::metric(MetricId::failed).heading) + " " + which) + "</th>";
    site.html += "<div class=\"table-wrap\"><table class=\"metrics\"><thead><tr>" + head + "</tr></thead>\n<tbody>\n";
    std::string data = "{\"controllers\":{";
    bool first = true;
    for (const auto& [name, c] : at(t, {"controllers"}).items()) {
      const json& d = at(c, {"default", "test"});
      const json& u = at(c, {"tuned", "test"});
      auto failed = [](const json& s) {
        return s.is_object() ? fmt::format("{}/{}", s.value(key(MetricId::failed), 0), s.value("episodes", 0)) : std::string("-");
      };
      site.html += fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td>", esc(name), cell_text(at(d, {"cost"})),
                               cell_text(at(u, {"cost"})));
      for (const MetricId column : kTuningColumns)
        site.html += "<td>" + cell_text(at(d, {key(column)})) + "</td><td>" + cell_text(at(u, {key(column)})) + "</td>";
      site.html += fmt::format("<td>{}</td><td>{}</td></tr>\n", failed(d), failed(u));
      // The front: test-seed effort against test-seed peak, one point per front candidate.
      std::string points;
      if (c.contains("front") && at(c, {"front"}).is_array())
        for (const auto& p : at(c, {"front"})) {
          const json& e = at(p, {"test", key(MetricId::control_energy)});
          const json& pk = at(p, {"test", key(MetricId::max_abs_theta_rad)});
          if (e.is_number() && pk.is_number())
            points += fmt::format("{}[{},{}]", points.empty() ? "" : ",", num(e.get<double>()), num(pk.get<double>()));
        }
      std::string defaults;
      const json& de = at(d, {key(MetricId::control_energy)});
      const json& dpk = at(d, {key(MetricId::max_abs_theta_rad)});
      if (de.is_number() && dpk.is_number()) defaults = fmt::format("[{},{}]", num(de.get<double>()), num(dpk.get<double>()));
      data += fmt::format("{}\"{}\":{{\"front\":[{}],\"default\":{}}}", first ? "" : ",", name, points,
                          defaults.empty() ? "null" : defaults);
      first = false;
    }
    data += "}}";
    site.html += "</tbody></table></div>\n";
    site.data(id, data);
    if (has_front)
      site.html += fmt::format(
        "<div class=\"charts\"><div class=\"chart wide\"><canvas class=\"ipbench-chart\" id=\"{0}-front\" data-kind=\"front\" "
        "data-source=\"{0}\" aria-label=\"front: peak against effort\"></canvas></div></div>\n"
        "<p class=\"note\">The front on the held-out test seeds: each point is one candidate of the NSGA-II front, "
        "its mean control effort against its mean peak abs(theta); the larger marker is the default setting.</p>\n",
        id);
    const std::vector<fs::path> pngs = pngs_in(dir);
    site.html += figures_html(site, pngs, made);
    if (!has_front) site.html += "</details>\n";
    figure_count += static_cast<int>(pngs.size());
    site.html += "</div>\n";
  }
  site.html += "</section>\n";
}

// ---------------------------------------------------------------------------------------------------------------
// Sweeps.

void sweep_section(Site& site, const std::vector<fs::path>& sweeps, int& figure_count) {
  if (sweeps.empty()) return;
  site.toc.emplace_back("sweeps", "Sweeps");
  site.html += "<section id=\"sweeps\">\n<h2>Sweeps</h2>\n";
  int index = 0;
  for (const auto& dir : sweeps) {
    const json runs = read_json(dir / "runs.json");
    const auto summary = read_csv(dir / "summary.csv");
    if (summary.empty()) throw ConfigError((dir / "summary.csv").string() + ": empty");
    const std::string id = fmt::format("sweep-{}", index++);
    const std::string made = made_by(at(runs, {"provenance"}), "ipbench sweep " + text_of(at(runs, {"sweep_file"}), "?"));
    site.html += fmt::format("<div class=\"sweep\" id=\"{}\">\n<h3>{}</h3>\n", id, esc(site.shown(dir)));
    site.html += "<p class=\"made\">" + made + " " +
                 site.file_links(dir, {"summary.csv", "runs.csv", "runs.json", "resolved_sweep.yaml"}) + "</p>\n";
    std::vector<std::string> keys;
    for (const auto& k : at(runs, {"keys"})) keys.push_back(k.get<std::string>());
    site.html += fmt::format("<p class=\"caption\">{} runs over {}: controllers {}.</p>\n", at(runs, {"runs"}).size(),
                             esc(keys.empty() ? std::string("seeds only") : fmt::format("{}", fmt::join(keys, ", "))),
                             esc(fmt::format("{}", fmt::join(at(runs, {"controllers"}).get<std::vector<std::string>>(), ", "))));
    // The summary as it is: per point and controller, pass rate with its interval, metric means and quantiles.
    const auto& header = summary.front();
    site.html += "<div class=\"table-wrap\"><table class=\"metrics summary\"><thead><tr>";
    for (const auto& h : header) site.html += "<th>" + esc(h) + "</th>";
    site.html += "</tr></thead>\n<tbody>\n";
    for (std::size_t r = 1; r < summary.size(); ++r) {
      site.html += "<tr>";
      for (std::size_t k = 0; k < summary[r].size(); ++k) {
        const std::optional<double> v = parse_number(summary[r][k]);
        site.html += "<td>" + esc(v && summary[r][k].size() > 6 ? fmt::format("{:.4g}", *v) : summary[r][k]) + "</td>";
      }
      site.html += "</tr>\n";
    }
    site.html += "</tbody></table></div>\n";
    // One axis: the plot metric's median (and outer quantiles) against the axis, per controller.
    const std::string metric = text_of(at(runs, {"sweep", "plot", "metric"}), key(MetricId::max_abs_theta_rad));
    const auto col = [&](const std::string& name) -> int {
      const auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? -1 : static_cast<int>(it - header.begin());
    };
    std::vector<int> qcols;
    std::vector<std::string> qnames;
    for (const auto& h : header)
      if (h.rfind(metric + "_q", 0) == 0) {
        qcols.push_back(col(h));
        qnames.push_back(h.substr(metric.size() + 1));
      }
    const int axis = keys.size() == 1 ? col(keys[0]) : -1;
    if (axis >= 0 && !qcols.empty()) {
      std::map<std::string, std::vector<std::string>> series;  // controller -> [x, q...] points
      const int controller = col("controller");
      for (std::size_t r = 1; r < summary.size(); ++r) {
        const auto& row = summary[r];
        if (row.empty() || row[0] == "all" || controller < 0 || static_cast<std::size_t>(controller) >= row.size()) continue;
        const std::optional<double> x = parse_number(row[static_cast<std::size_t>(axis)]);
        if (!x) continue;
        std::string p = "[" + num(*x);
        for (int q : qcols) {
          const std::optional<double> v = static_cast<std::size_t>(q) < row.size() ? parse_number(row[static_cast<std::size_t>(q)])
                                                                                   : std::nullopt;
          p += "," + (v ? num(*v) : std::string("null"));
        }
        series[row[static_cast<std::size_t>(controller)]].push_back(p + "]");
      }
      std::string data = fmt::format("{{\"axis\":{},\"metric\":{},\"quantiles\":{},\"controllers\":{{", json(keys[0]).dump(),
                                     json(metric).dump(), json(qnames).dump());
      bool first = true;
      for (const auto& [c, pts] : series) {
        data += fmt::format("{}{}:[{}]", first ? "" : ",", json(c).dump(), fmt::join(pts, ","));
        first = false;
      }
      site.data(id, data + "}}");
      site.html += fmt::format(
          "<div class=\"charts\"><div class=\"chart wide\"><canvas class=\"ipbench-chart\" id=\"{0}-chart\" data-kind=\"sweep\" "
          "data-source=\"{0}\" aria-label=\"{1} against {2}\"></canvas></div></div>\n"
          "<p class=\"note\">{1} over the runs that did not fail: the median (solid) and the outer quantiles "
          "(dashed) against {2}.</p>\n",
          id, esc(metric), esc(keys[0]));
    }
    const std::vector<fs::path> pngs = pngs_in(dir);
    site.html += figures_html(site, pngs, made);
    figure_count += static_cast<int>(pngs.size());
    site.html += "</div>\n";
  }
  site.html += "</section>\n";
}

// ---------------------------------------------------------------------------------------------------------------
// Markdown: the subset the commands write into their .md files (headings, paragraphs, pipe tables, `code`, **bold**).

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string md_inline(const std::string& text) {
  const std::string s = esc(text);
  std::string out;
  bool code = false, strong = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && s.compare(i, 2, "**") == 0) {
      out += strong ? "</strong>" : "<strong>";
      strong = !strong;
      ++i;
    } else {
      out += s[i];
    }
  }
  if (code) out += "</code>";
  if (strong) out += "</strong>";
  return out;
}

// The cells of a pipe-table line: split at '|' outside `code` ("\|" is a '|' in a cell).
std::vector<std::string> md_cells(const std::string& line) {
  std::string t = trim(line);
  if (!t.empty() && t.front() == '|') t.erase(0, 1);
  if (!t.empty() && t.back() == '|' && (t.size() < 2 || t[t.size() - 2] != '\\')) t.pop_back();
  std::vector<std::string> cells;
  std::string cell;
  bool code = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\\' && i + 1 < t.size() && t[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (t[i] == '`') {
      code = !code;
      cell += '`';
    } else if (t[i] == '|' && !code) {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += t[i];
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

bool md_rule(const std::vector<std::string>& cells) {
  for (const auto& c : cells) {
    const std::string t = trim(c);
    if (t.empty() || t.find_first_not_of(":-") != std::string::npos || t.find('-') == std::string::npos) return false;
  }
  return !cells.empty();
}

// The page's HTML of a markdown file: the level-1 heading is left out (the section has its own), "## " becomes h4,
// paragraphs are captions, pipe tables are tables of class `table_class` whose first column is a row heading;
// `cell_class` gives a body cell's class from its text.
std::string md_html(const std::string& md, const std::string& table_class,
                    const std::function<std::string(const std::string&)>& cell_class) {
  std::istringstream in(md);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string h, para;
  auto flush = [&] {
    if (!para.empty()) h += "<p class=\"caption\">" + md_inline(para) + "</p>\n";
    para.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string t = trim(lines[i]);
    if (t.empty()) {
      flush();
    } else if (t.rfind("# ", 0) == 0) {
      flush();
    } else if (t.rfind("## ", 0) == 0 || t.rfind("### ", 0) == 0) {
      flush();
      const bool two = t[2] == ' ';
      h += fmt::format("<h{0}>{1}</h{0}>\n", two ? 4 : 5, md_inline(trim(t.substr(two ? 3 : 4))));
    } else if (t.front() == '|' && i + 1 < lines.size() && md_rule(md_cells(lines[i + 1]))) {
      flush();
      h += "<div class=\"table-wrap\"><table class=\"" + table_class + "\"><thead><tr>";
      for (const auto& c : md_cells(lines[i])) h += "<th>" + md_inline(c) + "</th>";
      h += "</tr></thead>\n<tbody>\n";
      for (i += 2; i < lines.size() && trim(lines[i]).rfind('|', 0) == 0; ++i) {
        const auto cells = md_cells(lines[i]);
        h += "<tr>";
        for (std::size_t k = 0; k < cells.size(); ++k) {
          if (k == 0) {
            h += "<th>" + md_inline(cells[k]) + "</th>";
            continue;
          }
          const std::string cls = cell_class ? cell_class(cells[k]) : std::string();
          h += (cls.empty() ? "<td>" : "<td class=\"" + cls + "\">") + md_inline(cells[k]) + "</td>";
        }
        h += "</tr>\n";
      }
      --i;
      h += "</tbody></table></div>\n";
    } else {
      para += (para.empty() ? "" : " ") + t;
    }
  }
  flush();
  return h;
}

// ---------------------------------------------------------------------------------------------------------------
// Stress: where each controller breaks.

struct StressOut {
  fs::path dir;
  json j;
  std::string scenario, preset;
  bool tuned = false;
};

// The stress folders, read, in the page's order: scenario, preset (the paper's first), the defaults before tuned.
std::vector<StressOut> read_stresses(const std::vector<fs::path>& dirs) {
  std::vector<StressOut> out;
  for (const auto& d : dirs) {
    StressOut s{d, read_json(d / "stress.json"), "", "", false};
    s.scenario = text_of(at(s.j, {"scenario"}), d.parent_path().filename().string());
    s.preset = text_of(at(s.j, {"preset"}), d.filename().string());
    s.tuned = at(s.j, {"tuned"}) == json(true);
    out.push_back(std::move(s));
  }
  std::stable_sort(out.begin(), out.end(), [](const StressOut& a, const StressOut& b) {
    const auto ka = std::make_tuple(a.scenario, preset_key(fs::path(a.preset)), a.tuned);
    const auto kb = std::make_tuple(b.scenario, preset_key(fs::path(b.preset)), b.tuned);
    return ka < kb;
  });
  return out;
}

std::string stress_id(Site& site, const fs::path& dir) { return "stress-" + slug(site.shown(dir)); }

std::string stress_kind(bool tuned) { return tuned ? "tuned controllers" : "defaults"; }

// An effect's label with its unit, as the stress outputs show it.
std::string effect_label(const json& effect) {
  const std::string unit = text_of(at(effect, {"unit"}));
  return text_of(at(effect, {"label"}), text_of(at(effect, {"name"}), "?")) + (unit.empty() ? "" : " [" + unit + "]");
}

std::string figure_html(Site& site, const fs::path& png, const std::string& caption, const std::string& made) {
  return fmt::format("<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1} ({2}). {3}</figcaption></figure>\n",
                     site.file(png), esc(caption), esc(site.shown(png)), made);
}

void stress_section(Site& site, const std::vector<StressOut>& stresses, int& figure_count) {
  if (stresses.empty()) return;
  site.toc.emplace_back("stress", "Stress: where each controller breaks");
  site.html += "<section id=\"stress\">\n<h2>Stress: where each controller breaks</h2>\n"
               "<p>Each <code>ipbench stress</code> output: ladders of plant-side effects (parameter errors, delays, "
               "sensors, actuator, friction, disturbances) walked outward from the nominal scenario, every controller "
               "configured on the nominal plant. A cell is the <strong>breaking point</strong>: the largest level that "
               "passes with every level before it (<code>*</code>: every level passed; <code>none</code>: the nominal "
               "scenario fails). The score is the mean over categories of the share of successful runs, with its "
               "Wilson 95 % interval (docs/stress.md). The defaults and the tuned controllers of a scenario and preset "
               "follow each other.</p>\n";
  // The first defaults and the first tuned study of each scenario and preset show their table and figures; a
  // further study of the same kind (another tuning's blocks) has them one click away, so the page stays short.
  std::set<std::string> shown_kinds;
  for (const StressOut& s : stresses) {
    const json& j = s.j;
    const bool figures_open = shown_kinds.insert(s.scenario + "\n" + s.preset + "\n" + (s.tuned ? "tuned" : "defaults")).second;
    const std::string made = made_by(at(j, {"provenance"}), "ipbench stress " + s.scenario + " --preset " + s.preset);
    site.html += fmt::format(
        "<div class=\"stress {}\" id=\"{}\">\n<h3>{}, preset <code>{}</code>: <span class=\"kind\">{}</span> "
        "<span class=\"folder\">({})</span></h3>\n",
        s.tuned ? "tuned" : "defaults", stress_id(site, s.dir), esc(s.scenario), esc(s.preset), stress_kind(s.tuned),
        esc(site.shown(s.dir)));
    site.html += "<p class=\"made\">" + made + " " +
                 site.file_links(s.dir, {"stress.csv", "stress.json", "breaking_points.csv", "summary.md",
                                         "resolved_stress.yaml", "resolved_scenario.yaml"}) +
                 "</p>\n";
    const json& run = at(j, {"episodes", "run"});
    const json& grid = at(j, {"episodes", "full_grid"});
    if (run.is_number() && grid.is_number()) {
      const double r = run.get<double>(), g = grid.get<double>();
      site.html += fmt::format(
          "<p class=\"episodes\">Episodes: <strong>{:.0f}</strong> run, against <strong>{:.0f}</strong> for the full grid "
          "(every level of every ladder with all {} seeds){}.</p>\n",
          r, g, cell_text(at(j, {"seeds", "count"})),
          g > 0 ? fmt::format(": {:.0f} %{}", 100.0 * r / g,
                              at(j, {"adaptive"}) == json(true) ? ", the adaptive ladders stopping each level once its verdict was decided"
                                                                : "")
                : std::string());
    }
    if (!figures_open) site.html += "<details><summary>Show the table and the figures</summary>\n";
    if (fs::is_regular_file(s.dir / "summary.md"))
      site.html += md_html(read_text(s.dir / "summary.md"), "metrics stress-summary", [](const std::string& c) {
        return c == "none" || c.find("none /") != std::string::npos || c.find("/ none") != std::string::npos ? std::string("bad")
                                                                                                          : std::string();
      });
    // The scores, then one figure per effect in the study's order, each captioned with the effect's label.
    std::string figs;
    // Small tiles with one-line captions: six studies of twenty figures must stay a page a reader can scroll.
    // The caption keeps what made the figure (every figure of the report does), cut to one line by the styles.
    auto tile = [&](const fs::path& png, const std::string& caption) {
      return fmt::format("<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1}. {2}</figcaption></figure>\n",
                         site.file(png), esc(caption), made);
    };
    if (fs::is_regular_file(s.dir / "scores.png")) {
      figs += tile(s.dir / "scores.png", "Stress scores with their Wilson 95 % intervals");
      ++figure_count;
    }
    for (const auto& e : at(j, {"effects"})) {
      const fs::path png = s.dir / ("stress_" + text_of(at(e, {"name"}), "?") + ".png");
      if (!fs::is_regular_file(png)) continue;
      figs += tile(png, effect_label(e) + ": success share per level");
      ++figure_count;
    }
    if (!figs.empty()) site.html += "<div class=\"figures stress-figures\">\n" + figs + "</div>\n";
    if (!figures_open) site.html += "</details>\n";
    site.html += "</div>\n";
  }
  site.html += "</section>\n";
}

// ---------------------------------------------------------------------------------------------------------------
// At a glance: who leads which row, per preset, from the outputs' JSON.

// One controller's place in a row: sorted by (tier, order), smaller first; [lo, hi] is where its order can lie
// (an interval, in the same direction), when the output gives one.
struct Standing {
  std::string controller;
  int tier = 0;
  double order = 0;
  std::string value, unit, extra;  ///< shown as "VALUE UNIT EXTRA"; a unit every cell of a row shares goes to its label
  std::optional<std::pair<double, double>> range;
  bool half_open = false;  ///< the range excludes its far end (a ladder's first failing level)
  /// A two-sided error range: each side's breaking point and first failing level (outward distances from nominal).
  std::vector<std::pair<double, double>> sides;
  std::vector<bool> censored;
};

struct Cell {
  std::vector<Standing> ranked;
  std::vector<std::string> unranked;  ///< controllers without a value (failed nominal run, never settled, ...)
  std::string href;
};

struct GlanceRow {
  std::string label, definition;
  std::map<std::string, Cell> cells;  ///< by preset
};

struct GlanceGroup {
  std::string title;
  std::vector<GlanceRow> rows;
  GlanceRow& row(const std::string& label, const std::string& definition) {
    for (auto& r : rows)
      if (r.label == label) return r;
    rows.push_back({label, definition, {}});
    return rows.back();
  }
};

Standing standing(std::string controller, int tier, double order, std::string value, std::string unit = "",
                  std::string extra = "") {
  Standing s;
  s.controller = std::move(controller);
  s.tier = tier;
  s.order = order;
  s.value = std::move(value);
  s.unit = std::move(unit);
  s.extra = std::move(extra);
  return s;
}

void rank(Cell& c) {
  std::stable_sort(c.ranked.begin(), c.ranked.end(), [](const Standing& a, const Standing& b) {
    return std::make_pair(a.tier, a.order) < std::make_pair(b.tier, b.order);
  });
}

// Whether the leader is clearly ahead of the runner-up: not equal, and their ranges (where given) apart.
bool clear_lead(const Standing& l, const Standing& r) {
  if (l.tier == r.tier && l.order == r.order) return false;
  if (l.sides.size() == 2 && r.sides.size() == 2) {
    // Ranges: the leader's passing range at least as wide as the runner-up's could be. A side where both passed the
    // whole ladder counts as equal for both (their limits lie beyond the same last level).
    double narrow = 0, wide = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      narrow += l.sides[k].first;
      wide += l.censored[k] && r.censored[k] ? r.sides[k].first : r.sides[k].second;
    }
    return narrow >= wide;
  }
  if (l.range && r.range) return l.half_open || r.half_open ? l.range->second <= r.range->first : l.range->second < r.range->first;
  return true;
}

std::string cell_html(const Cell& c, bool show_unit) {
  if (c.ranked.empty()) return "<td class=\"glance-cell\">-</td>";
  const auto text = [&](const Standing& s, bool unit) {
    return s.value + (unit && !s.unit.empty() ? " " + s.unit : "") + s.extra;
  };
  std::string title;
  for (std::size_t i = 0; i < c.ranked.size(); ++i)
    title += fmt::format("{}{}. {} {}", i ? "; " : "", i + 1, c.ranked[i].controller, text(c.ranked[i], true));
  if (!c.unranked.empty()) title += fmt::format("; not ranked: {}", fmt::join(c.unranked, ", "));
  const Standing& l = c.ranked.front();
  const bool two = c.ranked.size() >= 2;
  const bool clear = two && clear_lead(l, c.ranked[1]);
  std::string h = fmt::format("<td class=\"glance-cell{}\" title=\"{}\" data-leader=\"{}\" data-runner-up=\"{}\" data-clear=\"{}\">",
                              two && !clear ? " tie" : "", esc(title), esc(l.controller), two ? esc(c.ranked[1].controller) : "",
                              clear ? "yes" : "no");
  const std::string lead = fmt::format("<span class=\"leader\">{}</span> ({})", esc(l.controller), esc(text(l, show_unit)));
  h += c.href.empty() ? lead : fmt::format("<a href=\"{}\">{}</a>", c.href, lead);
  if (two) h += fmt::format(" &mdash; <span class=\"runner-up\">{}</span> ({})", esc(c.ranked[1].controller),
                    esc(text(c.ranked[1], show_unit)));
  if (two && !clear) h += " <span class=\"no-clear\">no clear leader</span>";
  return h + "</td>";
}

std::string g4(double v) { return fmt::format("{:.4g}", v); }
std::string g3(double v) { return fmt::format("{:.3g}", v); }

// Table 4: peak abs(theta), settling time and control effort of the base scenario, the set's own order ("better")
// and the same exclusions as its stars (a failed nominal run is not ranked).
void glance_table4(std::vector<GlanceGroup>& groups, const Found& found) {
  for (const std::string set : {"table4", "table4_tuned"}) {
    const auto it = found.table_sets.find(set);
    if (it == found.table_sets.end()) continue;
    GlanceGroup g{table_set_title(set), {}};
    for (const auto& dir : it->second) {
      const json t = read_json(dir / "table4.json");
      const std::string preset = text_of(at(t, {"preset"}), dir.filename().string());
      std::vector<std::string> controllers;
      for (const auto& c : at(t, {"controllers"}))
        if (c.is_string()) controllers.push_back(c.get<std::string>());
      std::map<std::string, const json*> rows;
      for (const auto& row : at(t, {"rows"})) rows[text_of(at(row, {"metric"}))] = &row;
      auto ours = [&](const std::string& metric, const std::string& c) -> std::optional<double> {
        const auto r = rows.find(metric);
        if (r == rows.end()) return std::nullopt;
        const json& v = at(*r->second, {"values", c.c_str(), "ours"});
        return v.is_number() && !v.is_boolean() ? std::optional<double>(v.get<double>()) : std::nullopt;
      };
      std::set<std::string> failed;
      for (const auto& c : controllers)
        if (rows.count(key(MetricId::failed)) && at(*rows[key(MetricId::failed)], {"values", c.c_str(), "ours"}) == json(true))
          failed.insert(c);
      struct Headline {
        std::string label, definition, unit, better;
        std::function<std::optional<double>(const std::string&)> value;
      };
      std::vector<Headline> lines;
      const auto unit_of = [&](const std::string& metric) {
        return rows.count(metric) ? text_of(at(*rows[metric], {"unit"})) : std::string();
      };
      if (rows.count(key(MetricId::max_abs_theta_rad)))
        lines.push_back({"peak abs(theta)", "base scenario: the " + std::string(key(MetricId::max_abs_theta_rad)) + " row",
                         unit_of(key(MetricId::max_abs_theta_rad)), "lower",
                         [&](const std::string& c) { return ours(key(MetricId::max_abs_theta_rad), c); }});
      else if (rows.count("overshoot_peak_rad") && rows.count("undershoot_peak_rad"))
        lines.push_back({"peak abs(theta)", "base scenario: the larger of the overshoot and undershoot peak rows",
                         unit_of("overshoot_peak_rad"), "lower", [&](const std::string& c) -> std::optional<double> {
                           const auto o = ours("overshoot_peak_rad", c), u = ours("undershoot_peak_rad", c);
                           if (!o && !u) return std::nullopt;
                           return std::max(o.value_or(0.0), u.value_or(0.0));
                         }});
      for (const MetricId id : {MetricId::settling_time_s, MetricId::control_energy}) {
        const std::string m = key(id);
        if (!rows.count(m)) continue;
        lines.push_back({text_of(at(*rows[m], {"label"}), m), "base scenario: the " + m + " row", unit_of(m),
                         text_of(at(*rows[m], {"better"}), "lower"), [&, m](const std::string& c) { return ours(m, c); }});
      }
      for (const auto& line : lines) {
        if (line.better != "lower" && line.better != "higher") continue;
        const double sign = line.better == "lower" ? 1.0 : -1.0;
        Cell cell;
        cell.href = fmt::format("#table-{}-{}", slug(set), slug(preset));
        for (const auto& c : controllers) {
          const std::optional<double> v = failed.count(c) ? std::nullopt : line.value(c);
          if (!v) {
            cell.unranked.push_back(c);
            continue;
          }
          cell.ranked.push_back(standing(c, 0, sign * *v, g4(*v), line.unit));
        }
        rank(cell);
        g.row(line.label, line.definition + " (one run per controller: no interval)").cells[preset] = std::move(cell);
      }
    }
    if (!g.rows.empty()) groups.push_back(std::move(g));
  }
}

// The tuned fronts: at each effort level, the picks of front.md, smallest peak and shortest settling time within
// that effort (chosen on the validation seeds; test-seed means; the effort is that candidate's test-seed effort). Settling is ranked by how
// many test episodes did not settle first, then by the time.
void glance_tuned(std::vector<GlanceGroup>& groups, const std::vector<fs::path>& tunings) {
  std::map<std::string, GlanceGroup> by_scenario;
  std::vector<std::string> order;
  for (std::size_t index = 0; index < tunings.size(); ++index) {
    const json t = read_json(tunings[index] / "tuning.json");
    const std::string scenario = text_of(at(t, {"scenario"}), "?");
    const std::string preset = text_of(at(t, {"preset"}), tunings[index].filename().string());
    if (!by_scenario.count(scenario)) {
      by_scenario[scenario] = {fmt::format("Tuned fronts, {} (ipbench tune, test-seed means)", scenario), {}};
      order.push_back(scenario);
    }
    GlanceGroup& g = by_scenario[scenario];
    std::map<double, std::pair<Cell, Cell>> levels;  // effort level -> (peak, settling)
    for (const auto& [name, c] : at(t, {"controllers"}).items())
      for (const auto& l : at(c, {"front_levels"})) {
        const json& level = at(l, {"level"});
        if (!level.is_number()) continue;
        auto& [peak, settling] = levels[level.get<double>()];
        const json& bp = at(l, {"best_peak", "test"});
        const json& pk = at(bp, {key(MetricId::max_abs_theta_rad)});
        const json& pe = at(bp, {key(MetricId::control_energy)});
        if (pk.is_number())
          peak.ranked.push_back(standing(name, 0, pk.get<double>(), g4(pk.get<double>()), "rad",
                                         " at " + (pe.is_number() ? g3(pe.get<double>()) : std::string("?"))));
        else
          peak.unranked.push_back(name);
        const json& bs = at(l, {"best_settling", "test"});
        const json& st = at(bs, {key(MetricId::settling_time_s)});
        const json& se = at(bs, {key(MetricId::control_energy)});
        const json& settled = at(bs, {"settled"});
        const json& episodes = at(bs, {"episodes"});
        if (st.is_number()) {
          const int missing = settled.is_number() && episodes.is_number() ? episodes.get<int>() - settled.get<int>() : 0;
          settling.ranked.push_back(standing(
              name, missing, st.get<double>(), g4(st.get<double>()), "s",
              fmt::format(" at {}{}", se.is_number() ? g3(se.get<double>()) : "?",
                          missing > 0 ? fmt::format(", {} of {} settled", settled.get<int>(), episodes.get<int>()) : "")));
        } else {
          settling.unranked.push_back(name);
        }
      }
    for (auto& [level, cells] : levels) {
      for (Cell* cell : {&cells.first, &cells.second}) {
        cell->href = fmt::format("#tuning-{}", index);
        rank(*cell);
      }
      const std::string def = "the best of any front candidate whose effort (control energy, integral of u^2) is within "
                              "that level, 'at' its effort (chosen on the validation seeds, reported on the test seeds, as in "
                              "front.md, where the spread over the test seeds stands beside each); means over the test "
                              "seeds, no interval";
      auto& peak = g.row(fmt::format("best peak abs(theta), effort <= {:g}", level), def).cells;
      if (!peak.count(preset)) peak[preset] = std::move(cells.first);
      auto& settling = g.row(fmt::format("best settling time, effort <= {:g}", level), def).cells;
      if (!settling.count(preset)) settling[preset] = std::move(cells.second);
    }
  }
  for (const auto& s : order)
    if (!by_scenario[s].rows.empty()) groups.push_back(std::move(by_scenario[s]));
}

// The effect of a stress study that sets `key` (its name may differ between specs; its key does not).
const json* effect_setting(const json& j, const std::string& scenario_key) {
  for (const auto& e : at(j, {"effects"}))
    for (const auto& k : at(e, {"keys"}))
      if (k == json(scenario_key)) return &e;
  return nullptr;
}

// A side's breaking point: the level, and the first failing level above it (+-inf when every level passed).
struct Break {
  double level = 0, first_failing = 0;
  bool censored = false;
};

std::optional<Break> break_of(const json& side, double outward) {
  if (at(side, {"nominal_passed"}) != json(true)) return std::nullopt;
  const json& level = at(side, {"level"});
  if (!level.is_number()) return std::nullopt;
  Break b;
  b.level = level.get<double>();
  b.censored = at(side, {"every_level_passed"}) == json(true);
  const std::optional<double> f = parse_number(text_of(at(side, {"first_failing_level"})));
  b.first_failing = b.censored ? outward * INFINITY : f ? *f : b.level;
  return b;
}

std::string level_text(const Break& b) { return g4(b.level) + (b.censored ? "*" : ""); }

void glance_stress(std::vector<GlanceGroup>& groups, Site& site, const std::vector<StressOut>& stresses) {
  std::map<std::pair<std::string, bool>, GlanceGroup> by;
  std::vector<std::pair<std::string, bool>> order;
  for (const StressOut& s : stresses) {
    const auto k = std::make_pair(s.scenario, s.tuned);
    if (!by.count(k)) {
      by[k] = {fmt::format("Stress, {}, {} (ipbench stress)", s.scenario, stress_kind(s.tuned)), {}};
      order.push_back(k);
    }
    GlanceGroup& g = by[k];
    const json& j = s.j;
    std::vector<std::string> controllers;
    for (const auto& c : at(j, {"controllers"}))
      if (c.is_string()) controllers.push_back(c.get<std::string>());
    const std::string href = "#" + stress_id(site, s.dir);
    // The score, with its Wilson 95 % interval.
    Cell score;
    score.href = href;
    for (const auto& c : controllers) {
      const json& sc = at(j, {"scores", c.c_str(), "score"});
      const json& iv = at(j, {"scores", c.c_str(), "score_wilson95"});
      if (!sc.is_number()) {
        score.unranked.push_back(c);
        continue;
      }
      Standing st = standing(c, 0, -sc.get<double>(), fmt::format("{:.3f}", sc.get<double>()));
      if (iv.is_array() && iv.size() == 2 && iv[0].is_number() && iv[1].is_number()) {
        st.range = std::make_pair(-iv[1].get<double>(), -iv[0].get<double>());
        st.extra = fmt::format(" [{:.3f}, {:.3f}]", iv[0].get<double>(), iv[1].get<double>());
      }
      score.ranked.push_back(st);
    }
    rank(score);
    if (!score.ranked.empty())
      g.row("stress score [95 % interval]", "the mean over categories of the share of successful runs, with its Wilson 95 % "
                                           "interval; no clear leader when the intervals overlap")
          .cells[s.preset] = std::move(score);
    // The largest input delay that passes: the true limit lies in [breaking point, first failing level).
    if (const json* e = effect_setting(j, "control.input_delay_s")) {
      const std::string name = text_of(at(*e, {"name"}));
      const std::string unit = text_of(at(*e, {"unit"}));
      Cell cell;
      cell.href = href;
      for (const auto& c : controllers) {
        const std::optional<Break> b = break_of(at(j, {"breaking_points", c.c_str(), name.c_str(), "up"}), 1.0);
        if (!b) {
          cell.unranked.push_back(c);
          continue;
        }
        Standing st = standing(c, 0, -b->level, level_text(*b), unit);
        st.range = std::make_pair(-b->first_failing, -b->level);
        st.half_open = true;
        cell.ranked.push_back(std::move(st));
      }
      rank(cell);
      if (!cell.ranked.empty() || !cell.unranked.empty())
        g.row("largest " + text_of(at(*e, {"label"}), name) + " passed",
              "the breaking point of the ladder (*: every level passed); no clear leader when the leader's breaking point "
              "is below the runner-up's first failing level")
            .cells[s.preset] = std::move(cell);
    }
    // The widest error range of a mass that passes, low side to high side.
    for (const char* mass : {"plant.pole_mass_kg", "plant.cart_mass_kg"}) {
      const json* e = effect_setting(j, mass);
      if (!e) continue;
      const std::string name = text_of(at(*e, {"name"}));
      const std::string unit = text_of(at(*e, {"unit"}));
      Cell cell;
      cell.href = href;
      for (const auto& c : controllers) {
        const json& sides = at(j, {"breaking_points", c.c_str(), name.c_str()});
        const std::optional<Break> lo = break_of(at(sides, {"low"}), -1.0), hi = break_of(at(sides, {"high"}), 1.0);
        if (!lo || !hi) {
          cell.unranked.push_back(c);
          continue;
        }
        const double narrow = hi->level - lo->level, wide = hi->first_failing - lo->first_failing;
        Standing st = standing(c, 0, -narrow, level_text(*lo) + " to " + level_text(*hi), unit);
        st.range = std::make_pair(-wide, -narrow);
        st.half_open = true;
        st.sides = {{-lo->level, -lo->first_failing}, {hi->level, hi->first_failing}};
        st.censored = {lo->censored, hi->censored};
        cell.ranked.push_back(std::move(st));
      }
      rank(cell);
      if (!cell.ranked.empty() || !cell.unranked.empty())
        g.row("widest " + text_of(at(*e, {"label"}), name) + " range passed",
              "from the low side's breaking point to the high side's (*: every level passed); no clear leader when the "
              "leader's range is not wider than the runner-up's could be (up to its first failing levels)")
            .cells[s.preset] = std::move(cell);
    }
  }
  for (const auto& k : order)
    if (!by[k].rows.empty()) groups.push_back(std::move(by[k]));
}

// The section the page opens with: one table, a row per headline, a column per preset.
std::string glance_html(const std::vector<GlanceGroup>& groups) {
  std::vector<std::string> presets;
  for (const auto& g : groups)
    for (const auto& r : g.rows)
      for (const auto& [p, c] : r.cells)
        if (std::find(presets.begin(), presets.end(), p) == presets.end()) presets.push_back(p);
  if (presets.empty()) return "";
  std::sort(presets.begin(), presets.end(),
            [](const std::string& a, const std::string& b) { return preset_key(fs::path(a)) < preset_key(fs::path(b)); });
  std::string h = "<section id=\"glance\">\n<h2>At a glance: who leads</h2>\n"
                  "<p class=\"note\">Each cell: <span class=\"leader\">leader</span> (value) &mdash; runner-up (value). "
                  "Click a leader for its table; hover over a cell for the whole ranking, over a row for its definition.</p>\n"
                  "<div class=\"table-wrap\"><table class=\"glance\">\n<thead><tr><th>row</th>";
  for (const auto& p : presets) h += fmt::format("<th>preset <code>{}</code></th>", esc(p));
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& g : groups) {
    h += fmt::format("<tr class=\"group\"><th colspan=\"{}\">{}</th></tr>\n", presets.size() + 1, esc(g.title));
    for (const auto& r : g.rows) {
      // A unit every value of the row has is said once, in the row's heading.
      std::set<std::string> units;
      for (const auto& [p, c] : r.cells)
        for (const auto& s : c.ranked) units.insert(s.unit);
      const bool shared = units.size() == 1 && !units.begin()->empty();
      h += fmt::format("<tr><th class=\"row\" title=\"{}\">{}{}</th>", esc(r.definition), esc(r.label),
                       shared ? " [" + esc(*units.begin()) + "]" : "");
      for (const auto& p : presets) {
        const auto it = r.cells.find(p);
        h += it == r.cells.end() ? "<td class=\"glance-cell\">-</td>" : cell_html(it->second, !shared);
      }
      h += "</tr>\n";
    }
  }
  return h + "</tbody></table></div>\n"
             "<p class=\"note\">Computed by this page from the JSON the commands wrote (table4.json, tuning.json, "
             "stress.json). <span class=\"no-clear\">no clear leader</span>: the two are equal, or their intervals "
             "overlap: for stress scores their Wilson 95 % intervals; for a breaking point the range between the last "
             "passing and the first failing level of the ladder. Table 4 (one run each) and the fronts (test-seed means) "
             "give no interval. <code>*</code>: every level of the ladder passed. A controller whose run failed, or that "
             "has no value, is not ranked.</p>\n</section>\n";
}

}  // namespace

ReportSummary write_report(const ReportOptions& o, std::ostream& log) {
  const fs::path results = o.results_dir.empty() ? fs::path("results") : fs::path(o.results_dir);
  std::error_code ec;
  if (!fs::is_directory(results, ec))
    throw ConfigError(results.string() + ": no such folder (RESULTS_DIR: where ipbench run, table4, tune, sweep and "
                      "render wrote their outputs)");
  const fs::path out = o.out_dir.empty() ? results / "report" : fs::path(o.out_dir);
  if (!fs::is_regular_file(o.chart_js, ec))
    throw ConfigError(o.chart_js + ": Chart.js not found: install Debian's libjs-chart.js (scripts/setup.sh does)");
  const Found found = scan(results, out);
  if (found.table_sets.empty() && found.runs.empty() && found.tunings.empty() && found.sweeps.empty() && found.videos.empty() &&
      found.stresses.empty())
    throw ConfigError(results.string() + ": holds no ipbench output (table4.json, metrics.json, tuning.json, runs.json, "
                      "stress.json or a rendered .mp4 with its .json)");
  // Checked, locked and staged before anything is read into it; a folder that is not a report is never replaced.
  outputs::OutputFolder folder(out.string(), "index.html");
  Site site(results, out);
  ReportSummary sum;
  sum.tables = table_sections(site, found, sum.figures);
  {
    // The videos right after the defaults' table (or first, without tables), in the contents too.
    Site videos(results, out);
    sum.videos = video_section(videos, found.videos);
    const auto marker = site.html.find(kAfterMainTable);
    if (marker == std::string::npos) {
      site.html.insert(0, videos.html);
      site.toc.insert(site.toc.begin(), videos.toc.begin(), videos.toc.end());
    } else {
      site.html.replace(marker, std::string(kAfterMainTable).size(), videos.html);
      site.toc.insert(site.toc.begin() + 1, videos.toc.begin(), videos.toc.end());
    }
    for (const auto& [rel, source] : videos.copies()) site.file(source);
  }
  run_section(site, found.runs);
  sum.runs = static_cast<int>(found.runs.size());
  tuning_section(site, found.tunings, sum.figures);
  sum.tunings = static_cast<int>(found.tunings.size());
  const std::vector<StressOut> stresses = read_stresses(found.stresses);
  stress_section(site, stresses, sum.figures);
  sum.stresses = static_cast<int>(stresses.size());
  sweep_section(site, found.sweeps, sum.figures);
  sum.sweeps = static_cast<int>(found.sweeps.size());
  {
    // The page opens with who leads which row, computed from the same outputs as the sections below.
    std::vector<GlanceGroup> groups;
    glance_table4(groups, found);
    glance_tuned(groups, found.tunings);
    glance_stress(groups, site, stresses);
    const std::string glance = glance_html(groups);
    if (!glance.empty()) {
      site.html.insert(0, glance);
      site.toc.insert(site.toc.begin(), {"glance", "At a glance"});
    }
  }

  const json me = outputs::provenance_json();
  // Without --out, as every output's command: where a site is written does not change what it says.
  const std::string command = outputs::shell_line({"ipbench", "report", results.generic_string()});
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>ipbench report</title>\n"
      // No favicon request: file:// pages would log a failed load for /favicon.ico.
      "<link rel=\"icon\" href=\"data:,\">\n<link rel=\"stylesheet\" href=\"assets/report.css\">\n"
      // Tests wait for this to become true: report.js sets it once every chart is drawn.
      "<script>window.ipbenchReady = false;</script>\n</head>\n<body>\n"
      "<header>\n<h1>ipbench report</h1>\n<p class=\"lead\">One MuJoCo cart-pole plant, every controller with the same "
      "disturbances, sensor-noise samples, seeds and metric code. The paper's values are printed beside ours; where "
      "they differ, docs/table4.md says why.</p>\n<p class=\"made\">This page: " +
      made_by(me, command) + " Each table and figure below names the command and revision that made it.</p>\n<nav><ul>\n";
  for (const auto& [id, title] : site.toc) html += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", id, esc(title));
  html += "</ul></nav>\n</header>\n<main>\n" + site.html + "</main>\n<footer>\n<p>Plots drawn with Chart.js " +
          std::string("(<a href=\"assets/chart.js/LICENSE.txt\">licence</a>, from Debian's libjs-chart.js). ") +
          "The page needs no network and no server.</p>\n</footer>\n"
          "<script src=\"assets/chart.js/chart.min.js\"></script>\n";
  for (const auto& [name, js] : site.data_scripts())
    html += fmt::format("<script src=\"data/{}.js\"></script>\n", name);
  html += "<script src=\"assets/report.js\"></script>\n</body>\n</html>\n";

  folder.write("index.html", html);
  folder.write("assets/report.css", report_css);
  folder.write("assets/report.js", report_js);
  folder.write("assets/chart.js/chart.min.js", read_text(o.chart_js));
  const std::string licence = fs::is_regular_file(o.chart_js_licence, ec)
                                  ? read_text(o.chart_js_licence)
                                  : std::string("Chart.js is released under the MIT licence (Expat).\n");
  folder.write("assets/chart.js/LICENSE.txt", licence);
  for (const auto& [name, js] : site.data_scripts())
    folder.write("data/" + name + ".js", "window.ipbenchData = window.ipbenchData || {};\nwindow.ipbenchData[" +
                                             json(name).dump() + "] = " + js + ";\n");
  for (const auto& [rel, source] : site.copies()) folder.write(rel, read_text(source));
  folder.commit();
  sum.index = (out / "index.html").string();
  log << fmt::format("report: {} tables, {} figures, {} runs, {} videos, {} tunings, {} sweeps, {} stresses -> {}\n", sum.tables,
                     sum.figures, sum.runs, sum.videos, sum.tunings, sum.sweeps, sum.stresses, sum.index);
  return sum;
}

}  // namespace ipbench::site
