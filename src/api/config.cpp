#include "api/config.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <map>
#include <sstream>
#include <unordered_map>

namespace ipbench {

namespace {

// A key as messages spell it: dotted names, list indices, "<top>"; never spaces.
bool looks_like_key(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']' || c == '<' ||
          c == '>' || c == '-'))
      return false;
  return true;
}

}  // namespace

std::string clip_for_message(const std::string& value) {
  std::string out;
  std::size_t shown = 0;
  for (const char c : value) {
    if (shown == config_limits::kMaxEchoChars) return out + "...";
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) out += "?";
    else out += c;
    ++shown;
  }
  return out;
}

// Messages are "FILE:LINE: KEY: what", "FILE: KEY: what", "FILE:LINE: what" or "--set KEY: what".
ConfigError::ConfigError(const std::string& message) : std::runtime_error(message) {
  const std::size_t head_end = message.find(": ");
  if (head_end == std::string::npos) return;
  const std::string head = message.substr(0, head_end);
  const std::size_t rest_end = message.find(": ", head_end + 2);
  const std::string next = rest_end == std::string::npos ? std::string() : message.substr(head_end + 2, rest_end - head_end - 2);
  if (head.rfind("--set ", 0) == 0) {
    key_ = head.substr(6);
    return;
  }
  file_ = head;
  const std::size_t colon = head.rfind(':');
  if (colon != std::string::npos && colon + 1 < head.size() && head.size() - colon - 1 <= 9 &&
      head.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    file_ = head.substr(0, colon);
    line_ = std::stoi(head.substr(colon + 1));
  }
  if (looks_like_key(next)) key_ = next;
}
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// Const lookup: yaml-cpp's non-const operator[] would create the key.
// A missing key yields a valid Undefined node instead of yaml-cpp's invalid "zombie", whose Type() throws.
YAML::Node cget(const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || !n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node v = n[key];
  return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string range_text(const Range& r) {
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi) return "in [" + number_text(r.min) + ", " + number_text(r.max) + "]";
  if (lo) return std::string(r.min_exclusive ? "> " : ">= ") + number_text(r.min);
  if (hi) return "<= " + number_text(r.max);
  return "";
}

// "a number > 0"; with finite: "a finite number > 0" (for an infinity the range would otherwise take).
std::string number_expected(const Range& r, bool finite = false) {
  const std::string text = range_text(r);
  return std::string(finite ? "a finite number" : "a number") + (text.empty() ? "" : " " + text);
}

// The first key of a mapping that appears twice, anywhere below `n`: yaml-cpp keeps both entries (lookups see
// the first, iteration both), so a repeated key would otherwise be accepted with one of its values ignored.
struct DuplicateKey {
  std::string key;  // dotted path, e.g. plant.cart_mass_kg or disturbances[0].start_s
  YAML::Mark first, again;
};

std::optional<DuplicateKey> find_duplicate_key(const YAML::Node& n, const std::string& path) {
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) continue;
      const std::string key = kv.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      const auto [it, inserted] = seen.emplace(key, kv.first.Mark());
      if (!inserted) return DuplicateKey{sub, it->second, kv.first.Mark()};
      if (auto d = find_duplicate_key(kv.second, sub)) return d;
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      if (auto d = find_duplicate_key(n[i], path + "[" + std::to_string(i) + "]")) return d;
  }
  return std::nullopt;
}

YAML::Node matrix_to_yaml(const Eigen::MatrixXd& m) {
  YAML::Node out;
  if (m.rows() == 1 && m.cols() == 1) return YAML::Node(m(0, 0));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    YAML::Node row;
    row.SetStyle(YAML::EmitterStyle::Flow);
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

}  // namespace

ConfigBlock::ConfigBlock(YAML::Node node, std::shared_ptr<const ConfigSource> source, std::string path,
                         YAML::Node defaults, std::shared_ptr<const ConfigSource> defaults_source)
    : node_(node.IsDefined() ? node : YAML::Node(YAML::NodeType::Undefined)),
      defaults_(defaults.IsDefined() ? defaults : YAML::Node(YAML::NodeType::Undefined)), source_(std::move(source)), defaults_source_(std::move(defaults_source)),
      path_(std::move(path)), resolved_(YAML::NodeType::Map) {
  if (!source_) source_ = std::make_shared<ConfigSource>();
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    const auto mark = node_.Mark();
    throw ConfigError(source_->file + ":" + std::to_string(mark.line + 1) + ": " + (path_.empty() ? "<top>" : path_) +
                      ": expected a mapping of keys, got a " + (node_.IsSequence() ? "list" : "scalar"));
  }
}

std::string ConfigBlock::full_key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

namespace {
bool is_element_map(const YAML::Node& map, std::size_t size);
void merge_elements(YAML::Node list, const YAML::Node& over);
bool has_element_override(const YAML::Node& base, const YAML::Node& over);
}  // namespace

YAML::Node ConfigBlock::lookup(const std::string& key, bool* from_defaults) const {
  YAML::Node v = cget(node_, key);
  if (v.IsDefined()) {
    if (from_defaults) *from_defaults = false;
    // {diag: {2: 500}} over a default {diag: [...]}: element 2 of the default list (--set KEY.2=500).
    const YAML::Node d = cget(defaults_, key);
    if (v.IsMap() && d.IsDefined() && (d.IsMap() || d.IsSequence()) && has_element_override(d, v)) {
      YAML::Node merged = YAML::Clone(d);
      if (merged.IsMap()) deep_merge_yaml(merged, v);
      else merge_elements(merged, v);
      return merged;
    }
    return v;
  }
  v = cget(defaults_, key);
  // A null default is a computed one: absent here, the reader's fallback applies.
  if (v.IsDefined() && v.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  if (v.IsDefined() && from_defaults) *from_defaults = true;
  return v;
}

bool ConfigBlock::has(const std::string& key) const { return lookup(key, nullptr).IsDefined(); }

bool ConfigBlock::user_has(const std::string& key) const { return cget(node_, key).IsDefined(); }

void ConfigBlock::use_defaults(YAML::Node defaults, std::shared_ptr<const ConfigSource> defaults_source) {
  defaults_ = defaults.IsDefined() ? defaults : YAML::Node(YAML::NodeType::Undefined);
  defaults_source_ = std::move(defaults_source);
}

std::string ConfigBlock::where(const std::string& key) const {
  const std::string fk = full_key(key);
  if (source_->overridden_keys.count(fk)) return "--set " + fk;
  // An element set below the key (--set controllers.lqr.Q.diag.1=5, the dotted form tunables use) is the --set's.
  for (const auto& o : source_->overridden_keys)
    if (o.size() > fk.size() && o.compare(0, fk.size(), fk) == 0 && o[fk.size()] == '.') return "--set " + o;
  bool from_defaults = false;
  YAML::Node n = lookup(key, &from_defaults);
  const ConfigSource* src = from_defaults && defaults_source_ ? defaults_source_.get() : source_.get();
  YAML::Mark mark;
  if (n.IsDefined())
    mark = n.Mark();
  else if (node_.IsDefined())
    mark = node_.Mark();
  std::string loc = src->file.empty() ? std::string("<input>") : src->file;
  if (mark.line >= 0) loc += ":" + std::to_string(mark.line + 1);
  return loc + ": " + fk;
}

namespace {
std::string describe_node(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing (key missing)";
  if (n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + clip_for_message(n.Scalar()) + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  return "a mapping";
}
}  // namespace

std::string ConfigBlock::describe_value(const std::string& key) const { return describe_node(lookup(key, nullptr)); }

void ConfigBlock::fail(const std::string& key, const std::string& expected) const {
  throw ConfigError(where(key) + ": expected " + expected + ", got " + describe_value(key));
}

double ConfigBlock::parse_double(const std::string& key, const YAML::Node& n, const Range& range,
                                 const std::string& element) const {
  double v = 0.0;
  const std::string what = number_expected(range);
  // An element of a list or mapping (Q.diag[1]) is named, with its own value.
  const auto fail = [&](const std::string&, const std::string& expected) {
    if (element.empty()) this->fail(key, expected);
    std::string w = where(key);
    // An element set by itself (--set KEY.diag.1=...) is already named by its --set.
    if (w.rfind("--set ", 0) == 0 && w != "--set " + full_key(key))
      throw ConfigError(w + ": expected " + expected + ", got " + describe_node(n));
    // In a file, the element's own line: "FILE:LINE: KEY" -> "FILE:ELEMENT_LINE: KEY".
    const std::size_t head = w.rfind(": " + full_key(key));
    if (w.rfind("--set ", 0) != 0 && head != std::string::npos && n.Mark().line >= 0) {
      std::string file = w.substr(0, head);
      const std::size_t colon = file.rfind(':');
      if (colon != std::string::npos && file.find_first_not_of("0123456789", colon + 1) == std::string::npos)
        file.resize(colon);
      w = file + ":" + std::to_string(n.Mark().line + 1) + w.substr(head);
    }
    throw ConfigError(w + element + ": expected " + expected + ", got " + describe_node(n));
  };
  if (!n.IsScalar()) fail(key, what);
  const std::string& s = n.Scalar();
  // YAML's spellings of infinity and NaN (.inf, .Inf, .INF, +.inf, -.inf, .nan, .NaN, .NAN) and C's inf / nan.
  const bool yaml_inf = s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf" || s == "+.INF";
  const bool yaml_minus_inf = s == "-.inf" || s == "-.Inf" || s == "-.INF";
  const bool yaml_nan = s == ".nan" || s == ".NaN" || s == ".NAN";
  if (yaml_nan) fail(key, number_expected(range, true));
  if (yaml_inf || s == "inf") v = std::numeric_limits<double>::infinity();
  else if (yaml_minus_inf || s == "-inf") v = -std::numeric_limits<double>::infinity();
  else {
    try {
      size_t used = 0;
      v = std::stod(s, &used);
      if (used != s.size()) fail(key, what);
    } catch (const std::logic_error&) {
      fail(key, what);
    }
    if (std::isnan(v)) fail(key, number_expected(range, true));
    if (!std::isfinite(v)) fail(key, what);  // "infinity" and the like: not YAML
  }
  if (std::isinf(v) && !range.allow_infinite) fail(key, number_expected(range, true));
  const bool below = range.min_exclusive ? !(v > range.min) : !(v >= range.min);
  if (below || !(v <= range.max)) fail(key, what);
  return v;
}

double ConfigBlock::get_double(const std::string& key, const Range& range) {
  YAML::Node n = lookup(key, nullptr);
  if (!n.IsDefined()) fail(key, number_expected(range));
  read_.insert(key);
  const double v = parse_double(key, n, range);
  resolved_[key] = v;
  return v;
}

double ConfigBlock::get_double(const std::string& key, double fallback, const Range& range) {
  if (!has(key)) {
    read_.insert(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return get_double(key, range);
}

int ConfigBlock::get_int(const std::string& key, const Range& range) {
  if (!has(key)) fail(key, "an integer" + (range_text(range).empty() ? "" : " " + range_text(range)));
  return get_int(key, 0, range);
}

int ConfigBlock::get_int(const std::string& key, int fallback, const Range& range) {
  YAML::Node n = lookup(key, nullptr);
  read_.insert(key);
  if (!n.IsDefined()) {
    resolved_[key] = fallback;
    return fallback;
  }
  const std::string what = "an integer" + (range_text(range).empty() ? "" : " " + range_text(range));
  if (!n.IsScalar()) fail(key, what);
  long long v = 0;
  try {
    size_t used = 0;
    v = std::stoll(n.Scalar(), &used);
    if (used != n.Scalar().size()) fail(key, what);
  } catch (const std::logic_error&) {
    fail(key, what);
  }
  if (static_cast<double>(v) < range.min || static_cast<double>(v) > range.max ||
      (range.min_exclusive && static_cast<double>(v) == range.min) || v > std::numeric_limits<int>::max() ||
      v < std::numeric_limits<int>::min())
    fail(key, what);
  resolved_[key] = static_cast<int>(v);
  return static_cast<int>(v);
}

bool ConfigBlock::get_bool(const std::string& key, bool fallback) {
  YAML::Node n = lookup(key, nullptr);
  read_.insert(key);
  bool v = fallback;
  if (n.IsDefined()) {
    if (!n.IsScalar()) fail(key, "true or false");
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes") v = true;
    else if (s == "false" || s == "False" || s == "no") v = false;
    else fail(key, "true or false");
  }
  resolved_[key] = v;
  return v;
}

std::string ConfigBlock::get_string(const std::string& key, const std::vector<std::string>& allowed) {
  YAML::Node n = lookup(key, nullptr);
  const std::string what = allowed.empty() ? "a string" : "one of " + join(allowed);
  if (!n.IsDefined() || !n.IsScalar()) fail(key, what);
  read_.insert(key);
  const std::string v = n.Scalar();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) fail(key, what);
  resolved_[key] = v;
  return v;
}

std::string ConfigBlock::get_string(const std::string& key, const std::string& fallback,
                                    const std::vector<std::string>& allowed) {
  if (!has(key)) {
    read_.insert(key);
    resolved_[key] = fallback;
    return fallback;
  }
  return get_string(key, allowed);
}

std::vector<std::string> ConfigBlock::get_string_list(const std::string& key, const std::vector<std::string>& fallback,
                                                      const std::vector<std::string>& allowed) {
  YAML::Node n = lookup(key, nullptr);
  read_.insert(key);
  std::vector<std::string> out = fallback;
  const std::string what = "a list of " + (allowed.empty() ? std::string("strings") : join(allowed));
  if (n.IsDefined()) {
    if (!n.IsSequence()) fail(key, what);
    out.clear();
    for (const auto& item : n) {
      if (!item.IsScalar()) fail(key, what);
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), item.Scalar()) == allowed.end())
        throw ConfigError(where(key) + ": expected " + what + ", got '" + clip_for_message(item.Scalar()) + "'");
      out.push_back(item.Scalar());
    }
  }
  YAML::Node list(YAML::NodeType::Sequence);
  list.SetStyle(YAML::EmitterStyle::Flow);
  for (const auto& s : out) list.push_back(s);
  resolved_[key] = list;
  return out;
}

Eigen::MatrixXd ConfigBlock::get_matrix(const std::string& key, int rows, int cols) {
  YAML::Node n = lookup(key, nullptr);
  const std::string what = "a " + std::to_string(rows) + "x" + std::to_string(cols) +
                           " matrix (nested lists" + (rows == cols ? ", {diag: [...]}" : "") +
                           (rows == 1 || cols == 1 ? ", a flat list" : "") + (rows * cols == 1 ? ", a number" : "") +
                           ")";
  if (!n.IsDefined()) fail(key, what);
  read_.insert(key);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  // A weight or gain matrix has no use for infinite entries. A bad entry is named: Q.diag[1], K[0][2].
  const auto num = [&](const YAML::Node& x, const std::string& element) {
    return parse_double(key, x, Range::any_finite(), element);
  };
  const auto at = [](int i) { return "[" + std::to_string(i) + "]"; };
  if (n.IsScalar() && rows * cols == 1) {
    m(0, 0) = num(n, "");
  } else if (n.IsMap() && rows == cols && n.size() == 1 && cget(n, "diag").IsSequence() &&
             static_cast<int>(cget(n, "diag").size()) == rows) {
    const YAML::Node diag = cget(n, "diag");
    for (int i = 0; i < rows; ++i) m(i, i) = num(diag[i], ".diag" + at(i));
  } else if (n.IsSequence() && (rows == 1 || cols == 1) && static_cast<int>(n.size()) == rows * cols &&
             (n.size() == 0 || n[0].IsScalar())) {
    for (int i = 0; i < rows * cols; ++i) m(rows == 1 ? 0 : i, rows == 1 ? i : 0) = num(n[i], at(i));
  } else if (n.IsSequence() && static_cast<int>(n.size()) == rows) {
    for (int r = 0; r < rows; ++r) {
      if (!n[r].IsSequence() || static_cast<int>(n[r].size()) != cols) fail(key, what);
      for (int c = 0; c < cols; ++c) m(r, c) = num(n[r][c], at(r) + at(c));
    }
  } else {
    fail(key, what);
  }
  resolved_[key] = matrix_to_yaml(m);
  return m;
}

Eigen::MatrixXd ConfigBlock::get_matrix(const std::string& key, const Eigen::MatrixXd& fallback) {
  if (!has(key)) {
    read_.insert(key);
    resolved_[key] = matrix_to_yaml(fallback);
    return fallback;
  }
  return get_matrix(key, static_cast<int>(fallback.rows()), static_cast<int>(fallback.cols()));
}

ConfigBlock ConfigBlock::child(const std::string& key) {
  read_.insert(key);
  YAML::Node user = cget(node_, key);
  YAML::Node def = cget(defaults_, key);
  const YAML::Node& cu = user;
  if (cu.IsDefined() && !cu.IsNull() && !cu.IsMap()) fail(key, "a mapping of keys");
  ConfigBlock sub(user, source_, full_key(key), def, defaults_source_);
  // Share the child's resolved node so what it reads appears under this block's resolved().
  resolved_[key] = sub.resolved_;
  return sub;
}

std::vector<ConfigBlock> ConfigBlock::child_list(const std::string& key) {
  YAML::Node n = lookup(key, nullptr);
  read_.insert(key);
  std::vector<ConfigBlock> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "a list of mappings");
  YAML::Node list(YAML::NodeType::Sequence);
  resolved_[key] = list;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) {
      const auto mark = n[i].Mark();
      throw ConfigError(source_->file + ":" + std::to_string(mark.line + 1) + ": " + full_key(key) + "[" +
                        std::to_string(i) + "]: expected a mapping of keys");
    }
    out.emplace_back(n[i], source_, full_key(key) + "[" + std::to_string(i) + "]");
    list.push_back(out.back().resolved_);
  }
  return out;
}

YAML::Node ConfigBlock::raw(const std::string& key) {
  read_.insert(key);
  return lookup(key, nullptr);
}

YAML::Node ConfigBlock::value(const std::string& key) {
  read_.insert(key);
  const YAML::Node v = lookup(key, nullptr);
  if (v.IsDefined()) resolved_[key] = YAML::Clone(v);
  return v;
}

std::vector<std::string> ConfigBlock::default_keys() const {
  std::vector<std::string> keys;
  if (defaults_.IsMap())
    for (const auto& kv : defaults_) keys.push_back(kv.first.Scalar());
  return keys;
}

std::string ConfigBlock::yaml_text() const {
  YAML::Node merged(YAML::NodeType::Map);
  if (node_.IsMap())
    for (const auto& kv : node_) merged[kv.first.Scalar()] = kv.second;
  if (defaults_.IsMap())
    for (const auto& kv : defaults_)
      if (!user_has(kv.first.Scalar()) && !kv.second.IsNull()) merged[kv.first.Scalar()] = kv.second;
  YAML::Emitter out;
  out << merged;
  return out.c_str();
}

void ConfigBlock::finish() const {
  const YAML::Node& user = node_;
  if (!user.IsDefined() || !user.IsMap()) return;
  std::vector<std::string> known(read_.begin(), read_.end());
  for (const auto& kv : user) {
    const std::string key = kv.first.as<std::string>();
    if (!read_.count(key)) {
      const auto mark = kv.first.Mark();
      std::string loc = source_->overridden_keys.count(full_key(key))
                            ? "--set " + full_key(key)
                            : source_->file + ":" + std::to_string(mark.line + 1) + ": " + full_key(key);
      throw ConfigError(loc + ": unknown key; expected one of: " + (known.empty() ? "(no keys)" : join(known)));
    }
  }
}

namespace {

// Walks a YAML text's events before yaml-cpp builds its nodes, counting nodes as they are once aliases are
// expanded: every alias adds the size of the node it names. yaml-cpp shares an aliased node in the tree, but every
// walk over it (the duplicate-key check, Clone, the emitter, a reader) expands it, so nine nested aliases of nine
// ("billion laughs", under a kilobyte) would mean 10^9 nodes and minutes at 100 % CPU. Refused here instead, in
// milliseconds, naming the key where the count ran over.
class ShapeCheck : public YAML::EventHandler {
 public:
  // where(mark, key): the message head, "FILE:LINE: KEY" or "--set KEY".
  // input_limits: lists, mappings and strings are bounded too (config_limits).
  ShapeCheck(std::function<std::string(const YAML::Mark&, const std::string&)> where, bool input_limits)
      : where_(std::move(where)), input_limits_(input_limits) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 1, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = sizes_.find(anchor);
    leaf(mark, 0, it == sizes_.end() ? 1 : it->second, nullptr);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(mark, anchor, 1, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    bool at_key = true;       // a mapping: the next node is a key
    std::string key;          // a mapping: the key of the value being read
    std::size_t index = 0;    // a list: the element being read; a mapping: the entry
    YAML::anchor_t anchor = 0;
    std::uint64_t start = 0;  // nodes counted before this one
  };

  // The dotted key of the node being read ("<top>" at the top), in the form ConfigBlock's messages use.
  std::string path() const {
    std::string p;
    for (const auto& f : frames_) {
      if (f.map) {
        if (!f.at_key) p += (p.empty() ? "" : ".") + f.key;
      } else {
        p += "[" + std::to_string(f.index) + "]";
      }
    }
    return p.empty() ? "<top>" : p;
  }

  void fail(const YAML::Mark& mark, const std::string& expected, const std::string& got) const {
    throw ConfigError(where_(mark, path()) + ": expected " + expected + ", got " + got);
  }
  // A node begins: its list or mapping may be full.
  void begin(const YAML::Mark& mark) {
    if (!input_limits_ || frames_.empty()) return;
    const Frame& f = frames_.back();
    if (f.index < config_limits::kMaxListLength || (f.map && !f.at_key)) return;
    const std::string n = std::to_string(config_limits::kMaxListLength);
    if (f.map) fail(mark, "a mapping of at most " + n + " keys", "more");
    fail(mark, "a list of at most " + n + " elements", "more");
  }
  void count(const YAML::Mark& mark, std::uint64_t n) {
    total_ += n;
    if (total_ > config_limits::kMaxYamlNodes)
      throw ConfigError(where_(mark, path()) + ": expected at most " + std::to_string(config_limits::kMaxYamlNodes) +
                        " YAML nodes with aliases expanded, got more (aliases nested too deep)");
  }
  // A node is done: the mapping above moves from its key to its value or on to the next key, a list to its next
  // element.
  void done(const std::string* key_text) {
    if (frames_.empty()) return;
    Frame& f = frames_.back();
    if (f.map) {
      if (f.at_key) f.key = key_text ? *key_text : std::string("?");
      else ++f.index;
      f.at_key = !f.at_key;
    } else {
      ++f.index;
    }
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, std::uint64_t n, const std::string* value) {
    begin(mark);
    if (input_limits_ && value && value->size() > config_limits::kMaxStringBytes)
      fail(mark, "a string of at most " + std::to_string(config_limits::kMaxStringBytes) + " bytes",
           std::to_string(value->size()) + " bytes");
    count(mark, n);
    if (anchor) sizes_[anchor] = n;
    done(value);
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    begin(mark);
    const std::uint64_t start = total_;
    count(mark, 1);
    Frame f;
    f.map = map;
    f.anchor = anchor;
    f.start = start;
    frames_.push_back(std::move(f));
  }
  void close() {
    const Frame f = std::move(frames_.back());
    frames_.pop_back();
    if (f.anchor) sizes_[f.anchor] = total_ - f.start;
    done(nullptr);
  }

  std::function<std::string(const YAML::Mark&, const std::string&)> where_;
  std::vector<Frame> frames_;
  std::unordered_map<YAML::anchor_t, std::uint64_t> sizes_;
  std::uint64_t total_ = 0;
  bool input_limits_ = false;
};

// Runs ShapeCheck over the first document of `text` (the one YAML::Load reads). Throws ConfigError, or
// YAML::ParserException for a syntax error (the caller words it).
void check_shape(const std::string& text, std::function<std::string(const YAML::Mark&, const std::string&)> where,
                 bool input_limits) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  ShapeCheck check(std::move(where), input_limits);
  parser.HandleNextDocument(check);
}

}  // namespace

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the file for reading");
  // Read one byte past the limit, never more: a huge file (or /dev/zero) is refused without being read.
  std::string text(config_limits::kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > config_limits::kMaxFileBytes)
    throw ConfigError(path + ": expected a file of at most " + std::to_string(config_limits::kMaxFileBytes) +
                      " bytes (1 MiB), got more");
  return load_yaml_string(text, path, true);
}

YAML::Node load_yaml_string(const std::string& text, const std::string& name, bool input_limits) {
  YAML::Node root;
  try {
    check_shape(text, [&](const YAML::Mark& mark, const std::string& key) {
      return name + ":" + std::to_string(mark.line + 1) + ": " + key;
    }, input_limits);
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (const auto d = find_duplicate_key(root, ""))
    throw ConfigError(name + ":" + std::to_string(d->again.line + 1) + ": " + d->key + ": duplicate key (first at line " +
                      std::to_string(d->first.line + 1) + ")");
  return root;
}

void apply_override(YAML::Node& root, const std::string& assignment, ConfigSource& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + clip_for_message(assignment) +
                      ": expected KEY=VALUE with a dotted KEY such as plant.pole_mass_kg=0.3");
  const std::string key = assignment.substr(0, eq);
  if (key.size() > config_limits::kMaxStringBytes)
    throw ConfigError("--set " + clip_for_message(key) + ": expected a key of at most " +
                      std::to_string(config_limits::kMaxStringBytes) + " bytes, got " + std::to_string(key.size()));
  YAML::Node value;
  try {
    const std::string text = assignment.substr(eq + 1);
    check_shape(text, [&](const YAML::Mark&, const std::string& sub) {
      return "--set " + key + (sub == "<top>" ? std::string() : sub[0] == '[' ? sub : "." + sub);
    }, true);
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError("--set " + key + ": value is not valid YAML: " + e.msg);
  }
  if (const auto d = find_duplicate_key(value, key))
    throw ConfigError("--set " + d->key + ": duplicate key (first at column " + std::to_string(d->first.column + 1) +
                      ", again at column " + std::to_string(d->again.column + 1) + ")");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("--set " + key + ": the scenario's top level is not a mapping");
  // Walk with fresh node handles: yaml-cpp's operator= on a handle would alias, not descend.
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // A part that is a whole number indexes a list the scenario spells out; below a key the scenario leaves to the
  // defaults it becomes a mapping {N: VALUE}, which the merge with the defaults applies to element N.
  const auto index_of = [&](const YAML::Node& list, const std::string& part) -> std::optional<std::size_t> {
    if (!list.IsSequence()) return std::nullopt;
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos)
      throw ConfigError("--set " + key + ": '" + part + "' is not an element index of the list below it");
    const std::size_t n = std::stoul(part);
    if (n >= list.size())
      throw ConfigError("--set " + key + ": element " + part + " of a list of " + std::to_string(list.size()));
    return n;
  };
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next;
    if (const auto n = index_of(chain.back(), parts[i])) {
      next = chain.back()[*n];
    } else {
      next = chain.back()[parts[i]];
      if (!next.IsDefined() || next.IsNull()) {
        chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
        next = chain.back()[parts[i]];
      }
    }
    if (!next.IsMap() && !next.IsSequence())
      throw ConfigError("--set " + key + ": '" + parts[i] + "' is not a mapping or list in the scenario, cannot set below it");
    chain.push_back(next);
  }
  if (const auto n = index_of(chain.back(), parts.back())) chain.back()[*n] = value;
  else chain.back()[parts.back()] = value;
  source.overridden_keys.insert(key);
}

void deep_merge_yaml(YAML::Node base, const YAML::Node& over);

namespace {

// Whether every key of a mapping is a whole number below `size`: {1: 5} over a list of 4 sets its element 1 (what
// --set KEY.1=5 makes below a list the scenario leaves to the defaults, in the dotted form tunables use).
bool is_element_map(const YAML::Node& map, std::size_t size) {
  if (!map.IsMap() || map.size() == 0) return false;
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos || std::stoul(k) >= size) return false;
  }
  return true;
}

void merge_elements(YAML::Node list, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::size_t i = std::stoul(kv.first.as<std::string>());
    YAML::Node element = list[i];
    if (kv.second.IsMap() && element.IsMap()) deep_merge_yaml(element, kv.second);
    else if (element.IsSequence() && is_element_map(kv.second, element.size())) merge_elements(element, kv.second);
    else list[i] = YAML::Clone(kv.second);
  }
}

// Whether `over` sets elements of a list of `base` somewhere below (a mapping of indices where base has a list).
bool has_element_override(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsMap()) return false;
  if (base.IsSequence()) return is_element_map(over, base.size());
  if (!base.IsMap()) return false;
  for (const auto& kv : over) {
    const YAML::Node& b = base;
    const YAML::Node sub = b[kv.first.as<std::string>()];
    if (sub.IsDefined() && has_element_override(sub, kv.second)) return true;
  }
  return false;
}

}  // namespace

void deep_merge_yaml(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& cbase = base;
    if (kv.second.IsMap() && cbase[key] && cbase[key].IsMap())
      deep_merge_yaml(base[key], kv.second);
    else if (cbase[key] && cbase[key].IsSequence() && is_element_map(kv.second, cbase[key].size()))
      merge_elements(base[key], kv.second);
    else
      base[key] = YAML::Clone(kv.second);
  }
}


}  // namespace ipbench
