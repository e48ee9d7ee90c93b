// The process pool: results in item order as with threads, and an item whose worker crashes, hangs or runs out of
// memory fails alone with the right reason while the items after it still run (in fresh workers).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "api/config.hpp"
#include "engine/process_pool.hpp"
#include "sim/run_watch.hpp"

using namespace ipbench;
using engine::IsolatedResult;

namespace {

engine::IsolationOptions quiet_isolation(std::ostream* output = nullptr) {
  engine::IsolationOptions iso;
  iso.worker_memory_MiB = 256;
  static std::ostringstream sink;
  iso.worker_output = output ? output : &sink;
  return iso;
}

std::string text(std::size_t i) { return "item " + std::to_string(i); }

}  // namespace

TEST(ProcessPool, ResultsComeBackInItemOrderAsWithThreads) {
  for (int jobs : {1, 2, 3}) {
    const std::vector<IsolatedResult> out = engine::map_isolated(
        25,
        [](std::size_t i) {
          std::this_thread::sleep_for(std::chrono::microseconds(250 - 10 * static_cast<int>(i)));
          return text(i);
        },
        {.jobs = jobs}, quiet_isolation());
    ASSERT_EQ(out.size(), 25u);
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_FALSE(out[i].failure) << i;
      EXPECT_EQ(out[i].bytes, text(i)) << "jobs " << jobs;
    }
  }
}

TEST(ProcessPool, ACrashingItemFailsAloneWithItsSignalAndLaterItemsRun) {
  const std::vector<IsolatedResult> out = engine::map_isolated(
      8,
      [](std::size_t i) {
        if (i == 2) std::raise(SIGSEGV);
        if (i == 5) std::abort();
        return text(i);
      },
      {.jobs = 2}, quiet_isolation());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i == 2 || i == 5) {
      ASSERT_TRUE(out[i].failure) << i;
      EXPECT_EQ(out[i].failure->reason, sim::FailureReason::controller_crashed);
      EXPECT_NE(out[i].failure->detail.find(i == 2 ? "SIGSEGV" : "SIGABRT"), std::string::npos) << out[i].failure->detail;
    } else {
      EXPECT_FALSE(out[i].failure) << i;
      EXPECT_EQ(out[i].bytes, text(i));
    }
  }
}

TEST(ProcessPool, AnItemOverItsDeadlineIsStoppedAsATimeout) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<IsolatedResult> out = engine::map_isolated(
      3,
      [](std::size_t i) {
        if (i == 1) {
          const sim::WatchedCall watched(sim::RunWatch::configuring, 0.3);
          for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
        }
        return text(i);
      },
      {.jobs = 1}, quiet_isolation());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  ASSERT_TRUE(out[1].failure);
  EXPECT_EQ(out[1].failure->reason, sim::FailureReason::controller_timeout);
  EXPECT_NE(out[1].failure->detail.find("configure()"), std::string::npos) << out[1].failure->detail;
  EXPECT_EQ(out[0].bytes, text(0));
  EXPECT_EQ(out[2].bytes, text(2));
}

TEST(ProcessPool, AnItemOverItsMemoryLimitRunsOutOfMemoryAndTheNextWorkerStartsClean) {
#ifdef IPBENCH_SANITIZED
  GTEST_SKIP() << "no address-space limit under the address sanitizer";
#endif
  const std::vector<IsolatedResult> out = engine::map_isolated(
      4,
      [](std::size_t i) {
        if (i == 1) {
          std::vector<std::vector<char>> hoard;
          for (;;) hoard.emplace_back(32 << 20, 'x');  // bad_alloc at the worker's limit
        }
        return std::string(100 << 20, 'y').substr(0, 4) + text(i);  // 100 MiB: fits only a clean worker
      },
      {.jobs = 1}, quiet_isolation());
  ASSERT_TRUE(out[1].failure);
  EXPECT_EQ(out[1].failure->reason, sim::FailureReason::controller_out_of_memory);
  for (std::size_t i : {0u, 2u, 3u}) EXPECT_EQ(out[i].bytes, "yyyy" + text(i)) << i;
}

TEST(ProcessPool, ThrownErrorsComeBackWithTheirTypeLowestIndexFirst) {
  auto work = [](std::size_t i) -> std::string {
    if (i == 6) throw std::runtime_error("six");
    if (i == 3) throw ConfigError("x.yaml:3: three");
    return text(i);
  };
  try {
    engine::map_isolated(10, work, {.jobs = 2}, quiet_isolation());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "x.yaml:3: three");
  }
}

TEST(ProcessPool, WorkerOutputIsForwardedWithTheItemsLabelAndCapped) {
  std::ostringstream forwarded;
  engine::IsolationOptions iso = quiet_isolation(&forwarded);
  iso.label = [](std::size_t i) { return "label-" + std::to_string(i); };
  const std::vector<IsolatedResult> out = engine::map_isolated(
      2,
      [](std::size_t i) {
        if (i == 0) std::printf("hello from the worker\n");
        if (i == 1)
          for (int k = 0; k < 5000; ++k) std::printf("flood line %d\n", k);
        return text(i);
      },
      {.jobs = 1}, iso);
  EXPECT_EQ(out[1].bytes, text(1));
  const std::string f = forwarded.str();
  EXPECT_NE(f.find("[label-0] hello from the worker"), std::string::npos) << f.substr(0, 400);
  EXPECT_NE(f.find("more bytes of worker output not shown"), std::string::npos);
  EXPECT_LT(f.size(), 20000u);  // capped: not all 5000 lines
}

TEST(ProcessPool, MapContainedGivesTheSameResultsInBothModesAndReportsEachOne) {
  const engine::Codec<int> codec{[](const int& v) { return std::to_string(v); },
                                 [](const std::string& s) { return std::stoi(s); },
                                 [](std::size_t, const engine::WorkerFailure&) { return -1; }};
  for (auto mode : {engine::Isolation::process, engine::Isolation::none}) {
    engine::IsolationOptions iso = quiet_isolation();
    iso.mode = mode;
    std::vector<int> seen(12, 0);
    const std::vector<int> out = engine::map_contained<int>(
        12, [](std::size_t i) { return static_cast<int>(3 * i); }, codec, {.jobs = 2}, iso,
        [&](std::size_t i, const int& v) { seen[i] = v + 1; });
    for (std::size_t i = 0; i < 12; ++i) {
      EXPECT_EQ(out[i], static_cast<int>(3 * i));
      EXPECT_EQ(seen[i], static_cast<int>(3 * i) + 1);
    }
  }
}

TEST(ProcessPool, RunResultsCrossTheBoundaryUnchanged) {
  sim::RunResult r;
  r.columns = {"t", "x"};
  r.data = {0.0, 0.1, 0.001, -0.25};
  r.rows = 2;
  r.metrics.settled = true;
  r.metrics.settling_time_s = 0.397;
  r.metrics.max_abs_u = 0.911;
  r.failure = sim::FailureReason::controller_nan;
  r.failure_time_s = 2.5;
  r.failure_detail = "compute() returned u = nan N";
  r.controller_statistics = {{"qp_iterations", 12.0}};
  const sim::RunResult back = engine::decode_run(engine::encode_run(r));
  EXPECT_EQ(back.columns, r.columns);
  EXPECT_EQ(back.data, r.data);
  EXPECT_EQ(back.rows, r.rows);
  EXPECT_EQ(back.metrics.settling_time_s, r.metrics.settling_time_s);
  EXPECT_EQ(back.metrics.max_abs_u, r.metrics.max_abs_u);
  EXPECT_TRUE(back.metrics.settled);
  EXPECT_EQ(back.failure, r.failure);
  EXPECT_EQ(back.failure_time_s, r.failure_time_s);
  EXPECT_EQ(back.failure_detail, r.failure_detail);
  EXPECT_EQ(back.controller_statistics, r.controller_statistics);
}
