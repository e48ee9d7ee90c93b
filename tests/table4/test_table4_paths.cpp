// Where table4 and merge find their files, from any working folder: a relative --spec is relative to the
// current folder; the default spec, its base scenario and the paper's values come from the data folder (the
// source tree for a build-tree ipbench, <prefix>/share/ipbench for an installed one).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "run_binary.hpp"

namespace fs = std::filesystem;

namespace {

using ipbench::test::read_json;
using ipbench::test::slurp;

// `bin args` run from the folder `cwd`.
ipbench::test::CommandResult run_in(const fs::path& cwd, const std::string& bin, const std::string& args) {
  return ipbench::test::run_command("cd '" + cwd.string() + "' && " + bin + " " + args);
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / "paths" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kData = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/";

}  // namespace

TEST(Table4Paths, ARelativeSpecIsRelativeToTheCurrentFolderAndThePaperValuesAreFoundFromAnywhere) {
  const fs::path dir = fresh("relative_spec");
  fs::create_directories(dir / "specs");
  fs::copy_file(kData + "small_spec.yaml", dir / "specs" / "small_spec.yaml");
  fs::copy_file(kData + "small_base.yaml", dir / "specs" / "small_base.yaml");
  const std::string common = " --spec specs/small_spec.yaml --preset ctms --no-figures --jobs 2";
  auto r = run_in(dir, IPBENCH_BIN, "table4" + common + " --out out");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json provenance = read_json(dir / "out" / "ctms" / "provenance.json");
  EXPECT_EQ(provenance["spec"], "specs/small_spec.yaml");
  EXPECT_EQ(provenance["base_scenario"], "specs/small_base.yaml");
  const std::string md = slurp(dir / "out" / "ctms" / "table4.md");
  EXPECT_NE(md.find("| settling time | s | 2.8 / "), std::string::npos) << md;  // PID's value in the paper
  // merge resolves --spec the same way.
  for (const char* k : {"1/2", "2/2"}) {
    r = run_in(dir, IPBENCH_BIN, "table4" + common + " --shard " + k + " --out shards");
    ASSERT_EQ(r.code, 0) << r.out;
  }
  r = run_in(dir, IPBENCH_BIN, "merge shards --spec specs/small_spec.yaml --no-figures --out merged");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(dir / "merged" / "ctms" / "table4.csv"), slurp(dir / "out" / "ctms" / "table4.csv"));
  // From another folder the same relative name is another file: bad input naming it.
  fs::create_directories(dir / "elsewhere");
  r = run_in(dir / "elsewhere", IPBENCH_BIN, "table4" + common + " --out out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("specs/small_spec.yaml"), std::string::npos) << r.out;
}

TEST(Table4Paths, TheDefaultSpecIsFoundFromAnyWorkingFolder) {
  const fs::path dir = fresh("default_spec");
  // One item of the full spec (the first), so the test stays fast.
  const auto r = run_in(dir, IPBENCH_BIN, "table4 --preset ctms --shard 1/100000 --jobs 1 --out shards");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json shard = read_json(dir / "shards" / "shard-1-of-100000.json");
  EXPECT_EQ(shard["items"].size(), 1u);
  EXPECT_TRUE(shard["items"].contains("ctms/pid/nominal/0")) << shard["items"].dump();
}

TEST(Table4Paths, AnInstalledIpbenchReadsItsShareFolder) {
  const fs::path dir = fresh("installed");
  ASSERT_TRUE(fs::exists(fs::path(IPBENCH_TEST_PREFIX) / "bin" / "ipbench")) << IPBENCH_TEST_PREFIX;
  fs::copy(IPBENCH_TEST_PREFIX, dir / "prefix", fs::copy_options::recursive);
  const fs::path spec = dir / "prefix" / "share" / "ipbench" / "scenarios" / "table4.yaml";
  ASSERT_TRUE(fs::exists(spec));
  ASSERT_TRUE(fs::exists(dir / "prefix" / "share" / "ipbench" / "data" / "table4_paper.csv"));
  const std::string bin = (dir / "prefix" / "bin" / "ipbench").string();
  auto r = run_in(dir, bin, "table4 --preset ctms --shard 1/100000 --jobs 1 --out shards");
  ASSERT_EQ(r.code, 0) << r.out;
  // The copy's own spec is the one read: broken there, the error names it.
  std::ofstream(spec) << "base_scenario: missing.yaml\n";
  r = run_in(dir, bin, "table4 --preset ctms --shard 1/100000 --jobs 1 --out shards");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(spec.string() + ":1: base_scenario"), std::string::npos) << r.out;
}
