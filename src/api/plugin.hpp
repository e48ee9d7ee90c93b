#pragma once
// The C++ SDK of a controller plugin: header-only, over the plain-C ABI of api/ipbench_plugin.h.
//
// A plugin author writes a Controller with the same spelling as ipbench's built-ins (configure, reset, compute,
// design_report, run_statistics; ConfigBlock, Range, ControllerContext, StepInput, DesignReport) and exports it with
// IPBENCH_DEFINE_PLUGIN. The plain types (Range, StepInput, StepStatus, TimeBase, ControllerCapabilities,
// saturate_force_N) are the very definitions ipbench uses (api/controller_types.hpp); the rest mirrors
// api/controller.hpp field by field, over Eigen and std::string instead of ipbench's internal types. Everything here lives in the plugin: what crosses into ipbench is only the C table, PODs
// and strings, and every exception is caught at that boundary. So the plugin may be built with any compiler,
// standard library mode (e.g. -D_GLIBCXX_DEBUG), optimization or sanitizer setting. The inline namespace keeps these
// types' mangled names apart from ipbench's own ipbench::Controller & co. in the same process.
#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "api/controller_types.hpp"
#include "api/ipbench_plugin.h"

namespace ipbench {
inline namespace plugin_sdk_v2 {

/// Bad input; what() is one line. Thrown by ConfigBlock with ipbench's "FILE:LINE: KEY: expected ..." message,
/// or by the plugin itself; ipbench exits with code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The C form of a Range, handed to the host.
inline ipbench_range to_c(const Range& r) {
  return {r.min, r.max, r.min_exclusive ? 1 : 0, r.allow_infinite ? 1 : 0};
}

/// The controller's YAML block, read through ipbench's own validation: the same defaults, checks and
/// "FILE:LINE: controllers.NAME.KEY: ..." messages as the built-ins, and every value read is echoed into the run's
/// resolved_scenario.yaml. A failed read throws ConfigError with the host's message. Valid during configure() only.
class ConfigBlock {
 public:
  ConfigBlock(const ipbench_host_config* host, ipbench_config_block* block) : host_(host), block_(block) {}

  /// Present in the user's YAML or the defaults.
  bool has(const std::string& key) const { return flag(host_->has, key); }
  /// Present in the user's YAML (or set with --set).
  bool user_has(const std::string& key) const { return flag(host_->user_has, key); }
  double get_double(const std::string& key, const Range& range = {}) { return read_double(key, nullptr, range); }
  double get_double(const std::string& key, double fallback, const Range& range = {}) {
    return read_double(key, &fallback, range);
  }
  int get_int(const std::string& key, const Range& range = {}) { return read_int(key, nullptr, range); }
  int get_int(const std::string& key, int fallback, const Range& range = {}) {
    const std::int32_t f = fallback;
    return read_int(key, &f, range);
  }
  bool get_bool(const std::string& key, bool fallback) {
    const std::int32_t f = fallback ? 1 : 0;
    std::int32_t v = 0;
    check(host_->get_bool(block_, key.c_str(), &f, &v));
    return v != 0;
  }
  std::string get_string(const std::string& key, const std::vector<std::string>& allowed = {}) {
    return read_string(key, nullptr, allowed);
  }
  /// get_string("form", {"a", "b"}): the allowed spellings as a braced list (a list-initialized
  /// std::initializer_list wins over the fallback overload, which would otherwise be ambiguous).
  std::string get_string(const std::string& key, std::initializer_list<std::string> allowed) {
    return read_string(key, nullptr, std::vector<std::string>(allowed));
  }
  std::string get_string(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed = {}) {
    return read_string(key, fallback.c_str(), allowed);
  }
  /// A rows x cols matrix: nested lists, a flat list for a vector, a scalar for 1x1, or {diag: [...]} for square.
  Eigen::MatrixXd get_matrix(const std::string& key, int rows, int cols) { return read_matrix(key, rows, cols, nullptr); }
  Eigen::MatrixXd get_matrix(const std::string& key, const Eigen::MatrixXd& fallback) {
    const RowMajor f = fallback;
    return read_matrix(key, static_cast<int>(f.rows()), static_cast<int>(f.cols()), f.data());
  }
  /// Sub-block (a mapping); absent means empty.
  ConfigBlock child(const std::string& key) {
    ipbench_config_block* sub = nullptr;
    check(host_->child(block_, key.c_str(), &sub));
    return ConfigBlock(host_, sub);
  }
  /// Throws ConfigError on the first key of the user's mapping that nothing read.
  void finish() const { check(host_->finish(block_)); }
  /// "FILE:LINE: PATH.KEY" for messages about this key.
  std::string where(const std::string& key) const {
    const char* w = nullptr;
    check(host_->where(block_, key.c_str(), &w));
    return w ? w : key;
  }
  /// Throws ConfigError "WHERE: expected WHAT, got VALUE".
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    check(host_->fail(block_, key.c_str(), expected.c_str()));
    throw ConfigError(key + ": expected " + expected);  // the host always fails; this is never reached
  }

 private:
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  void check(ipbench_status s) const {
    if (s == IPBENCH_STATUS_OK) return;
    if (s == IPBENCH_STATUS_OUT_OF_MEMORY) throw std::bad_alloc();
    const char* message = host_->error_message(block_);
    throw ConfigError(message && *message ? message : "ipbench refused a config read");
  }
  bool flag(ipbench_status (*fn)(ipbench_config_block*, const char*, std::int32_t*), const std::string& key) const {
    std::int32_t present = 0;
    check(fn(block_, key.c_str(), &present));
    return present != 0;
  }
  double read_double(const std::string& key, const double* fallback, const Range& range) {
    const ipbench_range r = to_c(range);
    double v = 0.0;
    check(host_->get_double(block_, key.c_str(), fallback, &r, &v));
    return v;
  }
  int read_int(const std::string& key, const std::int32_t* fallback, const Range& range) {
    const ipbench_range r = to_c(range);
    std::int32_t v = 0;
    check(host_->get_int(block_, key.c_str(), fallback, &r, &v));
    return v;
  }
  std::string read_string(const std::string& key, const char* fallback, const std::vector<std::string>& allowed) {
    std::vector<const char*> names;
    names.reserve(allowed.size());
    for (const auto& a : allowed) names.push_back(a.c_str());
    const char* v = nullptr;
    check(host_->get_string(block_, key.c_str(), fallback, names.data(), names.size(), &v));
    return v ? v : "";
  }
  Eigen::MatrixXd read_matrix(const std::string& key, int rows, int cols, const double* fallback) {
    RowMajor m(rows, cols);
    check(host_->get_matrix(block_, key.c_str(), rows, cols, fallback, m.data()));
    return m;
  }

  const ipbench_host_config* host_;
  ipbench_config_block* block_;
};

/// LTI system x' = A x + B u, y = C x + D u (in a DesignReport: in its time_base, continuous by default).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
};

/// What the runner hands a controller at configuration time.
struct ControllerContext {
  StateSpace plant;                       ///< continuous linear design model: A n x n, B n x 1 (force on cart), C = I, D = 0
  std::vector<std::string> state_names;   ///< the n states in order (x, x_dot, theta, theta_dot for the cart-pole)
  std::string design_model;               ///< "analytic" or "mujoco": where `plant` came from
  std::vector<std::string> output_names;  ///< measured outputs, in the order of StepInput::y
  Eigen::MatrixXd output_matrix;          ///< q x n: y = output_matrix * state (+ noise)
  std::vector<double> noise_std;          ///< per measured output, absolute std of the sensor noise
  double control_period_s = 0.01;         ///< compute() is called every control period, u held in between
  double u_max_N = std::numeric_limits<double>::infinity();  ///< actuator saturation (inf = none)
  std::string preset;                     ///< plant preset ("paper", "ctms", "ip02") or "" for a custom model
  /// How far ahead the runner shows the cart reference (scenario `control.reference_preview_s`, 0 = not at all):
  /// StepInput::x_ref_preview_m then holds x_ref_preview_samples values, one per control period from t.
  double reference_preview_s = 0.0;
  int x_ref_preview_samples = 0;
  /// What sits between controller and plant (ABI 2.2; docs/plants.md), 0/false from an older host. The u computed
  /// at t_k reaches the plant after input_delay_s .. input_delay_max_s (equal: no jitter), plus control_period_s
  /// with computation_delay; y_i at t is the state of t - measurement_delay_s[i], + noise, rounded to a whole
  /// multiple of resolution[i] (0: not quantized).
  double input_delay_s = 0.0;
  double input_delay_max_s = 0.0;
  bool computation_delay = false;
  std::vector<double> measurement_delay_s;  ///< per measured output [s]
  std::vector<double> resolution;           ///< per measured output, in the output's unit (0 = none)
};

/// Everything `ipbench design` prints about a configured controller.
struct DesignReport {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;  ///< named gain matrices and design weights
  std::vector<std::pair<std::string, double>> scalars;         ///< named scalar results (gamma, rcond, ...)
  /// The controller as an LTI system from its input (the measured outputs, or the true state when
  /// reads_true_state) to u, in time_base. Absent for nonlinear controllers.
  std::optional<StateSpace> state_space;
  /// state_space is continuous (the default) or discrete with a period (then the loop analysis closes it with
  /// the plant discretized by a zero-order hold at that period and judges stability by |z| < 1).
  TimeBase time_base;
  bool reads_true_state = false;
  /// The design accounts for the context's input, computation and measurement delays; when false and the scenario
  /// delays anything, ipbench adds a warning saying so (ABI 2.2: the report's compensates_delays key).
  bool compensates_delays = false;
  std::vector<std::string> warnings;
  /// Structured, controller-specific report (e.g. `parameters`, a rank report), as YAML text (a mapping; empty:
  /// none); each top-level key becomes a key of `ipbench design --json`.
  std::string details_yaml;
};

/// Named counters of the run since the last reset() (e.g. QP iterations), written into metrics.json.
using RunStatistics = std::vector<std::pair<std::string, double>>;


/// A cart-pole controller. configure() may throw ConfigError (bad YAML) or any other exception (design failed);
/// reset() and compute() should not throw (a throw from compute() fails that run) and compute() must not allocate.
/// A controller that reads StepInput::true_state declares it in its class (the table's capabilities):
///     static constexpr ipbench::ControllerCapabilities capabilities{/*reads_true_state=*/true};
class Controller {
 public:
  virtual ~Controller() = default;
  /// Reads its parameters from block (user YAML over the controller's defaults) and designs itself.
  virtual void configure(ConfigBlock& block, const ControllerContext& context) = 0;
  /// Clears internal state for a new run (estimator, integrators).
  virtual void reset() = 0;
  /// Writes the force on the cart [N] for this control period into u_N, saturated or not: the runner applies
  /// saturate_force_N to it either way, so a controller returns whichever keeps it simplest.
  virtual StepStatus compute(const StepInput& input, double& u_N) = 0;
  /// Gains, LTI form and notes of the configured design.
  virtual DesignReport design_report() const = 0;
  /// Counters of the run since the last reset(); cheap (read after every run). Empty by default.
  virtual RunStatistics run_statistics() const { return {}; }
};

namespace detail {

// The design report as the YAML text ipbench parses back (docs/plugins.md "Design report"). Numbers are written
// shortest-round-trip (std::to_chars, locale-free), so the host reads back exactly the doubles the plugin had.
inline void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += ".nan";
  } else if (std::isinf(v)) {
    out += v > 0 ? ".inf" : "-.inf";
  } else {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
  }
}

inline void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  out += '"';
}

inline void append_matrix(std::string& out, const Eigen::MatrixXd& m) {
  out += "{rows: " + std::to_string(m.rows()) + ", cols: " + std::to_string(m.cols()) + ", data: [";
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (r || c) out += ", ";
      append_number(out, m(r, c));
    }
  out += "]}";
}

inline std::string design_report_yaml(const DesignReport& r) {
  std::string out = "gains:";
  if (r.gains.empty()) out += " []";
  for (const auto& [name, m] : r.gains) {
    out += "\n  - name: ";
    append_quoted(out, name);
    out += "\n    matrix: ";
    append_matrix(out, m);
  }
  out += "\nscalars:";
  if (r.scalars.empty()) out += " []";
  for (const auto& [name, v] : r.scalars) {
    out += "\n  - name: ";
    append_quoted(out, name);
    out += "\n    value: ";
    append_number(out, v);
  }
  if (r.state_space) {
    out += "\nstate_space:";
    const std::pair<const char*, const Eigen::MatrixXd*> parts[] = {
        {"A", &r.state_space->A}, {"B", &r.state_space->B}, {"C", &r.state_space->C}, {"D", &r.state_space->D}};
    for (const auto& [key, m] : parts) {
      out += "\n  ";
      out += key;
      out += ": ";
      append_matrix(out, *m);
    }
  }
  if (r.time_base.discrete) {
    out += "\ntime_base: {type: discrete, period_s: ";
    append_number(out, r.time_base.period_s);
    out += "}";
  } else {
    out += "\ntime_base: {type: continuous}";
  }
  out += "\nreads_true_state: ";
  out += r.reads_true_state ? "true" : "false";
  if (r.compensates_delays) out += "\ncompensates_delays: true";  // ABI 2.2 (an older host ignores the key)
  out += "\nwarnings: [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) {
    if (i) out += ", ";
    append_quoted(out, r.warnings[i]);
  }
  out += "]";
  if (!r.details_yaml.empty()) {
    out += "\ndetails: ";
    append_quoted(out, r.details_yaml);
  }
  out += "\n";
  return out;
}

// Copies text into a caller's buffer of `size` bytes, truncated and always NUL-terminated.
inline void copy_message(char* buffer, std::size_t size, const char* text) noexcept {
  if (!buffer || size == 0) return;
  const std::size_t n = std::min(std::strlen(text), size - 1);
  std::memcpy(buffer, text, n);
  buffer[n] = '\0';
}

// The host's context as the C++ types a plugin author uses (fields past the host's struct_size keep their defaults).
inline ControllerContext to_context(const ipbench_controller_context& c) {
  ControllerContext ctx;
  if (!IPBENCH_PLUGIN_HAS_FIELD(&c, ipbench_controller_context, x_ref_preview_samples))
    throw ConfigError("ipbench handed a controller context older than plugin ABI 2.0");
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // ABI 2.1 hosts hand a model of any size; a 2.0 host only the 4-state one in A[16], B[4].
  const bool sized = IPBENCH_PLUGIN_HAS_FIELD(&c, ipbench_controller_context, output_matrix_n) && c.num_states > 0 &&
                     c.A_n && c.B_n;
  const int n = sized ? c.num_states : 4;
  ctx.plant.A = Eigen::Map<const RowMajor>(sized ? c.A_n : c.A, n, n);
  ctx.plant.B = Eigen::Map<const Eigen::VectorXd>(sized ? c.B_n : c.B, n);
  ctx.plant.C = Eigen::MatrixXd::Identity(n, n);
  ctx.plant.D = Eigen::MatrixXd::Zero(n, 1);
  static const char* const kCartPoleStates[] = {"x", "x_dot", "theta", "theta_dot"};
  for (int i = 0; i < n; ++i)
    ctx.state_names.emplace_back(sized && c.state_names && c.state_names[i] ? c.state_names[i]
                                 : !sized                                 ? kCartPoleStates[i]
                                                                          : "");
  ctx.design_model = c.design_model ? c.design_model : "";
  const int q = c.num_outputs > 0 ? c.num_outputs : 0;
  const double* output_matrix = sized ? c.output_matrix_n : c.output_matrix;
  ctx.output_matrix = Eigen::MatrixXd::Zero(q, n);
  for (int i = 0; i < q; ++i) {
    ctx.output_names.emplace_back(c.output_names && c.output_names[i] ? c.output_names[i] : "");
    ctx.noise_std.push_back(c.noise_std ? c.noise_std[i] : 0.0);
    for (int j = 0; j < n && output_matrix; ++j) ctx.output_matrix(i, j) = output_matrix[i * n + j];
  }
  ctx.control_period_s = c.control_period_s;
  ctx.u_max_N = c.u_max_N;
  ctx.preset = c.preset ? c.preset : "";
  ctx.reference_preview_s = c.reference_preview_s;
  ctx.x_ref_preview_samples = c.x_ref_preview_samples;
  // ABI 2.2: an older host's context ends before these (they keep their defaults: nothing delayed or quantized).
  ctx.measurement_delay_s.assign(static_cast<std::size_t>(q), 0.0);
  ctx.resolution.assign(static_cast<std::size_t>(q), 0.0);
  if (IPBENCH_PLUGIN_HAS_FIELD(&c, ipbench_controller_context, resolution)) {
    ctx.input_delay_s = c.input_delay_s;
    ctx.input_delay_max_s = c.input_delay_max_s;
    ctx.computation_delay = c.computation_delay != 0;
    for (int i = 0; i < q; ++i) {
      if (c.measurement_delay_s) ctx.measurement_delay_s[static_cast<std::size_t>(i)] = c.measurement_delay_s[i];
      if (c.resolution) ctx.resolution[static_cast<std::size_t>(i)] = c.resolution[i];
    }
  }
  return ctx;
}

// ControllerType::capabilities when the class declares it, else none.
template <class T, class = void>
struct declared_capabilities {
  static constexpr ControllerCapabilities value{};
};
template <class T>
struct declared_capabilities<T, std::void_t<decltype(T::capabilities)>> {
  static constexpr ControllerCapabilities value = T::capabilities;
};

inline std::uint32_t capability_bits(const ControllerCapabilities& c) {
  return c.reads_true_state ? static_cast<std::uint32_t>(IPBENCH_CAPABILITY_READS_TRUE_STATE) : 0u;
}

// One plugin instance: the author's controller and what the C functions hand out about it.
template <class ControllerType>
struct Instance {
  ControllerType controller;
  char error[1024] = "";                    // last_error(): fixed, so reporting an error allocates nothing
  RunStatistics statistics;                 // owns the names run_statistics() points at
  std::vector<ipbench_statistic> c_statistics;

  // Every exception stops here: ipbench sees a status and a message, never a C++ exception.
  template <class Body>
  ipbench_status guarded(Body&& body) noexcept {
    try {
      return body();
    } catch (const std::bad_alloc&) {
      copy_message(error, sizeof error, "out of memory");
      return IPBENCH_STATUS_OUT_OF_MEMORY;
    } catch (const std::exception& e) {
      copy_message(error, sizeof error, e.what());
      return IPBENCH_STATUS_EXCEPTION;
    } catch (...) {
      copy_message(error, sizeof error, "unknown exception (not derived from std::exception)");
      return IPBENCH_STATUS_EXCEPTION;
    }
  }
};

// The C functions of ControllerType's table.
template <class ControllerType>
struct Glue {
  using Self = Instance<ControllerType>;
  static Self& self(void* p) { return *static_cast<Self*>(p); }

  static void* create() noexcept {
    try {
      return new Self();
    } catch (...) {
      return nullptr;
    }
  }
  static void destroy(void* p) noexcept { delete static_cast<Self*>(p); }

  static ipbench_status configure(void* p, const char* /*block_yaml: the host's reads are used instead*/,
                                  const ipbench_host_config* host, ipbench_config_block* block,
                                  const ipbench_controller_context* context, char* error, std::size_t error_size) noexcept {
    try {
      if (!host || !block || !context) throw ConfigError("ipbench called configure without its config or context");
      if (!IPBENCH_PLUGIN_HAS_FIELD(host, ipbench_host_config, error_message))
        throw ConfigError("ipbench's config callbacks are older than plugin ABI 2.0");
      const ControllerContext ctx = to_context(*context);
      ConfigBlock b(host, block);
      self(p).controller.configure(b, ctx);
      return IPBENCH_STATUS_OK;
    } catch (const ConfigError& e) {
      copy_message(error, error_size, e.what());
      return IPBENCH_STATUS_CONFIG_ERROR;
    } catch (const std::bad_alloc&) {
      copy_message(error, error_size, "out of memory");
      return IPBENCH_STATUS_OUT_OF_MEMORY;
    } catch (const std::exception& e) {
      copy_message(error, error_size, e.what());
      return IPBENCH_STATUS_DESIGN_ERROR;
    } catch (...) {
      copy_message(error, error_size, "unknown exception (not derived from std::exception)");
      return IPBENCH_STATUS_DESIGN_ERROR;
    }
  }

  static ipbench_status reset(void* p) noexcept {
    return self(p).guarded([&]() -> ipbench_status {
      self(p).controller.reset();
      return IPBENCH_STATUS_OK;
    });
  }

  static ipbench_status compute(void* p, const ipbench_step_input* in, double* u_N) noexcept {
    return self(p).guarded([&]() -> ipbench_status {
      StepInput s;  // a copy of six scalars and pointers: nothing allocated on the hot path
      s.t_s = in->t_s;
      s.y = in->y;
      s.num_outputs = in->num_outputs;
      s.x_ref_m = in->x_ref_m;
      s.true_state = in->true_state;
      s.x_ref_preview_m =
          IPBENCH_PLUGIN_HAS_FIELD(in, ipbench_step_input, x_ref_preview_m) ? in->x_ref_preview_m : nullptr;
      double u = 0.0;
      const StepStatus status = self(p).controller.compute(s, u);
      *u_N = u;
      return status == StepStatus::ok ? IPBENCH_STATUS_OK : IPBENCH_STATUS_FAILED;
    });
  }

  static ipbench_status design_report(void* p, char* buffer, std::size_t buffer_size, std::size_t* length) noexcept {
    return self(p).guarded([&]() -> ipbench_status {
      const std::string text = design_report_yaml(self(p).controller.design_report());
      *length = text.size();
      if (buffer && buffer_size) {
        const std::size_t n = std::min(text.size(), buffer_size - 1);
        std::memcpy(buffer, text.data(), n);
        buffer[n] = '\0';
      }
      return IPBENCH_STATUS_OK;
    });
  }

  static ipbench_status run_statistics(void* p, ipbench_statistic* out, std::size_t capacity, std::size_t* count) noexcept {
    return self(p).guarded([&]() -> ipbench_status {
      Self& s = self(p);
      s.statistics = s.controller.run_statistics();
      s.c_statistics.clear();
      for (const auto& [name, value] : s.statistics) s.c_statistics.push_back({name.c_str(), value});
      *count = s.c_statistics.size();
      for (std::size_t i = 0; i < capacity && i < s.c_statistics.size(); ++i) out[i] = s.c_statistics[i];
      return IPBENCH_STATUS_OK;
    });
  }

  static const char* last_error(void* p) noexcept { return self(p).error; }
};

template <class ControllerType>
ipbench_plugin make_table(const char* name, const char* description, const char* default_yaml) noexcept {
  using G = Glue<ControllerType>;
  ipbench_plugin t{};
  t.struct_size = sizeof(ipbench_plugin);
  t.abi_major = IPBENCH_PLUGIN_ABI_MAJOR;
  t.abi_minor = IPBENCH_PLUGIN_ABI_MINOR;
  t.name = name;
  t.description = description;
  t.default_yaml = default_yaml;
  t.create = &G::create;
  t.destroy = &G::destroy;
  t.configure = &G::configure;
  t.reset = &G::reset;
  t.compute = &G::compute;
  t.design_report = &G::design_report;
  t.run_statistics = &G::run_statistics;
  t.last_error = &G::last_error;
  t.capabilities = capability_bits(declared_capabilities<ControllerType>::value);
  return t;
}

}  // namespace detail
}  // namespace plugin_sdk_v2
}  // namespace ipbench

/// Exports the C entry point ipbench_plugin_entry() for ControllerType (default-constructible). Once per library;
/// name, description and default_yaml are C strings that live as long as the library (literals, globals).
#define IPBENCH_DEFINE_PLUGIN(ControllerType, name, description, default_yaml)                               \
  extern "C" IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {                         \
    static const ipbench_plugin table =                                                                       \
        ::ipbench::plugin_sdk_v2::detail::make_table<ControllerType>(name, description, default_yaml);        \
    return &table;                                                                                            \
  }
