// How `ipbench run` and `table4` write their outputs, through the real binary: refused before any computing
// when they cannot be written (exit 3, one line naming the path and the system's reason), replaced as a unit
// (whole after a kill at any moment, no entries of an earlier run), one writer at a time. Also --version and
// the exit codes in --help.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <thread>

#include "mounts.hpp"
#include "run_binary.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

using Result = ipbench::test::CommandResult;
using ipbench::test::ScratchMount;
using ipbench::test::slurp;
using ipbench::test::tree;
using Clock = std::chrono::steady_clock;

Result run(const std::string& args) { return ipbench::test::run_command(std::string(IPBENCH_BIN) + " " + args); }

std::string scenario(const std::string& name) { return std::string(IPBENCH_SOURCE_DIR) + "/scenarios/" + name; }

const std::string kSmallSpec = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_spec.yaml";
// Eight controllers, shortened: a run of every built-in in well under a second of computing.
const std::string kEight = scenario("render_example.yaml") + " --set duration_s=1";

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / "outputs" / name;
  ipbench::test::remove_tree(d);  // also detaches a tmpfs left by a killed run of the test
  fs::create_directories(d);
  return d;
}

// Starts `ipbench args` in the background (its output to `log`) and returns its pid.
pid_t spawn(const std::string& args, const fs::path& log) {
  const std::string command = "exec " + std::string(IPBENCH_BIN) + " " + args + " > '" + log.string() + "' 2>&1";
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) return -1;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Every file and folder under `dir` with its bytes; timing.csv (wall time) by name only.
using Snapshot = std::map<std::string, std::string>;
Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  for (const auto& rel : tree(dir)) {
    const fs::path p = dir / rel;
    s[rel] = fs::is_directory(p) ? "<folder>" : p.filename() == "timing.csv" ? "<timing>" : slurp(p);
  }
  return s;
}

bool holds_temporaries(const fs::path& dir) {
  for (const auto& rel : tree(dir)) {
    const std::string name = fs::path(rel).filename().string();
    if (name.rfind(".tmp", 0) == 0 || name.find(".staging") != std::string::npos ||
        name.find(".partial") != std::string::npos || name.find(".lock") != std::string::npos)
      return true;
  }
  return false;
}

bool has_entries(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir, ec) && !fs::is_empty(dir, ec) && !ec;
}

}  // namespace

TEST(CliOutputs, VersionAndTheExitCodesInHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(v.out.rfind("ipbench 0.1.0 (git ", 0), 0u) << v.out;
  EXPECT_EQ(std::count(v.out.begin(), v.out.end(), '\n'), 1) << v.out;
  const Result h = run("--help");
  EXPECT_EQ(h.code, 0) << h.out;
  for (const char* code : {"0 ok", "1 a run failed", "2 bad input", "3 an output could not be written"})
    EXPECT_NE(h.out.find(code), std::string::npos) << code << " in " << h.out;
}

TEST(CliOutputs, RunIntoAReadOnlyMountIsRefusedBeforeComputing) {
  const fs::path dir = fresh("run_read_only");
  ScratchMount ro(dir / "ro", "64k", true);
  if (!ro.error().empty()) GTEST_SKIP() << ro.error();
  const fs::path out = dir / "ro" / "out";
  const auto start = Clock::now();
  const Result r = run("run " + kEight + " --out " + out.string());
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(r.code, 3) << r.out;
  // The only line: no run summary, so nothing was computed.
  EXPECT_EQ(r.out, "ipbench: error: " + out.string() + ": cannot write in " + (dir / "ro").string() +
                       ": Read-only file system\n");
  EXPECT_LT(seconds, 10.0);
  EXPECT_TRUE(fs::is_empty(dir / "ro"));
}

TEST(CliOutputs, RunOnAFullDiskIsExitThreeNamingTheFinalFileAndKeepsThePreviousRun) {
  const fs::path dir = fresh("run_full");
  ScratchMount tiny(dir / "tiny", "256k");
  if (!tiny.error().empty()) GTEST_SKIP() << tiny.error();
  const fs::path out = dir / "tiny" / "out";
  Result r = run("run " + scenario("impulse_1N.yaml") + " --out " + out.string());  // one trace: fits
  ASSERT_EQ(r.code, 0) << r.out;
  const Snapshot before = snapshot(out);
  const std::string timing = slurp(out / "timing.csv");
  r = run("run " + scenario("render_example.yaml") + " --out " + out.string());  // eight 5 s traces: do not fit
  EXPECT_EQ(r.code, 3) << r.out;
  const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
  EXPECT_EQ(last.rfind("ipbench: error: " + out.string() + "/", 0), 0u) << r.out;
  EXPECT_NE(last.find(": cannot write: No space left on device\n"), std::string::npos) << r.out;
  EXPECT_EQ(last.find(".staging"), std::string::npos) << "names the final path, not the staging one: " << last;
  EXPECT_EQ(snapshot(out), before);
  EXPECT_EQ(slurp(out / "timing.csv"), timing);
  EXPECT_FALSE(holds_temporaries(dir / "tiny")) << ::testing::PrintToString(tree(dir / "tiny"));
  // A disk that is full from the start is refused before any computing.
  std::ofstream(dir / "tiny" / "fill", std::ios::binary) << std::string(512 * 1024, 'f');
  r = run("run " + kEight + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find(out.string() + ": cannot write in " + (dir / "tiny").string() + ": No space left on device"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(snapshot(out), before);
  EXPECT_FALSE(holds_temporaries(dir / "tiny")) << ::testing::PrintToString(tree(dir / "tiny"));
}

TEST(CliOutputs, ASecondRunReplacesTheWholeFolder) {
  const fs::path dir = fresh("run_replaces");
  const fs::path out = dir / "out";
  ASSERT_EQ(run("run " + kEight + " --out " + out.string()).code, 0);
  EXPECT_TRUE(fs::exists(out / "kfmpc" / "trace.csv"));
  const Result r = run("run " + kEight + " --controller lqr --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/lqr", "out/lqr/trace.csv", "out/metrics.json",
                                                 "out/resolved_scenario.yaml", "out/timing.csv"}));
  // A folder that is not an ipbench output is never replaced: bad input, before computing, nothing touched.
  ipbench::test::write_file(dir / "mine" / "notes.txt", "precious");
  const Result mine = run("run " + kEight + " --out " + (dir / "mine").string());
  EXPECT_EQ(mine.code, 2) << mine.out;
  EXPECT_EQ(std::count(mine.out.begin(), mine.out.end(), '\n'), 1) << mine.out;
  EXPECT_NE(mine.out.find((dir / "mine").string() + ": the folder exists and holds no metrics.json"), std::string::npos)
      << mine.out;
  EXPECT_EQ(tree(dir / "mine"), (std::vector<std::string>{"notes.txt"}));
}

TEST(CliOutputs, Table4ReplacesEachPresetFolderAsAUnit) {
  const fs::path dir = fresh("table4_unit");
  // An earlier run's ctms folder with figures and a stray entry, and a paper folder this run does not write.
  ipbench::test::write_file(dir / "t4" / "ctms" / "table4.json", "{}");
  ipbench::test::write_file(dir / "t4" / "ctms" / "figures" / "fig5_states.png", "old figure");
  ipbench::test::write_file(dir / "t4" / "ctms" / "stray" / "x.csv", "old");
  ipbench::test::write_file(dir / "t4" / "paper" / "table4.json", "{\"paper\": 1}");
  const Result r = run("table4 --spec " + kSmallSpec + " --preset ctms --no-figures --jobs 2 --out " + (dir / "t4").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(tree(dir / "t4"),
            (std::vector<std::string>{"ctms", "ctms/provenance.json", "ctms/resolved_scenario.yaml",
                                      "ctms/resolved_table4_spec.yaml", "ctms/table4.csv", "ctms/table4.json",
                                      "ctms/table4.md", "ctms/timing.csv", "paper", "paper/table4.json"}));
  EXPECT_EQ(slurp(dir / "t4" / "paper" / "table4.json"), "{\"paper\": 1}");
}

TEST(CliOutputs, Table4IntoAReadOnlyMountIsRefusedBeforeComputing) {
  const fs::path dir = fresh("table4_read_only");
  ScratchMount ro(dir / "ro", "64k", true);
  if (!ro.error().empty()) GTEST_SKIP() << ro.error();
  const std::string common = "table4 --spec " + kSmallSpec + " --preset ctms --no-figures --jobs 1";
  const fs::path out = dir / "ro" / "t4";
  Result r = run(common + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(r.out, "ipbench: error: " + (out / "ctms").string() + ": cannot create the folder " + out.string() +
                       ": Read-only file system\n");  // the only line: no work list, no progress
  r = run(common + " --shard 2/4 --out " + (dir / "ro").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(r.out, "ipbench: error: " + (dir / "ro" / "shard-2-of-4.json").string() + ": cannot write in " +
                       (dir / "ro").string() + ": Read-only file system\n");
  EXPECT_TRUE(fs::is_empty(dir / "ro"));
}

TEST(CliOutputs, ASecondConcurrentWriterIsRefusedWithOneLineNamingTheFolderAndTheOtherPid) {
  const fs::path dir = fresh("concurrent");
  const fs::path out = dir / "out", lock = dir / ".out.lock";
  // A slow first writer: eight controllers for 60 s of simulated time on one worker.
  const pid_t first = spawn("run " + scenario("render_example.yaml") + " --set duration_s=60 --jobs 1 --out " +
                                out.string(),
                            dir / "first.log");
  ASSERT_GT(first, 0);
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (slurp(lock).empty() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(slurp(lock), std::to_string(first) + "\n") << slurp(dir / "first.log");
  const Result second = run("run " + kEight + " --out " + out.string());
  EXPECT_EQ(second.code, 3) << second.out;
  EXPECT_EQ(second.out, "ipbench: error: " + out.string() + ": another ipbench (pid " + std::to_string(first) +
                            ") is writing it; wait for that one to finish or choose another output\n");
  ::kill(first, SIGKILL);
  EXPECT_EQ(wait_exit(first), -SIGKILL);
  // The killed writer left its staging and lock file; the next writer cleans up after it.
  EXPECT_TRUE(fs::exists(dir / ".out.staging"));
  const Result third = run("run " + kEight + " --out " + out.string());
  EXPECT_EQ(third.code, 0) << third.out;
  EXPECT_FALSE(fs::exists(dir / ".out.staging"));
  EXPECT_FALSE(fs::exists(lock));
}

TEST(CliOutputs, ASigkillAtAnyMomentLeavesTheOldFolderOrTheNewOneWhole) {
  const fs::path dir = fresh("kill");
  const fs::path old_copy = dir / "old_copy", reference = dir / "new_reference", out = dir / "work" / "out";
  const fs::path staging = dir / "work" / ".out.staging";
  // The old folder: eight controllers. The new one: two controllers and another duration, so every file differs
  // and six trace folders must disappear.
  ASSERT_EQ(run("run " + kEight + " --out " + old_copy.string()).code, 0);
  const std::string next = "run " + scenario("render_example.yaml") + " --controller lqr --controller pid " +
                           "--set duration_s=1.5 --out ";
  const auto start = Clock::now();
  ASSERT_EQ(run(next + reference.string()).code, 0);
  const double run_s = std::chrono::duration<double>(Clock::now() - start).count();
  const Snapshot old_snap = snapshot(old_copy), new_snap = snapshot(reference);
  ASSERT_NE(old_snap, new_snap);

  std::mt19937 random(2024);
  int kept_old = 0, got_new = 0;
  double write_phase_s = 0.002;
  for (int i = 0; i < 24; ++i) {
    fs::remove_all(out);  // what a previous kill left beside it stays: the next writer must repair it
    fs::create_directories(out.parent_path());
    fs::copy(old_copy, out, fs::copy_options::recursive);
    // A staging folder left by the last kill would look like this writer's: the write-phase kills start clean.
    if (i % 2 == 0) fs::remove_all(staging);
    const pid_t pid = spawn(next + out.string(), dir / "kill.log");
    ASSERT_GT(pid, 0);
    const auto spawned = Clock::now();
    if (i % 2 == 0) {
      // In the write phase: from the first staged file, a random moment within the phase's measured length.
      while (!has_entries(staging) && Clock::now() - spawned < std::chrono::seconds(30)) {
      }
      const auto writing = Clock::now();
      if (i == 0) {  // the first one measures the write phase and is not killed
        EXPECT_EQ(wait_exit(pid), 0) << slurp(dir / "kill.log");
        write_phase_s = std::max(1e-4, std::chrono::duration<double>(Clock::now() - writing).count());
        EXPECT_EQ(snapshot(out), new_snap);
        continue;
      }
      std::this_thread::sleep_for(
          std::chrono::duration<double>(std::uniform_real_distribution<double>(0, write_phase_s)(random)));
    } else {
      std::this_thread::sleep_for(
          std::chrono::duration<double>(std::uniform_real_distribution<double>(0, 1.2 * run_s)(random)));
    }
    ::kill(pid, SIGKILL);
    wait_exit(pid);
    const Snapshot now = snapshot(out);
    const bool is_old = now == old_snap, is_new = now == new_snap;
    EXPECT_TRUE(is_old || is_new) << "kill " << i << " left a mixed folder: " << ::testing::PrintToString(tree(out));
    EXPECT_FALSE(holds_temporaries(out)) << ::testing::PrintToString(tree(out));
    kept_old += is_old;
    got_new += is_new;
  }
  std::cout << "kills: " << kept_old << " left the old folder, " << got_new << " the new one (write phase "
            << write_phase_s * 1e3 << " ms, run " << run_s << " s)\n";
  // After the last kill the next writer repairs and replaces; nothing is left beside the folder.
  ASSERT_EQ(run(next + out.string()).code, 0);
  EXPECT_EQ(snapshot(out), new_snap);
  EXPECT_EQ(tree(dir / "work").size(), new_snap.size() + 1) << ::testing::PrintToString(tree(dir / "work"));
}
