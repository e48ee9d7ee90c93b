// Process isolation end to end: a plugin that crashes, aborts, hangs, eats memory, throws, returns NaN or floods
// stdout, run beside lqr by `ipbench run` and `ipbench table4`, fails alone with its reason; lqr's results are
// byte-identical to a run without it, and everything finishes within the deadlines.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "run_binary.hpp"

namespace fs = std::filesystem;
using ipbench::test::read_json;
using ipbench::test::run_command;
using ipbench::test::slurp;
using nlohmann::json;

namespace {

const std::string kBin = IPBENCH_BIN;
const std::string kFaulty = FAULTY_PLUGIN;
const std::string kSpec = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_spec.yaml";
// Deadlines short enough for a test, long enough for any honest controller. Under the sanitizers a crashing
// worker spends seconds symbolizing its report, which must not turn the crash into a timeout.
#ifdef IPBENCH_SANITIZED
const std::string kLimits = " --set control.step_deadline_s=6 --set control.configure_deadline_s=8"
                            " --set control.worker_memory_MiB=256";
#else
const std::string kLimits = " --set control.step_deadline_s=1 --set control.configure_deadline_s=3"
                            " --set control.worker_memory_MiB=256";
#endif

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Fault {
  std::string name;            // the plugin's `fault:` value
  std::string reason;          // expected failure_reason ("" = the run does not fail)
  std::string detail_has;      // a word the failure detail must contain
};

const Fault kFaults[] = {
    {"segfault", "controller_crashed", "SIGSEGV"},
    {"abort", "controller_crashed", "SIGABRT"},
    {"hang_compute", "controller_timeout", "control.step_deadline_s"},
    {"hang_configure", "controller_timeout", "configure()"},
    {"crash_configure", "controller_crashed", "configure()"},
    {"hang_destructor", "controller_timeout", "destructor"},
    {"alloc", "controller_out_of_memory", "memory"},
    {"throw", "controller_exception", "gave up"},
    {"nan", "controller_nan", "u = nan"},
    {"spam", "", ""},
};

void PrintTo(const Fault& f, std::ostream* os) { *os << f.name; }

// What the failure detail must contain. Under the sanitizers UBSan reports the null store first and ends the worker
// with exit status 1 instead of SIGSEGV: still controller_crashed, with the exit status in the detail.
std::string detail_expected(const Fault& f) {
#ifdef IPBENCH_SANITIZED
  if (f.name == "segfault") return "worker exited with status";
#endif
  return f.detail_has;
}

bool skip_fault(const Fault& f) {
#ifdef IPBENCH_SANITIZED
  // Under ASan there is no address-space limit (its shadow memory needs terabytes), so nothing stops the hoarder.
  return f.name == "alloc";
#else
  (void)f;
  return false;
#endif
}

std::string scenario(const fs::path& dir, const std::string& fault) {
  return ipbench::test::write_file(dir / "scenario.yaml",
                                   "name: isolation\nduration_s: 3.0\nplant: {preset: paper}\n"
                                   "sensors: {outputs: [x, theta], noise_percent: 1}\n"
                                   "disturbances:\n  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}\n"
                                   "controllers:\n  lqr: {}\n" +
                                       (fault.empty() ? std::string() : "  faulty: {fault: " + fault + "}\n"));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class IsolationRun : public ::testing::TestWithParam<Fault> {};

TEST_P(IsolationRun, OnlyTheFaultyControllerFailsAndLqrIsUntouched) {
  const Fault f = GetParam();
  if (skip_fault(f)) GTEST_SKIP() << "no memory limit under the address sanitizer";
  const fs::path base = fresh("run-alone-" + f.name), dir = fresh("run-" + f.name);
  const auto alone = run_command(kBin + " run " + scenario(base, "") + " --out " + (base / "out").string() + kLimits);
  ASSERT_EQ(alone.code, 0) << alone.out;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_command(kBin + " run " + scenario(dir, f.name) + " --plugin " + kFaulty + " --out " +
                             (dir / "out").string() + kLimits);
  EXPECT_LT(seconds_since(t0), 60.0);
  ASSERT_EQ(r.code, f.reason.empty() ? 0 : 1) << r.out;
  const json m = read_json(dir / "out" / "metrics.json");
  const json& faulty = m["controllers"]["faulty"];
  EXPECT_EQ(faulty["failure_reason"].get<std::string>(), f.reason) << faulty.dump(1);
  if (!f.reason.empty()) {
    EXPECT_NE(faulty["failure_detail"].get<std::string>().find(detail_expected(f)), std::string::npos) << faulty.dump(1);
    EXPECT_NE(r.out.find("faulty: FAILED"), std::string::npos) << r.out;  // one line names the culprit
  }
  const json lqr_alone = read_json(base / "out" / "metrics.json")["controllers"]["lqr"];
  EXPECT_EQ(m["controllers"]["lqr"].dump(), lqr_alone.dump());
  EXPECT_EQ(slurp(dir / "out" / "lqr" / "trace.csv"), slurp(base / "out" / "lqr" / "trace.csv"));
  if (f.name == "spam") EXPECT_NE(r.out.find("more bytes of worker output not shown"), std::string::npos);
}

class IsolationTable4 : public ::testing::TestWithParam<Fault> {};

// The ctms table of the small spec, for lqr alone and for lqr beside the faulty plugin.
std::string table4_args(const fs::path& out, bool with_faulty, const std::string& fault) {
  std::string a = kBin + " table4 --spec " + kSpec + " --preset ctms --no-figures --jobs 2 --controller lqr" + kLimits;
  if (with_faulty) a += " --plugin " + kFaulty + " --controller faulty --set controllers.faulty.fault=" + fault;
  return a + " --out " + out.string();
}

json row_values(const json& table, const std::string& controller) {
  json out = json::object();
  for (const auto& row : table["rows"]) out[row["metric"].get<std::string>()] = row["values"][controller];
  return out;
}

TEST_P(IsolationTable4, OnlyTheFaultyColumnFailsWithItsReasonInEveryOutput) {
  const Fault f = GetParam();
  if (skip_fault(f)) GTEST_SKIP() << "no memory limit under the address sanitizer";
  const fs::path alone = fresh("t4-alone-" + f.name), dir = fresh("t4-" + f.name);
  const auto a = run_command(table4_args(alone, false, ""));
  ASSERT_EQ(a.code, 0) << a.out;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_command(table4_args(dir, true, f.name));
  EXPECT_LT(seconds_since(t0), 120.0);
  ASSERT_EQ(r.code, f.reason.empty() ? 0 : 1) << r.out;
  const json table = read_json(dir / "ctms" / "table4.json");
  const json faulty = row_values(table, "faulty");
  EXPECT_EQ(row_values(table, "lqr").dump(), row_values(read_json(alone / "ctms" / "table4.json"), "lqr").dump());
  if (f.reason.empty()) {
    EXPECT_EQ(faulty["faulty_items"]["ours"].get<int>(), 0);
    return;
  }
  EXPECT_EQ(faulty["failure_reason"]["ours"].get<std::string>(), f.reason) << faulty.dump(1);
  EXPECT_GT(faulty["faulty_items"]["ours"].get<int>(), 0);
  EXPECT_NE(slurp(dir / "ctms" / "table4.csv").find("failure_reason,,faulty,," + f.reason), std::string::npos);
  const std::string md = slurp(dir / "ctms" / "table4.md");
  EXPECT_NE(md.find("Controller faults"), std::string::npos);
  EXPECT_NE(md.find(f.reason), std::string::npos);
  EXPECT_NE(table["controller_faults"]["faulty"]["first"]["detail"].get<std::string>().find(detail_expected(f)),
            std::string::npos)
      << table["controller_faults"].dump(1);
  EXPECT_NE(r.out.find("ctms/faulty FAILED"), std::string::npos) << r.out;
}

std::string fault_name(const ::testing::TestParamInfo<Fault>& info) { return info.param.name; }

}  // namespace

INSTANTIATE_TEST_SUITE_P(Faults, IsolationRun, ::testing::ValuesIn(kFaults), fault_name);
INSTANTIATE_TEST_SUITE_P(Faults, IsolationTable4, ::testing::ValuesIn(kFaults), fault_name);
