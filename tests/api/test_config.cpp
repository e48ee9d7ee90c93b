// ConfigBlock: typed reads, defaults, resolved echo, and one-line errors naming file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <tuple>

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

TEST(ConfigBlock, DuplicateKeyNamesFileKeyAndBothLines) {
  const std::string top = error_of([] { ipbench::load_yaml_string("name: x\nduration_s: 3\nseed: 1\nduration_s: 4\n", "x.yaml"); });
  EXPECT_EQ(top, "x.yaml:4: duration_s: duplicate key (first at line 2)");
  // Nested mappings and mappings inside lists name the dotted key.
  const std::string nested =
      error_of([] { ipbench::load_yaml_string("plant:\n  cart_mass_kg: 1\n  cart_mass_kg: 2\n", "x.yaml"); });
  EXPECT_EQ(nested, "x.yaml:3: plant.cart_mass_kg: duplicate key (first at line 2)");
  const std::string listed = error_of(
      [] { ipbench::load_yaml_string("d:\n  - {type: pulse}\n  - type: step\n    start_s: 1\n    start_s: 2\n", "x.yaml"); });
  EXPECT_EQ(listed, "x.yaml:5: d[1].start_s: duplicate key (first at line 4)");
  // Through load_yaml_file as well, and in a --set value.
  const std::string file = testing::TempDir() + "/ipbench_duplicate_key.yaml";
  std::ofstream(file) << "a: 1\nb: 2\na: 3\n";
  EXPECT_EQ(error_of([&] { ipbench::load_yaml_file(file); }), file + ":3: a: duplicate key (first at line 1)");
  YAML::Node root = YAML::Load("{}");
  ConfigSource s;
  const std::string set = error_of([&] { ipbench::apply_override(root, "d=[{type: step, t: 1, t: 2}]", s); });
  EXPECT_NE(set.find("--set d[0].t: duplicate key"), std::string::npos) << set;
  EXPECT_EQ(set.find('\n'), std::string::npos);
  // The same key in sibling mappings is fine.
  EXPECT_NO_THROW(ipbench::load_yaml_string("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n", "ok.yaml"));
}

TEST(ConfigBlock, NonFiniteNumbersNeedARangeThatAllowsThem) {
  // Ranges reaching infinity take .inf unless finite(); NaN is never a number.
  for (const char* text : {"m: .inf", "m: .Inf", "m: +.inf", "m: inf"}) {
    ConfigBlock open(YAML::Load(text), src("s.yaml"), "control");
    EXPECT_TRUE(std::isinf(open.get_double("m", Range::positive()))) << text;
    ConfigBlock finite(YAML::Load(text), src("s.yaml"), "control");
    const std::string msg = error_of([&] { finite.get_double("m", Range::positive().finite()); });
    EXPECT_NE(msg.find("s.yaml:1: control.m: expected a finite number > 0, got '"), std::string::npos) << msg;
  }
  for (const char* text : {"m: -.inf", "m: -.INF"}) {
    ConfigBlock b(YAML::Load(text), src("s.yaml"), "plant");
    EXPECT_NE(error_of([&] { b.get_double("m", Range::any_finite()); }).find("expected a finite number, got '-."),
              std::string::npos)
        << text;
    ConfigBlock positive(YAML::Load(text), src("s.yaml"), "plant");
    EXPECT_FALSE(error_of([&] { positive.get_double("m", Range::positive()); }).empty()) << text;
  }
  for (const char* text : {"m: .nan", "m: .NaN", "m: nan"}) {
    ConfigBlock b(YAML::Load(text), src("s.yaml"), "plant");
    const std::string msg = error_of([&] { b.get_double("m"); });  // even the widest range refuses NaN
    EXPECT_NE(msg.find("s.yaml:1: plant.m: expected a finite number, got '"), std::string::npos) << msg;
  }
  // A default counts too, and matrices take finite entries only.
  ConfigBlock d(YAML::Load("{}"), src("s.yaml"), "x", YAML::Load("m: .inf"), src("d.yaml"));
  EXPECT_NE(error_of([&] { d.get_double("m", Range::any_finite()); }).find("d.yaml:1: x.m: expected a finite number"),
            std::string::npos);
  ConfigBlock q(YAML::Load("Q: [1, .inf]"), src("s.yaml"), "lqr");
  EXPECT_NE(error_of([&] { q.get_matrix("Q", 2, 1); }).find("lqr.Q: expected a finite number"), std::string::npos);
  ConfigBlock fine(YAML::Load("m: 2.5"), src("s.yaml"), "x");
  EXPECT_DOUBLE_EQ(fine.get_double("m", Range::positive().finite()), 2.5);
}

TEST(ConfigBlock, NullDefaultIsComputedAndUserHasSeesOnlyTheUser) {
  ConfigBlock b(YAML::Load("a: 1"), src("s.yaml"), "x", YAML::Load("a: 5\nb: 2\nc: ~\n"), src("d.yaml"));
  EXPECT_TRUE(b.user_has("a"));
  EXPECT_FALSE(b.user_has("b"));
  EXPECT_TRUE(b.has("b"));
  EXPECT_FALSE(b.has("c"));  // ~: computed by the reader
  EXPECT_DOUBLE_EQ(b.get_double("c", 7.0), 7.0);
  EXPECT_EQ(b.get_int("b", Range::positive()), 2);
  EXPECT_DOUBLE_EQ(b.resolved()["c"].as<double>(), 7.0);
  // use_defaults: the keys read afterwards come from the new defaults (a type's own), named in messages.
  b.use_defaults(YAML::Load("e: 3"), src("e.yaml"));
  EXPECT_DOUBLE_EQ(b.get_double("e"), 3.0);
  EXPECT_NE(error_of([&] { b.get_double("b"); }).find("x.b: expected a number, got nothing"), std::string::npos);
  EXPECT_NE(error_of([&] { b.get_int("missing", Range{}); }).find("x.missing: expected an integer"), std::string::npos);
}

TEST(ConfigError, FileLineAndKeyAreReadBackFromEveryMessageForm) {
  const auto parts = [](const std::string& m) {
    const ConfigError e(m);
    return std::make_tuple(e.file(), e.line(), e.key());
  };
  EXPECT_EQ(parts("s.yaml:12: controllers.lqr.R: expected a number > 0, got -1"),
            std::make_tuple(std::string("s.yaml"), 12, std::string("controllers.lqr.R")));
  EXPECT_EQ(parts("/a/b.yaml: controllers.x: unknown controller type 'x'"),
            std::make_tuple(std::string("/a/b.yaml"), 0, std::string("controllers.x")));
  EXPECT_EQ(parts("s.yaml:3: YAML syntax error: end of map not found"), std::make_tuple(std::string("s.yaml"), 3, std::string()));
  EXPECT_EQ(parts("--set plant.pole_mass_kg: expected a number > 0, got -2"),
            std::make_tuple(std::string(), 0, std::string("plant.pole_mass_kg")));
  EXPECT_EQ(parts("nosuch.yaml: cannot open the file for reading"), std::make_tuple(std::string("nosuch.yaml"), 0, std::string()));
  EXPECT_EQ(parts("no location at all"), std::make_tuple(std::string(), 0, std::string()));
}

TEST(ConfigBlock, ValueEchoesIntoResolvedAndDefaultKeysKeepTheirOrder) {
  ConfigBlock b(YAML::Load("g: 2"), src("s.yaml"), "x", YAML::Load("z: 1\ng: 5\na: [1, 2]\n"), src("d.yaml"));
  EXPECT_EQ(b.default_keys(), (std::vector<std::string>{"z", "g", "a"}));
  EXPECT_EQ(b.value("g").as<int>(), 2);
  EXPECT_EQ(b.value("a").size(), 2u);
  EXPECT_FALSE(b.value("missing").IsDefined());
  EXPECT_EQ(b.resolved()["g"].as<int>(), 2);
  EXPECT_EQ(b.resolved()["a"][1].as<int>(), 2);
  EXPECT_NO_THROW(b.finish());
}
