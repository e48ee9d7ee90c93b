// ConfigBlock: typed reads, defaults, resolved echo, and one-line errors naming file, line and key.
#include <gtest/gtest.h>

#include "api/config.hpp"

using ipbench::ConfigBlock;
using ipbench::ConfigError;
using ipbench::ConfigSource;
using ipbench::Range;

namespace {
std::shared_ptr<ConfigSource> src(const std::string& file) {
  auto s = std::make_shared<ConfigSource>();
  s->file = file;
  return s;
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ConfigBlock, ReadsUserValueOverDefault) {
  ConfigBlock b(YAML::Load("R: 2.5"), src("s.yaml"), "controllers.lqr", YAML::Load("R: 1.0\nQ: 3"), src("d.yaml"));
  EXPECT_DOUBLE_EQ(b.get_double("R"), 2.5);
  EXPECT_DOUBLE_EQ(b.get_double("Q"), 3.0);
  EXPECT_DOUBLE_EQ(b.resolved()["R"].as<double>(), 2.5);
  EXPECT_DOUBLE_EQ(b.resolved()["Q"].as<double>(), 3.0);
  EXPECT_NO_THROW(b.finish());
}

TEST(ConfigBlock, WrongTypeNamesFileLineKeyAndExpectation) {
  ConfigBlock b(YAML::Load("a: 1\nR: abc\n"), src("s.yaml"), "controllers.lqr");
  const std::string msg = error_of([&] { b.get_double("R", Range::positive()); });
  EXPECT_NE(msg.find("s.yaml:2: controllers.lqr.R: expected a number > 0, got 'abc'"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(ConfigBlock, OutOfRangeIsRejected) {
  ConfigBlock b(YAML::Load("m: -1"), src("s.yaml"), "plant");
  EXPECT_NE(error_of([&] { b.get_double("m", Range::positive()); }).find("expected a number > 0, got '-1'"),
            std::string::npos);
  ConfigBlock nan(YAML::Load("m: .nan"), src("s.yaml"), "plant");
  EXPECT_FALSE(error_of([&] { nan.get_double("m"); }).empty());
}

TEST(ConfigBlock, UnknownKeyListsTheKnownOnes) {
  ConfigBlock b(YAML::Load("R: 1\nRR: 2\n"), src("s.yaml"), "controllers.lqr");
  b.get_double("R");
  const std::string msg = error_of([&] { b.finish(); });
  EXPECT_NE(msg.find("s.yaml:2: controllers.lqr.RR: unknown key; expected one of: R"), std::string::npos) << msg;
}

TEST(ConfigBlock, MissingRequiredKey) {
  ConfigBlock b(YAML::Load("{}"), src("s.yaml"), "plant");
  EXPECT_NE(error_of([&] { b.get_double("mass"); }).find("plant.mass: expected a number, got nothing (key missing)"),
            std::string::npos);
}

TEST(ConfigBlock, MatrixForms) {
  ConfigBlock b(YAML::Load("A: [[1, 2], [3, 4]]\nD: {diag: [5, 6]}\nv: [1, 2, 3]\ns: 7\n"), src("s.yaml"), "");
  const Eigen::MatrixXd A = b.get_matrix("A", 2, 2);
  EXPECT_EQ(A(1, 0), 3.0);
  const Eigen::MatrixXd D = b.get_matrix("D", 2, 2);
  EXPECT_EQ(D(1, 1), 6.0);
  EXPECT_EQ(D(0, 1), 0.0);
  EXPECT_EQ(b.get_matrix("v", 1, 3)(0, 2), 3.0);
  EXPECT_EQ(b.get_matrix("s", 1, 1)(0, 0), 7.0);
  ConfigBlock bad(YAML::Load("A: [[1, 2], [3]]"), src("s.yaml"), "x");
  EXPECT_NE(error_of([&] { bad.get_matrix("A", 2, 2); }).find("expected a 2x2 matrix"), std::string::npos);
}

TEST(ConfigBlock, StringChoices) {
  ConfigBlock b(YAML::Load("integrator: RK5"), src("s.yaml"), "plant");
  EXPECT_NE(error_of([&] { b.get_string("integrator", "RK4", {"RK4", "Euler"}); })
                .find("plant.integrator: expected one of RK4, Euler, got 'RK5'"),
            std::string::npos);
}

TEST(ConfigBlock, OverrideIsReportedAsSet) {
  YAML::Node root = YAML::Load("plant: {pole_mass_kg: 0.2}");
  ConfigSource s;
  s.file = "s.yaml";
  ipbench::apply_override(root, "plant.pole_mass_kg=oops", s);
  ipbench::apply_override(root, "plant.new.deep=3", s);
  auto sp = std::make_shared<ConfigSource>(s);
  ConfigBlock top(root, sp, "");
  ConfigBlock plant = top.child("plant");
  EXPECT_NE(error_of([&] { plant.get_double("pole_mass_kg"); }).find("--set plant.pole_mass_kg: expected a number"),
            std::string::npos);
  EXPECT_EQ(plant.child("new").get_double("deep"), 3.0);
  EXPECT_THROW(ipbench::apply_override(root, "novalue", s), ConfigError);
}

TEST(ConfigBlock, YamlSyntaxErrorHasLine) {
  const std::string msg = error_of([] { ipbench::load_yaml_string("a: 1\nb: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos);
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos);
  EXPECT_NE(error_of([] { ipbench::load_yaml_file("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
}
