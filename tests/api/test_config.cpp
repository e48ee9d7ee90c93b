// ConfigBlock: typed reads, defaults, resolved echo, and one-line errors naming file, line and key.
#include <gtest/gtest.h>

#include <chrono>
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
  // Ranges reaching infinity take .inf only where the read opts in (allowing_infinity()); NaN is never a number.
  for (const char* text : {"m: .inf", "m: .Inf", "m: +.inf", "m: inf"}) {
    ConfigBlock open(YAML::Load(text), src("s.yaml"), "control");
    EXPECT_TRUE(std::isinf(open.get_double("m", Range::positive().allowing_infinity()))) << text;
    for (const Range& r : {Range::positive(), Range::positive().finite(), Range{}}) {
      ConfigBlock finite(YAML::Load(text), src("s.yaml"), "control");
      const std::string msg = error_of([&] { finite.get_double("m", r); });
      EXPECT_NE(msg.find("s.yaml:1: control.m: expected a finite number"), std::string::npos) << msg;
    }
    ConfigBlock finite(YAML::Load(text), src("s.yaml"), "control");
    EXPECT_EQ(error_of([&] { finite.get_double("m", Range::positive()); }),
              std::string("s.yaml:1: control.m: expected a finite number > 0, got '") + (text + 3) + "'");
  }
  for (const char* text : {"m: .nan", "m: .NaN"}) {
    ConfigBlock b(YAML::Load(text), src("s.yaml"), "control");
    EXPECT_FALSE(error_of([&] { b.get_double("m", Range::positive().allowing_infinity()); }).empty()) << text;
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
  EXPECT_EQ(error_of([&] { q.get_matrix("Q", 2, 1); }), "s.yaml:1: lqr.Q[1]: expected a finite number, got '.inf'");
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

namespace {
// Nine anchors of nine aliases each: under a kilobyte, 9^9 (387 million) nodes once expanded.
std::string billion_laughs(const std::string& indent = "") {
  std::string text = indent + "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    text += indent + "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  return text;
}
double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(ConfigHostile, AliasExpansionIsBoundedInFilesAndSetValues) {
  const std::string text = "name: x\nplant:\n" + billion_laughs("  ");
  ASSERT_LT(text.size(), 1000u);
  std::string msg;
  EXPECT_LT(seconds_of([&] { msg = error_of([&] { ipbench::load_yaml_string(text, "laughs.yaml"); }); }), 1.0);
  EXPECT_EQ(msg.rfind("laughs.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find(": plant.a"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected at most 1000000 YAML nodes with aliases expanded"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  const ConfigError e(msg);
  EXPECT_EQ(e.file(), "laughs.yaml");
  EXPECT_GT(e.line(), 2);
  EXPECT_EQ(e.key().rfind("plant.a", 0), 0u) << e.key();

  const std::string file = testing::TempDir() + "/ipbench_laughs.yaml";
  std::ofstream(file) << text;
  EXPECT_LT(seconds_of([&] { msg = error_of([&] { ipbench::load_yaml_file(file); }); }), 1.0);
  EXPECT_EQ(msg.rfind(file + ":", 0), 0u) << msg;

  // The same document as a --set value.
  std::string flow = "{a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]";
  for (int i = 1; i <= 9; ++i) {
    flow += ", a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) flow += (k ? ", " : "") + ("*a" + std::to_string(i - 1));
    flow += "]";
  }
  flow += "}";
  YAML::Node root = YAML::Load("{}");
  ConfigSource s;
  EXPECT_LT(seconds_of([&] { msg = error_of([&] { ipbench::apply_override(root, "plant=" + flow, s); }); }), 1.0);
  EXPECT_EQ(msg.rfind("--set plant.a", 0), 0u) << msg;
  EXPECT_NE(msg.find("aliases"), std::string::npos) << msg;
  EXPECT_TRUE(s.overridden_keys.empty());

  // Aliases that expand to a few nodes stay fine.
  const YAML::Node ok = ipbench::load_yaml_string("x: &x {a: 1, b: [1, 2]}\ny: *x\nz: [*x, *x]\n", "ok.yaml");
  EXPECT_EQ(ok["z"][1]["b"][1].as<int>(), 2);
}

TEST(ConfigHostile, FileSizeListLengthAndStringLengthAreBounded) {
  namespace lim = ipbench::config_limits;
  std::string msg;
  // A 50 MB scenario with 666k disturbances: refused by its size, before it is parsed.
  const std::string big = testing::TempDir() + "/ipbench_big.yaml";
  {
    std::ofstream out(big);
    out << "name: big\ndisturbances:\n";
    const std::string item = "  - {type: impulse, time_s: 1.0, impulse_Ns: 0.5, note: padding-padding-pad}\n";
    for (int i = 0; i < 666000; ++i) out << item;
  }
  EXPECT_LT(seconds_of([&] { msg = error_of([&] { ipbench::load_yaml_file(big); }); }), 1.0);
  EXPECT_EQ(msg, big + ": expected a file of at most 1048576 bytes (1 MiB), got more");
  std::remove(big.c_str());

  // One list over 10,000 elements names the key and the first element too many.
  std::string list = "name: x\ndisturbances: [";
  for (std::size_t i = 0; i <= lim::kMaxListLength; ++i) list += i ? ", {}" : "{}";
  list += "]\n";
  ASSERT_LT(list.size(), lim::kMaxFileBytes);
  const std::string file = testing::TempDir() + "/ipbench_long_list.yaml";
  std::ofstream(file) << list;
  EXPECT_LT(seconds_of([&] { msg = error_of([&] { ipbench::load_yaml_file(file); }); }), 1.0);
  EXPECT_EQ(msg, file + ":2: disturbances[10000]: expected a list of at most 10000 elements, got more");
  EXPECT_EQ(ConfigError(msg).key(), "disturbances[10000]");
  // Exactly the limit is fine.
  std::string ok = "seeds: [";
  for (std::size_t i = 0; i < lim::kMaxListLength; ++i) ok += (i ? ", " : "") + std::to_string(i);
  std::ofstream(file) << ok << "]\n";
  EXPECT_EQ(ipbench::load_yaml_file(file)["seeds"].size(), lim::kMaxListLength);

  // A description of 5000 bytes.
  std::ofstream(file) << "name: x\nplant: {preset: paper}\ndescription: " << std::string(5000, 'x') << "\n";
  EXPECT_EQ(error_of([&] { ipbench::load_yaml_file(file); }),
            file + ":3: description: expected a string of at most 4096 bytes, got 5000 bytes");
  // Embedded text (defaults, a plugin's design report) is only bounded in its alias expansion.
  EXPECT_NO_THROW(ipbench::load_yaml_string("d: " + std::string(5000, 'x'), "embedded"));

  // A 131 KB --set value is refused in one short line, without echoing it.
  YAML::Node root = YAML::Load("{}");
  ConfigSource s;
  msg = error_of([&] { ipbench::apply_override(root, "description=" + std::string(131000, 'y'), s); });
  EXPECT_EQ(msg, "--set description: expected a string of at most 4096 bytes, got 131000 bytes");
  std::string items = "disturbances=[";
  while (items.size() < 131000) items += "{}, ";
  items += "{}]";
  msg = error_of([&] { ipbench::apply_override(root, items, s); });
  EXPECT_EQ(msg, "--set disturbances[10000]: expected a list of at most 10000 elements, got more");
  msg = error_of([&] { ipbench::apply_override(root, std::string(131000, 'z'), s); });
  EXPECT_LT(msg.size(), 200u) << msg.size();
  EXPECT_EQ(msg.rfind("--set " + std::string(80, 'z') + "...: expected KEY=VALUE", 0), 0u) << msg.substr(0, 200);
  EXPECT_TRUE(s.overridden_keys.empty());

  // A refused value is echoed cut to 80 characters, on one line.
  ConfigBlock b(YAML::Load("m: \"" + std::string(3000, 'a') + "\\nmore\""), src("s.yaml"), "x");
  msg = error_of([&] { b.get_double("m"); });
  EXPECT_EQ(msg, "s.yaml:1: x.m: expected a number, got '" + std::string(80, 'a') + "...'");
  EXPECT_EQ(ipbench::clip_for_message("a\nb"), "a\\nb");
}

TEST(ConfigHostile, ABadElementOfAMatrixIsNamedWithItsValue) {
  ConfigBlock d(YAML::Load("Q: {diag: [10, .nan, 100, 1]}"), src("s.yaml"), "controllers.lqr");
  EXPECT_EQ(error_of([&] { d.get_matrix("Q", 4, 4); }),
            "s.yaml:1: controllers.lqr.Q.diag[1]: expected a finite number, got '.nan'");
  EXPECT_EQ(ConfigError(error_of([&] { d.get_matrix("Q", 4, 4); })).key(), "controllers.lqr.Q.diag[1]");
  ConfigBlock n(YAML::Load("K:\n  - [1, 2]\n  - [3, x]\n"), src("s.yaml"), "c");
  EXPECT_EQ(error_of([&] { n.get_matrix("K", 2, 2); }), "s.yaml:3: c.K[1][1]: expected a number, got 'x'");
  ConfigBlock v(YAML::Load("v: [1, [2]]"), src("s.yaml"), "c");
  EXPECT_EQ(error_of([&] { v.get_matrix("v", 2, 1); }), "s.yaml:1: c.v[1]: expected a number, got a list of 1");
  // Set from the command line: the --set key, then the element.
  YAML::Node root = YAML::Load("{}");
  auto s = src("s.yaml");
  ipbench::apply_override(root, "c.Q={diag: [1, .inf]}", *s);
  ConfigBlock c(root["c"], s, "c");
  EXPECT_EQ(error_of([&] { c.get_matrix("Q", 2, 2); }), "--set c.Q.diag[1]: expected a finite number, got '.inf'");
}
