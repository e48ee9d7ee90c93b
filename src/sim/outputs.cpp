#include "sim/outputs.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "api/config.hpp"

namespace ipbench::sim {
namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const fs::path tmp = target.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) {
      fs::remove(tmp);
      throw std::runtime_error(tmp.string() + ": write failed");
    }
  }
  fs::rename(tmp, target);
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

std::string trace_csv(const RunResult& r, std::size_t every) {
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

nlohmann::json metrics_json(const RunResult& r) {
  const Metrics& m = r.metrics;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"settling_time_s", num(m.settling_time_s)},
          {"settled", m.settled},
          {"settling_band_rad", m.settling_band_rad},
          {"overshoot_rad", m.overshoot_rad},
          {"undershoot_rad", m.undershoot_rad},
          {"steady_state_error_rad", m.steady_state_error_rad},
          {"steady_state_error_x_m", m.steady_state_error_x_m},
          {"max_abs_theta_rad", m.max_abs_theta_rad},
          {"max_abs_x_m", m.max_abs_x_m},
          {"max_abs_u_N", m.max_abs_u_N},
          {"control_energy_N2s", m.control_energy_N2s},
          {"total_variation_u_N", m.total_variation_u_N},
          {"failed", r.failure != FailureReason::none},
          {"failure_reason", failure_reason_name(r.failure)},
          {"failure_time_s", r.failure != FailureReason::none ? nlohmann::json(r.failure_time_s) : nlohmann::json(nullptr)}};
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
      "dpkg-query -W -f='${Package} ${Version}\\n' libmujoco2.2.2 libslicot0 libyaml-cpp0.7 liblapack3 2>/dev/null");
  std::istringstream lines(listing);
  std::string name, version;
  while (lines >> name >> version) out[name] = version;
  return out;
}

}  // namespace

nlohmann::json provenance_json() {
  const std::string src = IPBENCH_SOURCE_DIR;
  const std::string git = "git -C '" + src + "' ";
  // The revision of the code, not of the results: results/ and README.md (whose tables the main job copies in)
  // are excluded, so committing what a run wrote does not change what the next run records.
  const std::string code = " -- . ':(exclude)results' ':(exclude)README.md'";
  std::string rev = run_capture(git + "log -1 --format=%H" + code + " 2>/dev/null");
  const std::string dirty = run_capture(git + "status --porcelain --untracked-files=no" + code + " 2>/dev/null");
  if (rev.empty()) rev = "unknown";
  const std::string date = run_capture(git + "log -1 --format=%cI" + code + " 2>/dev/null");
  return {{"ipbench_version", IPBENCH_VERSION_STRING},
          {"git_revision", rev},
          {"git_tree_dirty", !dirty.empty()},
          {"date", date.empty() ? nlohmann::json(nullptr) : nlohmann::json(date)},
          {"mujoco_version", fmt::format("{}.{}.{}", mj_version() / 100, (mj_version() / 10) % 10, mj_version() % 10)},
          {"eigen_version", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"compiler", fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__)},
          {"debian_packages", debian_versions()},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                        NLOHMANN_JSON_VERSION_PATCH)}};
}

}  // namespace ipbench::sim
