#include "controllers/fuzzy/fuzzy_engine.hpp"

#include <fl/Headers.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "api/config.hpp"

namespace ipbench::controllers {
namespace {

// fuzzylite appends "\n{at FILE::FUNCTION() [line:N]}" (its own source position) to its messages.
std::string clean(const std::string& what) {
  std::string s = what.substr(0, what.find("\n{at"));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (auto& c : s)
    if (c == '\n') c = ' ';
  return s;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::unique_ptr<fl::Engine> import(const std::string& text) {
  return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(text));
}

// The first line whose inclusion makes the import fail, 0 if the prefixes all import.
int failing_line(const std::vector<std::string>& lines) {
  std::string prefix;
  for (size_t k = 0; k < lines.size(); ++k) {
    prefix += lines[k] + "\n";
    try {
      import(prefix);
    } catch (const std::exception&) {
      return static_cast<int>(k + 1);
    }
  }
  return 0;
}

// The line of `key: ...NAME` (a variable or rule block header, or a rule's text), 0 if not found.
int line_of(const std::vector<std::string>& lines, const std::string& key, const std::string& name) {
  for (size_t k = 0; k < lines.size(); ++k) {
    const std::string& l = lines[k];
    const auto pos = l.find(key + ":");
    if (pos == std::string::npos) continue;
    std::string rest = l.substr(pos + key.size() + 1);
    const auto first = rest.find_first_not_of(" \t");
    rest = first == std::string::npos ? "" : rest.substr(first);
    while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t' || rest.back() == '\r')) rest.pop_back();
    if (rest == name) return static_cast<int>(k + 1);
  }
  return 0;
}

std::string at(const std::string& name, int line) { return line > 0 ? name + ":" + std::to_string(line) : name; }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

RuleBaseSource read_rule_base(const std::string& value, const RuleBaseSource& builtin, const std::string& where) {
  if (value == "builtin") return builtin;
  std::ifstream in(value);
  if (!in) throw ConfigError(where + ": cannot read rule base file '" + value + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return {buf.str(), value};
}

FuzzyEngine::FuzzyEngine() = default;
FuzzyEngine::~FuzzyEngine() = default;
FuzzyEngine::FuzzyEngine(FuzzyEngine&&) noexcept = default;
FuzzyEngine& FuzzyEngine::operator=(FuzzyEngine&&) noexcept = default;

void FuzzyEngine::load(const RuleBaseSource& source, const std::vector<std::string>& inputs,
                       const std::vector<std::string>& outputs) {
  // fuzzylite prints rule-loading errors to stdout; we report them instead. Once, since controllers may be
  // configured on several threads (table4's worker pool) and this is a global of the library.
  static std::once_flag quiet;
  std::call_once(quiet, [] { fl::fuzzylite::setLogging(false); });
  const std::vector<std::string> lines = split_lines(source.text);
  name_ = source.name;
  std::unique_ptr<fl::Engine> e;
  try {
    e = import(source.text);
  } catch (const std::exception& ex) {
    throw ConfigError(at(source.name, failing_line(lines)) + ": rule base: " + clean(ex.what()));
  }
  // fuzzylite keeps a rule it cannot parse as "not loaded" and goes on: reload it here for the message.
  for (fl::RuleBlock* rb : e->ruleBlocks()) {
    if (rb->rules().empty())
      throw ConfigError(at(source.name, line_of(lines, "RuleBlock", rb->getName())) + ": rule base: rule block '" +
                        rb->getName() + "' has no rules");
    for (fl::Rule* r : rb->rules()) {
      if (r->isLoaded()) continue;
      std::string why = "cannot be loaded";
      try {
        r->load(e.get());
      } catch (const std::exception& ex) {
        why = clean(ex.what());
      }
      throw ConfigError(at(source.name, line_of(lines, "rule", r->getText())) + ": rule base: rule '" + r->getText() +
                        "': " + why);
    }
  }
  std::string status;
  if (!e->isReady(&status)) throw ConfigError(source.name + ": rule base is not ready: " + clean(status));
  auto check_names = [&](const std::vector<std::string>& have, const std::vector<std::string>& want, const char* what) {
    if (have != want)
      throw ConfigError(source.name + ": rule base: expected the " + what + " variables [" + joined(want) +
                        "] in this order, got [" + joined(have) + "]");
  };
  std::vector<std::string> have_in, have_out;
  for (const auto* v : e->inputVariables()) have_in.push_back(v->getName());
  for (const auto* v : e->outputVariables()) have_out.push_back(v->getName());
  check_names(have_in, inputs, "input");
  check_names(have_out, outputs, "output");
  inputs_.assign(e->inputVariables().begin(), e->inputVariables().end());
  outputs_.assign(e->outputVariables().begin(), e->outputVariables().end());
  for (const fl::Variable* v : e->variables()) {
    const bool is_input = dynamic_cast<const fl::InputVariable*>(v) != nullptr;
    const int line = line_of(lines, is_input ? "InputVariable" : "OutputVariable", v->getName());
    if (!std::isfinite(v->getMinimum()) || !std::isfinite(v->getMaximum()) || !(v->getMinimum() < v->getMaximum()))
      throw ConfigError(at(source.name, line) + ": rule base: variable '" + v->getName() +
                        "' needs a finite range with min < max");
    if (v->numberOfTerms() == 0)
      throw ConfigError(at(source.name, line) + ": rule base: variable '" + v->getName() + "' has no terms");
    if (!v->isEnabled())
      throw ConfigError(at(source.name, line) + ": rule base: variable '" + v->getName() + "' is disabled");
  }
  // Room for one activated term per rule, so that inference never grows a vector while the loop runs.
  std::size_t rules = 0;
  for (const fl::RuleBlock* rb : e->ruleBlocks()) rules += rb->numberOfRules();
  for (fl::OutputVariable* o : outputs_) o->fuzzyOutput()->terms().reserve(rules + 1);
  engine_ = std::move(e);

  // Coverage: on a grid over the input ranges (odd count per axis, so 0 of a symmetric range is on it), every
  // output must be defined, i.e. some rule fires everywhere.
  const int n = num_inputs();
  int per_axis = 3;
  while (std::pow(per_axis + 2, n) <= 4096) per_axis += 2;
  std::vector<int> idx(n, 0);
  std::vector<double> in(n), out(outputs_.size());
  for (;;) {
    for (int i = 0; i < n; ++i)
      in[i] = input_min(i) + (input_max(i) - input_min(i)) * idx[i] / (per_axis - 1);
    if (!evaluate(in.data(), out.data())) {
      std::string point;
      for (int i = 0; i < n; ++i) point += (i ? ", " : "") + inputs[i] + " = " + std::to_string(in[i]);
      throw ConfigError(source.name + ": rule base: no rule fires (an output is undefined) at " + point);
    }
    int i = 0;
    while (i < n && ++idx[i] == per_axis) idx[i++] = 0;
    if (i == n) break;
  }
}

bool FuzzyEngine::evaluate(const double* inputs, double* outputs) {
  for (size_t i = 0; i < inputs_.size(); ++i) inputs_[i]->setValue(inputs[i]);
  engine_->process();
  bool ok = true;
  for (size_t i = 0; i < outputs_.size(); ++i) {
    outputs[i] = outputs_[i]->getValue();
    ok = ok && std::isfinite(outputs[i]);
  }
  return ok;
}

double FuzzyEngine::input_min(int i) const { return inputs_[i]->getMinimum(); }
double FuzzyEngine::input_max(int i) const { return inputs_[i]->getMaximum(); }
int FuzzyEngine::num_rules() const {
  int n = 0;
  for (const fl::RuleBlock* rb : engine_->ruleBlocks()) n += static_cast<int>(rb->numberOfRules());
  return n;
}

}  // namespace ipbench::controllers
