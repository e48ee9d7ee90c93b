#include "outputs/writers.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "api/config.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/metric_json.hpp"
#include "control/hinf.hpp"
#include "control/lti.hpp"

namespace ipbench::outputs {
namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw io_error(path, "cannot create the folder " + target.parent_path().string(), ec.value());
  }
  const fs::path tmp = target.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());
  write_whole_file(tmp.string(), content, path);  // names `path`, not the temporary name, and removes it on failure
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw io_error(path, "cannot move into place", e);
  }
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json complex_json(const Eigen::VectorXcd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back({v(i).real(), v(i).imag()});
  return out;
}

nlohmann::json yaml_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& item : node) a.push_back(yaml_json(item));
      return a;
    }
    case YAML::NodeType::Map: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& kv : node) o[kv.first.as<std::string>()] = yaml_json(kv.second);
      return o;
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (s == "true") return true;
      if (s == "false") return false;
      if (!s.empty() && s.find_first_not_of("+-0123456789") == std::string::npos) {
        try {
          size_t used = 0;
          const long long v = std::stoll(s, &used);
          if (used == s.size()) return v;
        } catch (const std::exception&) {
        }
      }
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      // JSON has no infinities: non-finite numbers stay YAML's text (.inf, -.inf, .nan).
      if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(v)) return v;
      return s;
    }
    default:
      return nullptr;
  }
}

std::string trace_csv(const sim::RunResult& r, std::size_t every) {
  if (every == 0) every = 1;
  const std::size_t cols = r.columns.size();
  std::string out;
  out.reserve((r.rows / every + 2) * cols * 14);
  for (std::size_t c = 0; c < cols; ++c) out += (c ? "," : "") + r.columns[c];
  out += '\n';
  for (std::size_t k = 0; k < r.rows; k += every) {
    for (std::size_t c = 0; c < cols; ++c) {
      if (c) out += ',';
      out += fmt::format("{:.9g}", r.data[k * cols + c]);
    }
    out += '\n';
  }
  return out;
}

nlohmann::json metrics_json(const sim::RunResult& r) {
  // A run whose worker died before it returned has no trace: no metric number stands for it, not even 0.
  const bool traced = r.rows > 0;
  nlohmann::json j = nlohmann::json::object();
  for (const sim::MetricDescriptor& d : sim::metric_descriptors()) {
    const sim::MetricValue v = d.value(r);
    j[std::string(d.name)] = !traced && d.from_trace && std::holds_alternative<double>(v) ? nlohmann::json(nullptr)
                                                                                          : metric_json(v);
  }
  return j;
}

std::string run_summary_line(const std::string& name, const sim::RunResult& r, const std::string& input_unit) {
  if (r.failure != sim::FailureReason::none)
    return fmt::format("{}: FAILED{}: {}{}", name,
                       std::isfinite(r.failure_time_s) ? fmt::format(" at t = {:.3f} s", r.failure_time_s) : "",
                       sim::failure_reason_name(r.failure), r.failure_detail.empty() ? "" : " (" + r.failure_detail + ")");
  return fmt::format("{}: max |theta| = {:.4f} rad, settling {}, max |u| = {:.3f} {}", name, r.metrics.max_abs_theta_rad,
                     r.metrics.settled ? fmt::format("{:.3f} s", r.metrics.settling_time_s) : "not settled",
                     r.metrics.max_abs_u, input_unit);
}

std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return std::string(e.c_str()) + "\n";
}

nlohmann::json controller_metrics_json(const sim::RunResult& r, const std::string& type) {
  nlohmann::json m = metrics_json(r);
  m["type"] = type;
  const RunStatistics& stats = r.controller_statistics;
  if (!stats.empty()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, v] : stats) j[name] = v;
    m["controller_statistics"] = j;
  }
  return m;
}

nlohmann::json plant_json(const sim::Scenario& s, const plant::CartPoleModel& model) {
  const double u_max = sim::effective_u_max_N(s, model);
  return {{"upright_hinge_qpos_rad", model.upright_hinge_qpos_rad()},
          {"actuator", s.plant.actuator ? nlohmann::json(*s.plant.actuator) : nlohmann::json(nullptr)},
          {"u_max", std::isfinite(u_max) ? nlohmann::json(u_max) : nlohmann::json(nullptr)},
          {"input_unit", s.input_unit}};
}

nlohmann::json design_json(const engine::Experiment& ex, const engine::ConfiguredController& cc) {
  const DesignReport r = engine::watched_design_report(*cc.controller, ex.scenario());
  const ControllerContext& context = ex.context();
  nlohmann::json j;
  j["controller"] = cc.entry.name;
  j["type"] = cc.entry.type;
  nlohmann::json gains = nlohmann::json::object();
  for (const auto& [name, m] : r.gains) gains[name] = matrix_json(m);
  j["gains"] = gains;
  nlohmann::json scalars = nlohmann::json::object();
  for (const auto& [name, v] : r.scalars) scalars[name] = v;
  j["scalars"] = scalars;
  j["design_model"] = context.design_model;
  j["plant"] = plant_json(ex.scenario(), ex.model());
  j["open_loop_poles"] = complex_json(control::sorted_eigenvalues(context.plant.A));
  if (r.state_space) {
    const control::StateSpace& k = *r.state_space;
    j["state_space"] = {{"A", matrix_json(k.A)}, {"B", matrix_json(k.B)}, {"C", matrix_json(k.C)},
                        {"D", matrix_json(k.D)}};
    j["state_space_input"] = r.reads_true_state ? nlohmann::json(context.state_names)
                                                : nlohmann::json(context.output_names);
    j["state_space_time_base"] = r.time_base.discrete
                                     ? nlohmann::json{{"type", "discrete"}, {"period_s", r.time_base.period_s}}
                                     : nlohmann::json{{"type", "continuous"}};
    const control::StateSpace plant = engine::plant_seen_by(context, r);
    // Closed in the report's time base: z-plane poles (plant under a zero-order hold) for a discrete controller.
    const engine::LoopPoles loop = engine::closed_loop_poles(context, r);
    j["closed_loop_poles"] = complex_json(loop.poles);
    j["closed_loop_poles_plane"] = r.time_base.discrete ? "z" : "s";
    j["closed_loop_stable"] = loop.stable;
    if (r.time_base.discrete) {
      j["closed_loop_poles_continuous_equivalent"] = complex_json(loop.continuous_poles);  // ln(z) / period
      j["hinf_norm_F_to_theta"] = nullptr;  // a continuous-time measure: not defined for a discrete loop here
      j["hinf_norm_F_to_theta_peak_rad_s"] = nullptr;
    } else {
      // H-infinity norm from the cart force F (entering like u) to theta of that loop; null when it is unstable.
      const control::HinfNorm h = control::hinf_norm(control::disturbance_to_state(plant, k, 2));
      j["hinf_norm_F_to_theta"] = h.stable ? nlohmann::json(h.value) : nlohmann::json(nullptr);
      j["hinf_norm_F_to_theta_peak_rad_s"] = h.stable ? nlohmann::json(h.peak_frequency_rad_s) : nlohmann::json(nullptr);
    }
  } else {
    j["state_space"] = nullptr;
    j["closed_loop_poles"] = nullptr;
    j["hinf_norm_F_to_theta"] = nullptr;
    j["hinf_norm_F_to_theta_peak_rad_s"] = nullptr;
  }
  j["warnings"] = r.warnings;
  // Controller-specific sections (kfmpc: parameters, rank_report, quadrature, ...), never replacing the above.
  if (r.details.IsMap())
    for (const auto& kv : r.details) {
      const std::string key = kv.first.as<std::string>();
      if (!j.contains(key)) j[key] = yaml_json(kv.second);
    }
  return j;
}

namespace {
std::string run_capture(const std::string& cmd) {
  std::array<char, 256> buf{};
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return "";
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
// Versions of the runtime libraries as Debian installed them (dpkg-query), e.g. {"libslicot0": "5.0+20101122-4"}.
nlohmann::json debian_versions() {
  nlohmann::json out = nlohmann::json::object();
  const std::string listing = run_capture(
      "dpkg-query -W -f='${Package} ${Version}\\n' libmujoco2.2.2 libslicot0 libyaml-cpp0.7 liblapack3 libpagmo8 2>/dev/null");
  std::istringstream lines(listing);
  std::string name, version;
  while (lines >> name >> version) out[name] = version;
  return out;
}

// The revision of the code, not of the results: results/ and README.md (whose tables the main job copies in)
// are excluded, so committing what a run wrote does not change what the next run records.
struct CodeRevision {
  std::string rev, date;
  bool dirty = false;
};
CodeRevision code_revision() {
  const std::string git = "git -C '" + std::string(IPBENCH_SOURCE_DIR) + "' ";
  const std::string code = " -- . ':(exclude)results' ':(exclude)README.md'";
  CodeRevision r;
  r.rev = run_capture(git + "log -1 --format=%H" + code + " 2>/dev/null");
  r.dirty = !run_capture(git + "status --porcelain --untracked-files=no" + code + " 2>/dev/null").empty();
  if (r.rev.empty()) r.rev = "unknown";
  r.date = run_capture(git + "log -1 --format=%cI" + code + " 2>/dev/null");
  return r;
}

}  // namespace

std::string shell_line(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& w : words) {
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || std::strchr("-_./=:,+@%", ch) != nullptr;
    });
    if (!line.empty()) line += ' ';
    if (plain) {
      line += w;
      continue;
    }
    line += '\'';
    for (char ch : w) line += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    line += '\'';
  }
  return line;
}

std::vector<std::string> override_words(const sim::ScenarioOverrides& o, const std::vector<std::string>& plugins) {
  std::vector<std::string> words;
  for (const auto& p : plugins) words.insert(words.end(), {"--plugin", p});
  if (o.preset) words.insert(words.end(), {"--preset", *o.preset});
  for (const auto& c : o.controllers) words.insert(words.end(), {"--controller", c});
  if (o.tuned) words.insert(words.end(), {"--tuned", o.tuned->dir});
  for (const auto& s : o.set) words.insert(words.end(), {"--set", s});
  return words;
}

std::string version_line() {
  const CodeRevision r = code_revision();
  return fmt::format("ipbench {} (git {}{})", IPBENCH_VERSION_STRING, r.rev, r.dirty ? ", uncommitted changes" : "");
}

nlohmann::json provenance_json() {
  const CodeRevision r = code_revision();
  const std::string& rev = r.rev;
  const std::string& date = r.date;
  return {{"ipbench_version", IPBENCH_VERSION_STRING},
          {"git_revision", rev},
          {"git_tree_dirty", r.dirty},
          {"date", date.empty() ? nlohmann::json(nullptr) : nlohmann::json(date)},
          {"mujoco_version", fmt::format("{}.{}.{}", mj_version() / 100, (mj_version() / 10) % 10, mj_version() % 10)},
          {"eigen_version", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"compiler", fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__)},
          {"debian_packages", debian_versions()},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                        NLOHMANN_JSON_VERSION_PATCH)}};
}

}  // namespace ipbench::outputs
