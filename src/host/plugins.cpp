#include "host/plugins.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <openssl/evp.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <filesystem>
#include <new>
#include <stdexcept>

#include "api/ipbench_plugin.h"
#include "engine/process_pool.hpp"
#include "sim/run_watch.hpp"

namespace ipbench::host {

namespace {

// ---- The host's config callbacks: ipbench_host_config backed by ipbench::ConfigBlock ----------------------------

struct ConfigSession;

// What an opaque ipbench_config_block* points at: one host block and the strings handed out about it.
struct BlockHandle {
  ConfigBlock* block;
  ConfigSession* session;
  std::string scratch;  // the last string handed out (get_string, where): valid until the next call on this block
};

// Everything one configure() call hands the plugin; children live (at stable addresses) until configure returns.
struct ConfigSession {
  BlockHandle root;
  std::deque<ConfigBlock> children;
  std::deque<BlockHandle> child_handles;
  std::string error;  // message of the last failed callback
};

BlockHandle& handle(ipbench_config_block* b) { return *reinterpret_cast<BlockHandle*>(b); }
ipbench_config_block* opaque(BlockHandle& h) { return reinterpret_cast<ipbench_config_block*>(&h); }

void keep_error(ConfigSession& s, const char* message) noexcept {
  try {
    s.error = message;
  } catch (...) {
    s.error.clear();  // out of memory while reporting: the plugin still gets the status
  }
}

// Runs one callback: no exception may unwind into the plugin (its frames may be C), so each becomes a status and
// the host keeps the message.
template <class Body>
ipbench_status guarded(ipbench_config_block* b, const char* key, Body&& body) noexcept {
  if (!b) return IPBENCH_STATUS_CONFIG_ERROR;
  BlockHandle& h = handle(b);
  try {
    if (!key) throw ConfigError(h.block->path() + ": the plugin passed a null key");
    body(h, std::string(key));
    return IPBENCH_STATUS_OK;
  } catch (const ConfigError& e) {
    keep_error(*h.session, e.what());
    return IPBENCH_STATUS_CONFIG_ERROR;
  } catch (const std::bad_alloc&) {
    keep_error(*h.session, "out of memory");
    return IPBENCH_STATUS_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    keep_error(*h.session, (h.block->path() + ": " + e.what()).c_str());
    return IPBENCH_STATUS_CONFIG_ERROR;
  }
}

Range to_range(const ipbench_range* r) {
  if (!r) return Range{};
  return Range{r->min, r->max, r->min_exclusive != 0, r->allow_infinite != 0};
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

const ipbench_host_config kHostConfig = {
    sizeof(ipbench_host_config),
    IPBENCH_PLUGIN_ABI_MAJOR,
    IPBENCH_PLUGIN_ABI_MINOR,
    // has
    [](ipbench_config_block* b, const char* key, int32_t* present) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) { *present = h.block->has(k) ? 1 : 0; });
    },
    // user_has
    [](ipbench_config_block* b, const char* key, int32_t* present) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) { *present = h.block->user_has(k) ? 1 : 0; });
    },
    // get_double
    [](ipbench_config_block* b, const char* key, const double* fallback, const ipbench_range* range, double* value) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        *value = fallback ? h.block->get_double(k, *fallback, to_range(range)) : h.block->get_double(k, to_range(range));
      });
    },
    // get_int
    [](ipbench_config_block* b, const char* key, const int32_t* fallback, const ipbench_range* range, int32_t* value) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        *value = fallback ? h.block->get_int(k, *fallback, to_range(range)) : h.block->get_int(k, to_range(range));
      });
    },
    // get_bool: the host's reader always has a fallback; without one the key is required.
    [](ipbench_config_block* b, const char* key, const int32_t* fallback, int32_t* value) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        if (!fallback && !h.block->has(k)) h.block->fail(k, "true or false");
        *value = h.block->get_bool(k, fallback ? *fallback != 0 : false) ? 1 : 0;
      });
    },
    // get_string
    [](ipbench_config_block* b, const char* key, const char* fallback, const char* const* allowed, size_t num_allowed,
       const char** value) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        std::vector<std::string> names;
        for (size_t i = 0; i < num_allowed; ++i)
          if (allowed && allowed[i]) names.emplace_back(allowed[i]);
        h.scratch = fallback ? h.block->get_string(k, std::string(fallback), names) : h.block->get_string(k, names);
        *value = h.scratch.c_str();
      });
    },
    // get_matrix
    [](ipbench_config_block* b, const char* key, int32_t rows, int32_t cols, const double* fallback, double* values) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        if (rows < 1 || cols < 1 || !values)
          throw ConfigError(h.block->where(k) + ": the plugin asked for a " + std::to_string(rows) + "x" +
                            std::to_string(cols) + " matrix (needs at least 1x1 and an output array)");
        const Eigen::MatrixXd m =
            fallback ? h.block->get_matrix(k, Eigen::MatrixXd(Eigen::Map<const RowMajor>(fallback, rows, cols)))
                     : h.block->get_matrix(k, rows, cols);
        Eigen::Map<RowMajor>(values, rows, cols) = m;
      });
    },
    // child
    [](ipbench_config_block* b, const char* key, ipbench_config_block** child) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        ConfigSession& s = *h.session;
        s.children.push_back(h.block->child(k));
        s.child_handles.push_back(BlockHandle{&s.children.back(), &s, {}});
        *child = opaque(s.child_handles.back());
      });
    },
    // finish
    [](ipbench_config_block* b) { return guarded(b, "", [&](BlockHandle& h, const std::string&) { h.block->finish(); }); },
    // fail
    [](ipbench_config_block* b, const char* key, const char* expected) {
      const ipbench_status s = guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        h.block->fail(k, expected ? expected : "a valid value");
      });
      return s == IPBENCH_STATUS_OK ? IPBENCH_STATUS_CONFIG_ERROR : s;
    },
    // where
    [](ipbench_config_block* b, const char* key, const char** where) {
      return guarded(b, key, [&](BlockHandle& h, const std::string& k) {
        h.scratch = h.block->where(k);
        *where = h.scratch.c_str();
      });
    },
    // error_message
    [](const ipbench_config_block* b) -> const char* {
      return b ? reinterpret_cast<const BlockHandle*>(b)->session->error.c_str() : "";
    },
};

// ---- The loaded library and the adapter that makes a C instance an ipbench::Controller --------------------------

struct PluginLibrary {
  std::string path;
  const ipbench_plugin* table;
  bool reads_true_state = false;  // the table declares IPBENCH_CAPABILITY_READS_TRUE_STATE (ABI 2.1)
  bool sized_context = false;     // built against ABI 2.1 or later: reads a context of any size
};

// Reads the DesignReport the plugin wrote as YAML text (docs/plugins.md "Design report"); unknown keys are ignored
// so a plugin of a newer minor version may add some.
Eigen::MatrixXd report_matrix(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap() || !n["rows"] || !n["cols"] || !n["data"] || !n["data"].IsSequence())
    throw ConfigError(where + ": expected {rows: R, cols: C, data: [R*C numbers, row-major]}");
  const int rows = n["rows"].as<int>(), cols = n["cols"].as<int>();
  if (rows < 0 || cols < 0 || static_cast<std::size_t>(rows) * cols != n["data"].size())
    throw ConfigError(where + ": data holds " + std::to_string(n["data"].size()) + " numbers, expected rows*cols = " +
                      std::to_string(rows) + "*" + std::to_string(cols));
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = n["data"][static_cast<std::size_t>(r * cols + c)].as<double>();
  return m;
}

DesignReport parse_design_report(const std::string& text, const std::string& source) {
  const YAML::Node root = load_yaml_string(text, source);
  DesignReport r;
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping (gains, scalars, ...)");
  try {
    for (const auto& g : root["gains"]) r.gains.emplace_back(g["name"].as<std::string>(), report_matrix(g["matrix"], source + ": gains"));
    for (const auto& s : root["scalars"]) r.scalars.emplace_back(s["name"].as<std::string>(), s["value"].as<double>());
    if (const YAML::Node ss = root["state_space"]) {
      control::StateSpace sys;
      sys.A = report_matrix(ss["A"], source + ": state_space.A");
      sys.B = report_matrix(ss["B"], source + ": state_space.B");
      sys.C = report_matrix(ss["C"], source + ": state_space.C");
      sys.D = report_matrix(ss["D"], source + ": state_space.D");
      const auto n = sys.A.rows();
      if (sys.A.cols() != n || sys.B.rows() != n || sys.C.cols() != n || sys.D.rows() != sys.C.rows() ||
          sys.D.cols() != sys.B.cols())
        throw ConfigError(source + ": state_space: A, B, C, D have inconsistent shapes");
      r.state_space = std::move(sys);
    }
    if (const YAML::Node tb = root["time_base"]) {
      // {type: continuous} (the default) or {type: discrete, period_s: T}.
      const std::string type = tb.IsMap() && tb["type"] ? tb["type"].as<std::string>() : tb.IsScalar() ? tb.as<std::string>() : "";
      if (type == "discrete") {
        r.time_base.discrete = true;
        r.time_base.period_s = tb["period_s"] ? tb["period_s"].as<double>() : 0.0;
        if (!(r.time_base.period_s > 0.0) || !std::isfinite(r.time_base.period_s))
          throw ConfigError(source + ": time_base: a discrete state_space needs period_s > 0 (its sampling period [s])");
      } else if (type != "continuous") {
        throw ConfigError(source + ": time_base: expected {type: continuous} or {type: discrete, period_s: T}");
      }
    }
    if (root["reads_true_state"]) r.reads_true_state = root["reads_true_state"].as<bool>();
    if (root["compensates_delays"]) r.compensates_delays = root["compensates_delays"].as<bool>();  // ABI 2.2
    for (const auto& w : root["warnings"]) r.warnings.push_back(w.as<std::string>());
    if (root["details"]) r.details = load_yaml_string(root["details"].as<std::string>(), source + ": details");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return r;
}

// An ipbench::Controller over one instance of a plugin's C table. compute() only copies scalars and pointers into
// a preallocated ipbench_step_input: the hot path allocates nothing here either.
class PluginController final : public Controller {
 public:
  PluginController(std::shared_ptr<const PluginLibrary> library, void* instance)
      : library_(std::move(library)), table_(library_->table), instance_(instance) {
    step_.struct_size = sizeof(ipbench_step_input);
  }
  ~PluginController() override { table_->destroy(instance_); }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  void configure(ConfigBlock& block, const ControllerContext& context) override {
    // The POD copy of the context; its strings and arrays live here during the call.
    ipbench_controller_context c{};
    c.struct_size = sizeof(ipbench_controller_context);
    const Eigen::Index ns = context.plant.A.rows();
    if (ns < 1 || context.plant.A.cols() != ns || context.plant.B.rows() != ns || context.plant.B.cols() != 1)
      throw ConfigError(library_->path + ": plugins get an n-state, 1-input design model; this one's A is " +
                        std::to_string(ns) + "x" + std::to_string(context.plant.A.cols()) + " and B " +
                        std::to_string(context.plant.B.rows()) + "x" + std::to_string(context.plant.B.cols()));
    // A plugin of ABI 2.0 reads only A[16], B[4] and the q x 4 output matrix: it cannot be handed another size.
    if (ns != 4 && !library_->sized_context)
      throw ConfigError(library_->path + ": plugin '" + table_->name + "' was built against plugin ABI " +
                        std::to_string(table_->abi_major) + "." + std::to_string(table_->abi_minor) +
                        ", which knows only 4-state design models; this one has " + std::to_string(ns) +
                        " states: rebuild the plugin against plugin ABI 2.1 or later");
    const auto q = static_cast<Eigen::Index>(context.output_names.size());
    // The model of any size (ABI 2.1), and the fixed 4-state fields of ABI 2.0 when it is that size.
    RowMajor A = context.plant.A, output_matrix = RowMajor::Zero(q, ns);
    const Eigen::VectorXd B = context.plant.B;
    if (context.output_matrix.rows() == q && context.output_matrix.cols() == ns) output_matrix = context.output_matrix;
    std::vector<double> output_matrix_4(static_cast<std::size_t>(q) * 4, 0.0);
    if (ns == 4) {
      Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(c.A) = context.plant.A;
      Eigen::Map<Eigen::Vector4d>(c.B) = context.plant.B;
      Eigen::Map<RowMajor>(output_matrix_4.data(), q, 4) = output_matrix;
    }
    std::vector<const char*> state_names;
    for (const auto& s : context.state_names) state_names.push_back(s.c_str());
    state_names.resize(static_cast<std::size_t>(ns), "");
    c.num_states = static_cast<int32_t>(ns);
    c.state_names = state_names.data();
    c.A_n = A.data();
    c.B_n = B.data();
    c.output_matrix_n = output_matrix.data();
    std::vector<const char*> names;
    for (const auto& name : context.output_names) names.push_back(name.c_str());
    std::vector<double> noise_std(static_cast<std::size_t>(q), 0.0);
    for (Eigen::Index i = 0; i < q && i < static_cast<Eigen::Index>(context.noise_std.size()); ++i)
      noise_std[static_cast<std::size_t>(i)] = context.noise_std[static_cast<std::size_t>(i)];
    c.design_model = context.design_model.c_str();
    c.num_outputs = static_cast<int32_t>(q);
    c.output_names = names.data();
    c.output_matrix = output_matrix_4.data();
    c.noise_std = noise_std.data();
    c.control_period_s = context.control_period_s;
    c.u_max_N = context.u_max_N;
    c.preset = context.preset.c_str();
    c.reference_preview_s = context.reference_preview_s;
    c.x_ref_preview_samples = context.x_ref_preview_samples;
    // ABI 2.2: the chain between controller and plant (an older plugin's struct ends before these: it never reads them).
    std::vector<double> measurement_delay(static_cast<std::size_t>(q), 0.0), resolution(static_cast<std::size_t>(q), 0.0);
    for (std::size_t i = 0; i < measurement_delay.size(); ++i) {
      if (i < context.measurement_delay_s.size()) measurement_delay[i] = context.measurement_delay_s[i];
      if (i < context.resolution.size()) resolution[i] = context.resolution[i];
    }
    c.input_delay_s = context.input_delay_s;
    c.input_delay_max_s = context.input_delay_max_s;
    c.computation_delay = context.computation_delay ? 1 : 0;
    c.measurement_delay_s = measurement_delay.data();
    c.resolution = resolution.data();

    ConfigSession session{BlockHandle{&block, nullptr, {}}, {}, {}, {}};
    session.root.session = &session;
    const std::string yaml = block.yaml_text();
    char error[4096] = "";
    const ipbench_status s =
        table_->configure(instance_, yaml.c_str(), &kHostConfig, opaque(session.root), &c, error, sizeof error);
    if (s == IPBENCH_STATUS_OK) return;
    if (s == IPBENCH_STATUS_OUT_OF_MEMORY) throw std::bad_alloc();
    // The host's own message when the plugin passed one of its callback errors on (the plugin's buffer may have
    // truncated it) or left the buffer empty.
    const std::size_t n = std::strlen(error);
    const bool host_message = !session.error.empty() && (n == 0 || session.error.compare(0, n, error) == 0);
    const std::string message = host_message ? session.error
                                : n         ? std::string(error)
                                            : library_->path + ": configure of '" + table_->name + "' failed without a message";
    if (s == IPBENCH_STATUS_CONFIG_ERROR) throw ConfigError(message);
    // Not a ConfigError: the engine reports it as "FILE: controllers.NAME: design failed: ...".
    if (s == IPBENCH_STATUS_DESIGN_ERROR) throw std::runtime_error(message);
    throw std::runtime_error(library_->path + ": configure returned unknown status " + std::to_string(s) + ": " + message);
  }

  void reset() override { check(table_->reset(instance_), "reset"); }

  bool reads_true_state() const override { return library_->reads_true_state; }

  StepStatus compute(const StepInput& input, double& u_N) override {
    step_.t_s = input.t_s;
    step_.y = input.y;
    step_.num_outputs = input.num_outputs;
    step_.x_ref_m = input.x_ref_m;
    // An undeclared plugin never sees the true state: null, or in an isolated worker the guard page, whose read
    // the supervisor reports as "read the true state without declaring it" (engine/process_pool.cpp).
    step_.true_state = library_->reads_true_state ? input.true_state : sim::active_watch() ? guard_ : nullptr;
    step_.x_ref_preview_m = input.x_ref_preview_m;
    double u = 0.0;
    const ipbench_status s = table_->compute(instance_, &step_, &u);
    u_N = u;
    if (s == IPBENCH_STATUS_OK) return StepStatus::ok;
    if (s == IPBENCH_STATUS_FAILED) return StepStatus::failed;
    check(s, "compute");  // throws: the closed loop turns it into controller_exception (or out of memory)
    return StepStatus::failed;
  }

  DesignReport design_report() const override {
    std::string text(4096, '\0');
    std::size_t length = 0;
    check(table_->design_report(instance_, text.data(), text.size(), &length), "design_report");
    if (length >= text.size()) {
      text.assign(length + 1, '\0');
      check(table_->design_report(instance_, text.data(), text.size(), &length), "design_report");
    }
    text.resize(std::min(length, text.size() - 1));
    const std::string source = library_->path + ": design report of '" + table_->name + "'";
    DesignReport r = parse_design_report(text, source);
    if (r.reads_true_state && !library_->reads_true_state)
      throw ConfigError(source + ": says reads_true_state: true, but the plugin's table does not declare "
                        "IPBENCH_CAPABILITY_READS_TRUE_STATE, so it is never handed the true state");
    return r;
  }

  RunStatistics run_statistics() const override {
    if (!table_->run_statistics) return {};
    std::vector<ipbench_statistic> stats(16);
    std::size_t count = 0;
    check(table_->run_statistics(instance_, stats.data(), stats.size(), &count), "run_statistics");
    if (count > stats.size()) {
      stats.resize(count);
      check(table_->run_statistics(instance_, stats.data(), stats.size(), &count), "run_statistics");
    }
    RunStatistics out;
    for (std::size_t i = 0; i < count && i < stats.size(); ++i)
      out.emplace_back(stats[i].name ? stats[i].name : "", stats[i].value);
    return out;
  }

 private:
  // OK passes; out of memory becomes std::bad_alloc; anything else a std::runtime_error with the plugin's message.
  void check(ipbench_status s, const char* what) const {
    if (s == IPBENCH_STATUS_OK) return;
    if (s == IPBENCH_STATUS_OUT_OF_MEMORY) throw std::bad_alloc();
    const char* message = table_->last_error(instance_);
    if (s == IPBENCH_STATUS_EXCEPTION) throw std::runtime_error(message ? message : "exception without a message");
    throw std::runtime_error(std::string(table_->name) + ": " + what + " returned status " + std::to_string(s) +
                             (message && *message ? std::string(": ") + message : std::string()));
  }

  std::shared_ptr<const PluginLibrary> library_;
  const ipbench_plugin* table_;
  void* instance_;
  ipbench_step_input step_{};
  const double* guard_ = sim::true_state_guard();  // mapped once per process, before any compute()
};

// The smallest table of ABI 2.0: every field up to last_error. A plugin of a later 2.x minor has a larger one.
constexpr std::size_t kTableSize_2_0 = offsetof(ipbench_plugin, last_error) + sizeof(ipbench_plugin::last_error);
// struct_size, abi_major, abi_minor: what every major keeps at the start.
constexpr std::size_t kTableHeaderSize = 3 * sizeof(uint32_t);

// dlopen()s the library and checks its table (ABI major first); ConfigError "PATH: ..." (one line) otherwise. The
// handle stays open (the process keeps the library).
const ipbench_plugin* open_table(const std::string& path) {
  void* handle = dlopen(std::filesystem::absolute(path).c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ConfigError(path + ": cannot load plugin: " + dlerror());
  auto entry = reinterpret_cast<ipbench_plugin_entry_fn>(dlsym(handle, IPBENCH_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    if (dlsym(handle, IPBENCH_PLUGIN_ENTRY_SYMBOL_ABI1))
      throw ConfigError(path + ": plugin uses the old C++ plugin ABI 1 ('" IPBENCH_PLUGIN_ENTRY_SYMBOL_ABI1
                        "'), which ipbench no longer loads; rebuild it against this ipbench's plugin SDK (ABI " +
                        std::to_string(IPBENCH_PLUGIN_ABI_MAJOR) + ", docs/plugins.md)");
    throw ConfigError(path + ": not an ipbench plugin: no entry point '" IPBENCH_PLUGIN_ENTRY_SYMBOL
                      "' (define it with IPBENCH_DEFINE_PLUGIN or export it from C, docs/plugins.md)");
  }
  const ipbench_plugin* table = entry();
  if (!table) throw ConfigError(path + ": plugin entry point returned null");
  // Only the three leading fields are read before the major is known to be ours.
  if (table->struct_size < kTableHeaderSize)
    throw ConfigError(path + ": malformed plugin table: struct_size " + std::to_string(table->struct_size) +
                      " is smaller than its own header");
  const std::string version = std::to_string(table->abi_major) + "." + std::to_string(table->abi_minor);
  const std::string ours = std::to_string(IPBENCH_PLUGIN_ABI_MAJOR) + "." + std::to_string(IPBENCH_PLUGIN_ABI_MINOR);
  if (table->abi_major > IPBENCH_PLUGIN_ABI_MAJOR)
    throw ConfigError(path + ": plugin ABI " + version + " is newer than this ipbench's plugin ABI " + ours +
                      "; use a newer ipbench or rebuild the plugin against this one");
  if (table->abi_major != IPBENCH_PLUGIN_ABI_MAJOR)
    throw ConfigError(path + ": plugin ABI " + version + " is older than this ipbench's plugin ABI " + ours +
                      "; rebuild the plugin against this ipbench");
  if (table->struct_size < kTableSize_2_0)
    throw ConfigError(path + ": malformed plugin table: struct_size " + std::to_string(table->struct_size) +
                      ", ABI 2.0 needs at least " + std::to_string(kTableSize_2_0));
  const std::pair<const char*, bool> required[] = {
      {"name", table->name && *table->name}, {"create", table->create != nullptr},
      {"destroy", table->destroy != nullptr}, {"configure", table->configure != nullptr},
      {"reset", table->reset != nullptr},    {"compute", table->compute != nullptr},
      {"design_report", table->design_report != nullptr}, {"last_error", table->last_error != nullptr}};
  for (const auto& [field, present] : required)
    if (!present) throw ConfigError(path + ": malformed plugin table: '" + field + "' is missing (null)");

  return table;
}

// The libraries this process has loaded: path as named -> SHA-256 of its file when loaded; and which (absolute path,
// SHA-256) pairs passed the first load in a worker. Guarded because the Python bindings may load from any thread.
struct LoadedPlugins {
  std::mutex mu;
  std::map<std::string, std::string> sha256_by_path;
  std::set<std::pair<std::string, std::string>> probed;
};
LoadedPlugins& loaded_plugins() {
  static LoadedPlugins* p = new LoadedPlugins;  // never destroyed: workers forked late may still read it
  return *p;
}

// How long the first load of a plugin (its constructors and entry point) may take in its worker [s].
constexpr double kPluginLoadDeadline_s = 10.0;

// The first load of a plugin file (these bytes, at this path) runs in a forked worker: a constructor that aborts,
// an entry "point" that is a data object, or a load that never returns then cost that worker, and ipbench names
// the plugin and what happened in one line instead of dying with it.
void probe_in_worker(const std::string& path, const std::string& sha256) {
  const auto key = std::make_pair(std::filesystem::absolute(path).lexically_normal().string(), sha256);
  {
    std::lock_guard<std::mutex> l(loaded_plugins().mu);
    if (loaded_plugins().probed.count(key)) return;
  }
  engine::WorkOptions work;
  work.jobs = 1;
  engine::IsolationOptions iso;
  iso.idle_deadline_s = kPluginLoadDeadline_s;
  iso.label = [&](std::size_t) { return "plugin " + path; };
  const std::vector<engine::IsolatedResult> r = engine::map_isolated(
      1, [&](std::size_t) { return std::string(open_table(path)->name); }, work, iso);
  if (r.at(0).failure) {
    const engine::WorkerFailure& f = *r[0].failure;
    std::string what;
    if (f.reason == sim::FailureReason::controller_timeout) {
      what = fmt::format("did not finish loading within {:g} s (its worker was stopped)", kPluginLoadDeadline_s);
    } else {
      // "worker died from SIGSEGV (Segmentation fault) outside configure() and compute()": the cause is the load.
      const std::string cause = f.detail.substr(0, f.detail.find(" outside "));
      what = (f.reason == sim::FailureReason::controller_out_of_memory ? "ran out of memory while loading ("
                                                                       : "crashed while loading (") +
             cause + ")";
    }
    throw ConfigError(path + ": the plugin " + what + ": a constructor of the library or its entry point '"
                      IPBENCH_PLUGIN_ENTRY_SYMBOL "' failed");
  }
  std::lock_guard<std::mutex> l(loaded_plugins().mu);
  loaded_plugins().probed.insert(key);
}

}  // namespace

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read the file: " + std::strerror(errno));
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("SHA-256 is unavailable");
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ConfigError(path + ": cannot read the file");
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &length);
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string loaded_plugin_sha256(const std::string& path) {
  std::lock_guard<std::mutex> l(loaded_plugins().mu);
  const auto it = loaded_plugins().sha256_by_path.find(path);
  return it == loaded_plugins().sha256_by_path.end() ? std::string() : it->second;
}

ControllerFactory load_plugin(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": plugin file not found");
  const std::string sha256 = file_sha256(path);
  probe_in_worker(path, sha256);
  const ipbench_plugin* table = open_table(path);
  {
    std::lock_guard<std::mutex> l(loaded_plugins().mu);
    loaded_plugins().sha256_by_path[path] = sha256;
  }
  const bool v2_1 = IPBENCH_PLUGIN_HAS_FIELD(table, ipbench_plugin, capabilities);
  const bool reads_true_state = v2_1 && (table->capabilities & IPBENCH_CAPABILITY_READS_TRUE_STATE) != 0;
  auto library = std::make_shared<const PluginLibrary>(PluginLibrary{path, table, reads_true_state, v2_1});
  ControllerFactory f;
  f.name = table->name;
  f.description = table->description ? table->description : "";
  f.default_yaml = table->default_yaml ? table->default_yaml : "";
  f.default_source = path;
  f.capabilities.reads_true_state = reads_true_state;
  f.create = [library]() -> ControllerPtr {
    void* instance = library->table->create();
    if (!instance) return nullptr;  // the engine reports a factory that returned null
    try {
      return ControllerPtr(new PluginController(library, instance));
    } catch (...) {
      library->table->destroy(instance);
      throw;
    }
  };
  return f;
}

}  // namespace ipbench::host
