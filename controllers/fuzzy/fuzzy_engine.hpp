#pragma once
// A fuzzylite engine loaded from a rule-base file (FuzzyLite Language, FLL) and validated for a controller:
// every error names the file and the line. Shared by the fuzzy and fsmc controllers.
#include <memory>
#include <string>
#include <vector>

namespace fl {
class Engine;
class InputVariable;
class OutputVariable;
}  // namespace fl

namespace ipbench::controllers {

/// Where a rule base comes from: "builtin" (the text embedded in the binary) or a file path.
struct RuleBaseSource {
  std::string text;  ///< the FLL text
  std::string name;  ///< file name for messages (the in-tree path for the built-in one)
};

/// Reads the rule base named by a controller's `rule_base` key: "builtin" gives `builtin`, anything else is a
/// file path (relative paths from the working directory, like the command line's). Throws ConfigError
/// "WHERE: cannot read rule base file PATH" if unreadable.
RuleBaseSource read_rule_base(const std::string& value, const RuleBaseSource& builtin, const std::string& where);

class FuzzyEngine {
 public:
  FuzzyEngine();
  ~FuzzyEngine();
  FuzzyEngine(FuzzyEngine&&) noexcept;
  FuzzyEngine& operator=(FuzzyEngine&&) noexcept;

  /// Parses and validates: FLL syntax (error line found by re-parsing prefixes), every rule loaded, the engine
  /// ready, exactly the named input and output variables (in that order of access), finite ranges, and an
  /// output defined (some rule fires) on a grid over the input ranges. Throws ConfigError "NAME:LINE: what".
  void load(const RuleBaseSource& source, const std::vector<std::string>& inputs,
            const std::vector<std::string>& outputs);

  /// Runs the inference on the given inputs (in load() order) and writes the outputs. Allocates nothing.
  /// Returns false if an output is not finite.
  bool evaluate(const double* inputs, double* outputs);

  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  double input_min(int i) const;
  double input_max(int i) const;
  int num_rules() const;
  const std::string& source_name() const { return name_; }

 private:
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;
  std::vector<fl::OutputVariable*> outputs_;
  std::string name_;
};

}  // namespace ipbench::controllers
