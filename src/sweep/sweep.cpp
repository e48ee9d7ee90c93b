#include "sweep/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <mgl2/mgl.h>

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "host/catalog.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "engine/controller_runs.hpp"
#include "plot/plot.hpp"
#include "stats/stats.hpp"
#include "sim/metric_descriptors.hpp"
#include "sweep_default_yaml.hpp"
#include "study/record.hpp"
#include "study/study.hpp"

namespace ipbench::sweep {
namespace fs = std::filesystem;
using nlohmann::json;
using sim::MetricId;

namespace {

std::string where(const std::string& file, const YAML::Node& n, const std::string& key) {
  return file + ":" + std::to_string(n.Mark().line + 1) + ": " + key;
}

// A YAML value as --set text: scalars as written, anything else in flow style.
std::string set_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

double as_number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    return used == text.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

// Shortest text that reads back as the same double (fmt's default).
std::string number_text(double v) { return fmt::format("{}", v); }

double number(const std::string& file, const YAML::Node& n, const std::string& key) {
  try {
    const double v = n.as<double>();
    if (std::isfinite(v)) return v;
  } catch (const YAML::Exception&) {
  }
  throw ConfigError(where(file, n, key) + ": expected a finite number, got '" + clip_for_message(set_text(n)) + "'");
}

Axis parse_axis(const std::string& file, const std::string& key, const YAML::Node& n) {
  Axis a{key, n.Mark().line + 1, {}, {}};
  const std::string k = "axes." + key;
  if (n.IsSequence()) {
    if (n.size() == 0) throw ConfigError(where(file, n, k) + ": expected at least one value");
    for (const auto& v : n) a.values.push_back(set_text(v));
  } else if (n.IsMap()) {
    static const std::set<std::string> known{"from", "to", "num", "log"};
    for (const auto& kv : n)
      if (!known.count(kv.first.Scalar()))
        throw ConfigError(where(file, kv.first, k + "." + kv.first.Scalar()) + ": unknown key; expected from, to, num, log");
    for (const char* need : {"from", "to", "num"})
      if (!n[need]) throw ConfigError(where(file, n, k) + ": a range needs from, to and num");
    const double from = number(file, n["from"], k + ".from"), to = number(file, n["to"], k + ".to");
    const double num_d = number(file, n["num"], k + ".num");
    if (num_d < 1 || num_d != std::floor(num_d) || num_d > 1e6)
      throw ConfigError(where(file, n["num"], k + ".num") + ": expected a whole number of points >= 1, got " + set_text(n["num"]));
    const int num = static_cast<int>(num_d);
    bool log = false;
    if (n["log"]) {
      try {
        log = n["log"].as<bool>();
      } catch (const YAML::Exception&) {
        throw ConfigError(where(file, n["log"], k + ".log") + ": expected true or false, got '" + clip_for_message(set_text(n["log"])) + "'");
      }
    }
    if (log && !(from > 0 && to > 0))
      throw ConfigError(where(file, n, k) + ": a log range needs from and to > 0, got " + number_text(from) + " and " +
                        number_text(to));
    for (int i = 0; i < num; ++i) {
      const double f = num == 1 ? 0.0 : static_cast<double>(i) / (num - 1);
      const double v = log ? std::exp(std::log(from) + f * (std::log(to) - std::log(from))) : from + f * (to - from);
      // The ends exactly as written, whatever the rounding in between.
      a.values.push_back(number_text(i == 0 ? from : (i == num - 1 ? to : v)));
    }
  } else {
    throw ConfigError(where(file, n, k) + ": expected a list of values or a range {from, to, num, log}");
  }
  for (const auto& v : a.values) a.numeric.push_back(as_number(v));
  return a;
}

SampledKey parse_sampled(const std::string& file, const std::string& key, const YAML::Node& n) {
  const std::string k = "samples.keys." + key;
  if (!n.IsMap()) throw ConfigError(where(file, n, k) + ": expected {distribution: uniform|loguniform|normal, ...}");
  SampledKey s{key, n.Mark().line + 1, "", 0, 1, 0, 1};
  if (!n["distribution"]) throw ConfigError(where(file, n, k) + ": expected a distribution: uniform, loguniform or normal");
  s.distribution = n["distribution"].Scalar();
  std::set<std::string> known{"distribution"};
  if (s.distribution == "uniform" || s.distribution == "loguniform") {
    known.insert({"low", "high"});
    if (!n["low"] || !n["high"]) throw ConfigError(where(file, n, k) + ": " + s.distribution + " needs low and high");
    s.low = number(file, n["low"], k + ".low");
    s.high = number(file, n["high"], k + ".high");
    if (!(s.low < s.high)) throw ConfigError(where(file, n, k) + ": expected low < high");
    if (s.distribution == "loguniform" && !(s.low > 0))
      throw ConfigError(where(file, n["low"], k + ".low") + ": loguniform needs low > 0, got " + number_text(s.low));
  } else if (s.distribution == "normal") {
    known.insert({"mean", "std"});
    if (!n["mean"] || !n["std"]) throw ConfigError(where(file, n, k) + ": normal needs mean and std");
    s.mean = number(file, n["mean"], k + ".mean");
    s.std = number(file, n["std"], k + ".std");
    if (!(s.std > 0)) throw ConfigError(where(file, n["std"], k + ".std") + ": expected a std > 0");
  } else {
    throw ConfigError(where(file, n["distribution"], k + ".distribution") + ": expected uniform, loguniform or normal, got '" +
                      clip_for_message(s.distribution) + "'");
  }
  for (const auto& kv : n)
    if (!known.count(kv.first.Scalar()))
      throw ConfigError(where(file, kv.first, k + "." + kv.first.Scalar()) + ": unknown key for a " + s.distribution +
                        " distribution");
  return s;
}

// A uniform double in [0, 1) from 53 random bits: the same on every platform (std's distributions are not).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double draw(const SampledKey& s, double u) {
  if (s.distribution == "uniform") return s.low + u * (s.high - s.low);
  if (s.distribution == "loguniform") return std::exp(std::log(s.low) + u * (std::log(s.high) - std::log(s.low)));
  // normal: the quantile function, so that Latin-hypercube strata map to equal-probability slices.
  const double p = std::clamp(u, 1e-12, 1.0 - 1e-12);
  return s.mean + s.std * std::sqrt(2.0) * boost::math::erf_inv(2.0 * p - 1.0);
}

// count x keys unit draws: independent, or one per stratum [i/count, (i+1)/count) per key in a random order.
std::vector<std::vector<double>> unit_samples(int count, std::size_t keys, std::uint64_t seed, const std::string& method) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> u(static_cast<std::size_t>(count), std::vector<double>(keys));
  if (method == "random") {
    for (auto& row : u)
      for (auto& v : row) v = unit(rng);
    return u;
  }
  for (std::size_t k = 0; k < keys; ++k) {
    std::vector<int> strata(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) strata[static_cast<std::size_t>(i)] = i;
    for (int i = count - 1; i > 0; --i) std::swap(strata[static_cast<std::size_t>(i)], strata[rng() % static_cast<std::uint64_t>(i + 1)]);
    for (int i = 0; i < count; ++i)
      u[static_cast<std::size_t>(i)][k] = (strata[static_cast<std::size_t>(i)] + unit(rng)) / count;
  }
  return u;
}

}  // namespace

SweepSpec load_sweep(const std::string& path) {
  SweepSpec s;
  s.file = path;
  const YAML::Node root = load_yaml_file(path);
  if (!root.IsMap()) throw ConfigError(path + ":1: expected a mapping (base_scenario, axes, ...)");
  auto source = std::make_shared<ConfigSource>();
  source->file = path;
  auto dsource = std::make_shared<ConfigSource>();
  dsource->file = "src/sweep/default.yaml";
  ConfigBlock b(root, source, "", load_yaml_string(sweep_default_yaml, "src/sweep/default.yaml"), dsource);
  if (!b.user_has("base_scenario")) throw ConfigError(path + ": base_scenario: expected the path of a scenario file");
  const fs::path dir = fs::path(path).parent_path();
  const std::string base = b.get_string("base_scenario");
  s.base_scenario = fs::path(base).is_absolute() ? base : (dir / base).lexically_normal().string();
  if (b.user_has("preset")) s.preset = b.get_string("preset", std::vector<std::string>{"paper", "ctms", "ip02"});
  else b.raw("preset");
  s.controllers = b.get_string_list("controllers", {});
  if (b.user_has("seeds")) {
    const YAML::Node n = b.raw("seeds");
    if (!n.IsSequence() || n.size() == 0) throw ConfigError(b.where("seeds") + ": expected a list of seeds, e.g. [1, 2, 3]");
    for (const auto& v : n) {
      try {
        const long long seed = v.as<long long>();
        if (seed < 0) throw YAML::Exception(v.Mark(), "negative");
        s.seeds.push_back(static_cast<std::uint64_t>(seed));
      } catch (const YAML::Exception&) {
        throw ConfigError(where(path, v, "seeds") + ": expected whole numbers >= 0, got '" + clip_for_message(set_text(v)) + "'");
      }
    }
  } else {
    b.raw("seeds");
  }
  s.sets = b.get_string_list("set", {});
  const YAML::Node axes = b.raw("axes");
  if (axes.IsDefined() && !axes.IsNull()) {
    if (!axes.IsMap()) throw ConfigError(b.where("axes") + ": expected a mapping KEY: values");
    for (const auto& kv : axes) s.axes.push_back(parse_axis(path, kv.first.Scalar(), kv.second));
  }
  ConfigBlock samples = b.child("samples");
  s.sample_count = samples.get_int("count", Range::closed(0, 1e7));
  s.sample_seed = static_cast<std::uint64_t>(samples.get_int("seed", Range::closed(0, 2147483647)));
  s.sample_method = samples.get_string("method", std::vector<std::string>{"random", "latin_hypercube"});
  const YAML::Node keys = samples.raw("keys");
  if (keys.IsDefined() && !keys.IsNull()) {
    if (!keys.IsMap()) throw ConfigError(samples.where("keys") + ": expected a mapping KEY: {distribution, ...}");
    for (const auto& kv : keys) s.sampled.push_back(parse_sampled(path, kv.first.Scalar(), kv.second));
  }
  samples.finish();
  if (s.sample_count > 0 && s.sampled.empty())
    throw ConfigError(samples.where("count") + ": samples need keys to draw (samples.keys)");
  if (s.sample_count == 0 && !s.sampled.empty())
    throw ConfigError(samples.where("keys") + ": sampled keys need samples.count >= 1");
  std::set<std::string> seen;
  for (const auto& a : s.axes)
    if (!seen.insert(a.key).second) throw ConfigError(path + ": axes." + a.key + ": swept twice");
  for (const auto& k : s.sampled)
    if (!seen.insert(k.key).second) throw ConfigError(path + ": samples.keys." + k.key + ": also an axis");
  ConfigBlock summary = b.child("summary");
  s.summary_metrics = summary.get_string_list("metrics", {});
  const YAML::Node q = summary.value("quantiles");
  if (!q.IsSequence()) summary.fail("quantiles", "a list of numbers in [0, 1]");
  for (const auto& v : q) {
    double x = std::nan("");
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!(x >= 0 && x <= 1)) summary.fail("quantiles", "a list of numbers in [0, 1]");
    s.quantiles.push_back(x);
  }
  summary.finish();
  ConfigBlock plot = b.child("plot");
  s.plot_metric = plot.get_string("metric");
  plot.finish();
  b.finish();
  YAML::Node resolved = YAML::Clone(b.resolved());
  // What the resolver cannot echo itself: the expanded axes and the sampled keys as read.
  YAML::Node ax(YAML::NodeType::Map);
  for (const auto& a : s.axes) {
    YAML::Node vals(YAML::NodeType::Sequence);
    for (const auto& v : a.values) vals.push_back(v);
    ax[a.key] = vals;
  }
  resolved["axes"] = ax;
  // As written (relative to the sweep file): the resolved sweep must not depend on how its path was given.
  resolved["base_scenario"] = base;
  if (keys.IsDefined()) resolved["samples"]["keys"] = YAML::Clone(keys);
  resolved["seeds"] = YAML::Node(YAML::NodeType::Sequence);
  for (auto seed : s.seeds) resolved["seeds"].push_back(seed);
  s.resolved_yaml = outputs::yaml_text(resolved);
  return s;
}

std::string SweepPlan::Item::id() const { return fmt::format("{}/{}/{}", point, controller, seed); }

SweepPlan make_plan(SweepSpec spec) {
  SweepPlan plan;
  plan.spec = std::move(spec);
  const SweepSpec& s = plan.spec;
  for (const auto& a : s.axes) plan.keys.push_back(a.key);
  for (const auto& k : s.sampled) plan.keys.push_back(k.key);
  // The grid: the first axis varies slowest.
  std::vector<Point> grid{Point{}};
  for (const auto& a : s.axes) {
    std::vector<Point> next;
    for (const Point& p : grid)
      for (std::size_t i = 0; i < a.values.size(); ++i) {
        Point q = p;
        q.values.push_back(a.values[i]);
        q.numeric.push_back(a.numeric[i]);
        next.push_back(std::move(q));
      }
    grid = std::move(next);
  }
  if (s.sample_count > 0) {
    const auto u = unit_samples(s.sample_count, s.sampled.size(), s.sample_seed, s.sample_method);
    for (const Point& g : grid)
      for (const auto& row : u) {
        Point q = g;
        for (std::size_t k = 0; k < s.sampled.size(); ++k) {
          const double v = draw(s.sampled[k], row[k]);
          q.values.push_back(number_text(v));
          q.numeric.push_back(v);
        }
        plan.points.push_back(std::move(q));
      }
  } else {
    plan.points = std::move(grid);
  }
  // The base scenario decides the default controllers and seed.
  if (plan.spec.controllers.empty() || plan.spec.seeds.empty()) {
    sim::ScenarioOverrides o;
    o.preset = plan.spec.preset;
    o.set = plan.spec.sets;
    const sim::Scenario base = sim::load_scenario(plan.spec.base_scenario, o);
    if (plan.spec.controllers.empty())
      for (const auto& c : base.controllers) plan.spec.controllers.push_back(c.name);
    if (plan.spec.seeds.empty()) plan.spec.seeds.push_back(base.seed);
  }
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    for (const auto& c : plan.spec.controllers)
      for (auto seed : plan.spec.seeds) plan.items.push_back({p, c, seed});
  return plan;
}

std::vector<std::string> item_sets(const SweepPlan& plan, const SweepPlan::Item& item) {
  std::vector<std::string> sets = plan.spec.sets;
  for (std::size_t k = 0; k < plan.keys.size(); ++k) sets.push_back(plan.keys[k] + "=" + plan.points[item.point].values[k]);
  sets.push_back("seed=" + std::to_string(item.seed));
  return sets;
}

sim::ScenarioOverrides item_overrides(const SweepPlan& plan, const SweepPlan::Item& item) {
  sim::ScenarioOverrides o;
  o.preset = plan.spec.preset;
  o.set = item_sets(plan, item);
  o.controllers = {item.controller};
  return o;
}

// A metric's key in metrics.json and runs.json.
std::string key(MetricId id) { return std::string(sim::metric(id).name); }

// One run: the controller configured and run on the item's scenario. Bad values met only here (a sampled mass
// below 0, a design that fails at this point) are this run's failure, not bad input: the sweep goes on.
namespace {

// The experiment a worker prepared for its last item: items of the same point and controller (the seeds) differ
// only in the scenario's seed, so they share its MuJoCo model and configured controller (reset by each run)
// instead of loading and designing again. One per thread: workers are processes or threads.
struct PreparedPoint {
  std::vector<std::string> key;  ///< base scenario, preset, controller, plugins and the item's --set list but its seed
  std::unique_ptr<engine::Experiment> experiment;
};
thread_local PreparedPoint t_prepared;

}  // namespace

json run_item(const SweepPlan& plan, const SweepPlan::Item& item, const std::vector<std::string>& plugins) {
  try {
    PreparedPoint& p = t_prepared;
    const sim::ScenarioOverrides overrides = item_overrides(plan, item);
    std::vector<std::string> key{plan.spec.base_scenario, plan.spec.preset.value_or(""), item.controller};
    key.insert(key.end(), plugins.begin(), plugins.end());
    key.emplace_back("--set");
    key.insert(key.end(), overrides.set.begin(), overrides.set.end() - 1);  // the last one is seed=
    if (!p.experiment || p.key != key) {
      p.experiment.reset();  // a failed load below leaves nothing behind
      p.key.clear();
      p.experiment = std::make_unique<engine::Experiment>(host::load_experiment(plan.spec.base_scenario, overrides, plugins));
      p.key = std::move(key);
    }
    engine::Experiment& ex = *p.experiment;
    const sim::Scenario scenario = sim::load_scenario(plan.spec.base_scenario, overrides);  // this item's seed
    const sim::RunResult r = engine::Experiment::run(*ex.controller(0).controller, scenario, ex.model());
    return outputs::controller_metrics_json(r, ex.controller(0).entry.type);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return {{key(MetricId::failed), true}, {key(MetricId::failure_reason), "invalid_point"}, {key(MetricId::failure_detail), e.what()}};
  }
}

// Every key, value and controller is checked before anything runs or is written, so a typo is exit 2 naming the
// sweep file's line and key, not a sweep of failed runs: each swept key alone at its first and last value (a
// scenario key with the plant loaded; a controller's key configured for that controller), then the first and last
// points whole, configured for every controller. Controllers are configured in workers here too: a plugin that
// crashes in configure() costs its runs, not this process. Each shard repeats the check, so it is kept small.
void check_plan(const SweepPlan& plan, const std::vector<std::string>& plugins, engine::Isolation isolation) {
  if (plan.points.empty()) return;
  const SweepSpec& s = plan.spec;
  auto load = [&](const std::vector<std::string>& sets, const std::vector<std::string>& controllers) {
    sim::ScenarioOverrides o;
    o.preset = s.preset;
    o.set = sets;
    o.controllers = controllers.empty() ? std::vector<std::string>{s.controllers.front()} : controllers;
    const engine::Experiment ex = host::load_experiment(s.base_scenario, o, plugins, engine::ConfigureWhen::later);
    if (controllers.empty()) return;
    (void)engine::configure_contained(ex, ex.scenario().controllers, {.jobs = 1}, engine::isolation_for(ex.scenario(), isolation));
  };
  auto checked = [&](const std::string& where_prefix, const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      throw ConfigError(where_prefix + ": " + e.what());
    }
  };
  checked(s.file + ": set", [&] { load(s.sets, {}); });
  for (std::size_t k = 0; k < plan.keys.size(); ++k) {
    const bool axis = k < s.axes.size();
    const int line = axis ? s.axes[k].line : s.sampled[k - s.axes.size()].line;
    const std::string prefix = s.file + ":" + std::to_string(line) + ": " + (axis ? "axes." : "samples.keys.") + plan.keys[k];
    // controllers.NAME.KEY: configure NAME (when the sweep runs it); any other key: the scenario and its plant.
    std::vector<std::string> configure;
    if (plan.keys[k].rfind("controllers.", 0) == 0) {
      const std::string rest = plan.keys[k].substr(12), name = rest.substr(0, rest.find('.'));
      if (std::find(s.controllers.begin(), s.controllers.end(), name) != s.controllers.end()) configure = {name};
    }
    for (std::size_t p : {std::size_t{0}, plan.points.size() - 1}) {
      std::vector<std::string> sets = s.sets;
      sets.push_back(plan.keys[k] + "=" + plan.points[p].values[k]);
      checked(prefix, [&] { load(sets, configure); });
    }
  }
  for (std::size_t p : {std::size_t{0}, plan.points.size() - 1})
    checked(s.file + ": point " + std::to_string(p) + " (controllers " + fmt::format("{}", fmt::join(s.controllers, ", ")) + ")",
            [&] { load(item_sets(plan, {p, s.controllers.front(), s.seeds.front()}), s.controllers); });
}

namespace {

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float()) return number_text(v.get<double>());
  if (v.is_number()) return v.dump();
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// runs.csv's metric columns: the tabular metrics, in the descriptors' order.
const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c;
    for (const sim::MetricDescriptor& d : sim::metric_descriptors())
      if (d.tabular) c.emplace_back(d.name);
    return c;
  }();
  return cols;
}

std::string quantile_name(double q) { return fmt::format("q{}", q); }

struct Outputs {
  std::string runs_csv, runs_json, summary_csv;
  std::vector<std::pair<std::string, std::string>> figures;  // file, PNG bytes
};

std::string png(mglGraph& gr) { return plot::png_from_rgb(gr.GetRGB(), gr.GetWidth(), gr.GetHeight()); }

// MathGL reads '_' as a TeX subscript: keys and metric names are shown with spaces.
std::string plain(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// Per controller and point: pass rate with its Wilson interval, and the metrics' mean and quantiles over the runs
// that did not fail. Point "all": every point together.
struct Summary {
  int runs = 0, passed = 0;
  std::map<std::string, std::vector<double>> values;  // metric -> sorted values of passed runs
};

void add_to(Summary& s, const json& m, const std::vector<std::string>& metrics) {
  ++s.runs;
  if (m.value(key(MetricId::failed), false)) return;
  ++s.passed;
  for (const auto& k : metrics) {
    const auto it = m.find(k);
    if (it != m.end() && it->is_number()) s.values[k].push_back(it->get<double>());
  }
}

void draw_figures(const SweepPlan& plan, const std::map<std::string, std::vector<Summary>>& by_controller,
                  Outputs& out) {
  const SweepSpec& s = plan.spec;
  const std::string metric = s.plot_metric;
  const bool one_axis = s.axes.size() == 1 && s.sample_count == 0;
  const bool two_axes = s.axes.size() == 2 && s.sample_count == 0;
  auto numeric_axis = [](const Axis& a) {
    return std::all_of(a.numeric.begin(), a.numeric.end(), [](double v) { return std::isfinite(v); });
  };
  auto stat = [&](const Summary& sm, double q) {
    const auto it = sm.values.find(metric);
    return it == sm.values.end() ? std::nan("") : stats::quantile(it->second, q);
  };
  const double q_lo = s.quantiles.empty() ? 0.0 : *std::min_element(s.quantiles.begin(), s.quantiles.end());
  const double q_hi = s.quantiles.empty() ? 1.0 : *std::max_element(s.quantiles.begin(), s.quantiles.end());
  if (one_axis && numeric_axis(s.axes[0])) {
    const Axis& a = s.axes[0];
    const bool logx = a.numeric.size() > 2 && a.numeric.front() > 0 &&
                      std::abs(a.numeric[1] / a.numeric[0] - a.numeric[2] / a.numeric[1]) < 1e-6 &&
                      std::abs(a.numeric[1] - a.numeric[0] - (a.numeric[2] - a.numeric[1])) > 1e-12;
    for (int figure = 0; figure < 2; ++figure) {
      mglGraph gr(0, 1200, 700);
      std::vector<plot::Series> series;
      std::size_t ci = 0;
      for (const auto& c : s.controllers) {
        const std::vector<Summary>& points = by_controller.at(c);
        const std::string color = plot::plot_color(ci++);
        plot::Series mid{{}, {}, c, color + "-o"}, lo{{}, {}, "", color + "|"}, hi{{}, {}, "", color + "|"};
        for (std::size_t p = 0; p < points.size(); ++p) {
          const double x = a.numeric[p];
          if (figure == 0) {
            mid.x.push_back(x), mid.y.push_back(stat(points[p], 0.5));
            lo.x.push_back(x), lo.y.push_back(stat(points[p], q_lo));
            hi.x.push_back(x), hi.y.push_back(stat(points[p], q_hi));
          } else {
            const auto [l, h] = stats::wilson_interval(points[p].passed, points[p].runs);
            mid.x.push_back(x), mid.y.push_back(points[p].runs ? double(points[p].passed) / points[p].runs : std::nan(""));
            lo.x.push_back(x), lo.y.push_back(l);
            hi.x.push_back(x), hi.y.push_back(h);
          }
        }
        series.push_back(std::move(mid));
        series.push_back(std::move(lo));
        series.push_back(std::move(hi));
      }
      const std::string title = figure == 0 ? fmt::format("median, dashed: q{} and q{}", q_lo, q_hi)
                                            : std::string("pass rate, dashed: Wilson 95 % interval");
      plot::panel(gr, series, title, plain(a.key), figure == 0 ? plain(metric) : "share of runs that did not fail", true,
                    logx, "", -1.4);
      out.figures.emplace_back(figure == 0 ? metric + ".png" : "pass_rate.png", png(gr));
    }
  } else if (two_axes && numeric_axis(s.axes[0]) && numeric_axis(s.axes[1])) {
    const Axis &ax = s.axes[0], &ay = s.axes[1];
    const int n = static_cast<int>(by_controller.size());
    const int cols = std::min(n, 3), rows = (n + cols - 1) / cols;
    mglGraph gr(0, 760 * cols, 620 * rows);
    int k = 0;
    for (const auto& c : s.controllers) {
      const std::vector<Summary>& points = by_controller.at(c);
      // Tile k's inner box, in picture fractions: room left and below for the labels, right for the colour bar.
      const double cx = static_cast<double>(k % cols) / cols, cy = 1.0 - static_cast<double>(k / cols + 1) / rows;
      ++k;
      gr.InPlot(cx + 0.14 / cols, cx + 0.78 / cols, cy + 0.2 / rows, cy + 0.86 / rows, false);
      mglData z(static_cast<long>(ax.values.size()), static_cast<long>(ay.values.size()));
      double z0 = INFINITY, z1 = -INFINITY;
      for (std::size_t i = 0; i < ax.values.size(); ++i)
        for (std::size_t j = 0; j < ay.values.size(); ++j) {
          const double v = stat(points[i * ay.values.size() + j], 0.5);
          z.a[i + ax.values.size() * j] = std::isfinite(v) ? v : NAN;
          if (std::isfinite(v)) z0 = std::min(z0, v), z1 = std::max(z1, v);
        }
      if (!std::isfinite(z0)) z0 = 0, z1 = 1;
      if (z1 - z0 < 1e-12) z1 = z0 + 1e-12;
      gr.SetRanges(ax.numeric.front(), ax.numeric.back(), ay.numeric.front(), ay.numeric.back());
      gr.SetRange('c', z0, z1);
      gr.Puts(mglPoint(0.5, 1.1), plain(c + ": median " + metric).c_str(), ":aC", -1.0);
      gr.Dens(z, "BbcyrR");
      gr.Colorbar("BbcyrR>");
      gr.Axis();
      gr.Label('x', plain(ax.key).c_str(), 0);
      gr.Label('y', plain(ay.key).c_str(), 0);
    }
    out.figures.emplace_back(metric + "_heatmap.png", png(gr));
  }
}

Outputs build_outputs(const SweepPlan& plan, const std::map<std::string, json>& results, const std::vector<std::string>& plugins,
                      bool figures) {
  const SweepSpec& s = plan.spec;
  Outputs out;
  // runs.csv: one row per run, long form.
  std::string csv = "point";
  for (const auto& k : plan.keys) csv += "," + csv_cell(json(k));
  csv += ",controller,seed";
  for (const auto& m : metric_columns()) csv += "," + m;
  csv += "\n";
  json runs = json::array();
  std::map<std::string, std::vector<Summary>> by_controller;
  std::map<std::string, Summary> overall;
  for (const auto& c : s.controllers) by_controller[c].resize(plan.points.size());
  for (const auto& item : plan.items) {
    const json& m = results.at(item.id());
    const Point& p = plan.points[item.point];
    csv += std::to_string(item.point);
    for (const auto& v : p.values) csv += "," + csv_cell(json(v));
    csv += "," + item.controller + "," + std::to_string(item.seed);
    for (const auto& col : metric_columns()) csv += "," + csv_cell(m.contains(col) ? m[col] : json(nullptr));
    csv += "\n";
    json values = json::object();
    for (std::size_t k = 0; k < plan.keys.size(); ++k)
      values[plan.keys[k]] = std::isfinite(p.numeric[k]) ? json(p.numeric[k]) : json(p.values[k]);
    runs.push_back({{"point", item.point}, {"values", values}, {"controller", item.controller}, {"seed", item.seed},
                    {"metrics", m}});
    add_to(by_controller[item.controller][item.point], m, s.summary_metrics);
    add_to(overall[item.controller], m, s.summary_metrics);
  }
  for (auto& [c, points] : by_controller)
    for (auto& sm : points)
      for (auto& [k, v] : sm.values) std::sort(v.begin(), v.end());
  for (auto& [c, sm] : overall)
    for (auto& [k, v] : sm.values) std::sort(v.begin(), v.end());
  out.runs_csv = csv;

  // summary.csv
  std::string sum = "point";
  for (const auto& k : plan.keys) sum += "," + csv_cell(json(k));
  sum += ",controller,runs,passed,pass_rate,pass_rate_wilson95_low,pass_rate_wilson95_high";
  for (const auto& m : s.summary_metrics) {
    sum += "," + m + "_mean";
    for (double q : s.quantiles) sum += "," + m + "_" + quantile_name(q);
  }
  sum += "\n";
  auto row = [&](const std::string& point, const std::vector<std::string>& values, const std::string& c, const Summary& sm) {
    std::string r = point;
    for (const auto& v : values) r += "," + csv_cell(json(v));
    const auto [lo, hi] = stats::wilson_interval(sm.passed, sm.runs);
    r += fmt::format(",{},{},{},{},{},{}", c, sm.runs, sm.passed,
                     sm.runs ? number_text(double(sm.passed) / sm.runs) : std::string(), number_text(lo), number_text(hi));
    for (const auto& m : s.summary_metrics) {
      const auto it = sm.values.find(m);
      const std::vector<double> none;
      const std::vector<double>& v = it == sm.values.end() ? none : it->second;
      double mean = 0;
      for (double x : v) mean += x;
      r += "," + (v.empty() ? std::string() : number_text(mean / v.size()));
      for (double q : s.quantiles) r += "," + (v.empty() ? std::string() : number_text(stats::quantile(v, q)));
    }
    return r + "\n";
  };
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    for (const auto& c : s.controllers) sum += row(std::to_string(p), plan.points[p].values, c, by_controller[c][p]);
  for (const auto& c : s.controllers)
    sum += row("all", std::vector<std::string>(plan.keys.size(), ""), c, overall[c]);
  out.summary_csv = sum;

  json points = json::array();
  for (const auto& p : plan.points) {
    json v = json::object();
    for (std::size_t k = 0; k < plan.keys.size(); ++k)
      v[plan.keys[k]] = std::isfinite(p.numeric[k]) ? json(p.numeric[k]) : json(p.values[k]);
    points.push_back(v);
  }
  json doc = {{"sweep_file", s.file},
              {"sweep", outputs::yaml_json(YAML::Load(s.resolved_yaml))},
              {"keys", plan.keys},
              {"controllers", s.controllers},
              {"seeds", s.seeds},
              {"plugins", plugins},
              {"points", points},
              {"runs", runs},
              {"provenance", outputs::provenance_json()}};
  doc["provenance"]["plugins"] = plugin_fingerprints(plan, plugins);
  std::vector<std::string> words{"ipbench", "sweep", s.file};
  for (const auto& p : plugins) words.insert(words.end(), {"--plugin", p});
  if (!figures) words.emplace_back("--no-figures");
  doc["provenance"]["command"] = outputs::shell_line(words);
  out.runs_json = doc.dump(1) + "\n";
  if (figures) draw_figures(plan, by_controller, out);
  return out;
}

}  // namespace

void write_outputs(const SweepPlan& plan, const std::map<std::string, json>& results, const SweepOptions& o,
                   outputs::OutputFolder& folder, std::ostream& log) {
  const Outputs out = build_outputs(plan, results, o.plugins, o.figures);
  folder.write("runs.csv", out.runs_csv);
  folder.write("runs.json", out.runs_json);
  folder.write("summary.csv", out.summary_csv);
  folder.write("resolved_sweep.yaml", "# Resolved from " + plan.spec.file + " by ipbench sweep: every default filled in.\n" +
                                          plan.spec.resolved_yaml);
  for (const auto& [name, bytes] : out.figures) folder.write(name, bytes);
  folder.commit();
  log << "wrote " << (fs::path(o.out_dir) / "runs.csv").string() << " (" << plan.items.size() << " runs)\n";
}

std::string default_out(const SweepOptions& o) {
  return o.out_dir.empty() ? (fs::path("results") / "sweeps" / fs::path(o.sweep_path).stem()).string() : o.out_dir;
}

bool any_fault(const std::map<std::string, json>& results, std::ostream& log) {
  return study::report_faults(results, "sweep", log);
}

json plugin_fingerprints(const SweepPlan& plan, const std::vector<std::string>& plugins) {
  if (plan.items.empty()) return json::object();
  // The base scenario as the first item loads it: its `plugins:` and the command line's.
  const sim::Scenario s = sim::load_scenario(plan.spec.base_scenario, item_overrides(plan, plan.items.front()));
  return host::plugin_fingerprints(host::scenario_catalog(s, plugins));
}

study::StudyKey study_key(const SweepPlan& plan, const SweepOptions& o) {
  study::StudyKey key;
  key.kind = "sweep";
  key.spec = plan.spec.resolved_yaml;
  key.overrides = {{"plugins", o.plugins}, {"figures", o.figures}};
  key.plugins = plugin_fingerprints(plan, o.plugins);
  key.source = {{"sweep_file", fs::absolute(o.sweep_path).lexically_normal().string()}};
  return key;
}

std::vector<std::string> item_ids(const SweepPlan& plan) {
  std::vector<std::string> ids;
  for (const auto& it : plan.items) ids.push_back(it.id());
  return ids;
}

}  // namespace ipbench::sweep
