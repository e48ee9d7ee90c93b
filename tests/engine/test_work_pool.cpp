// The worker pool: results in item order for any worker count, the lowest failing item's error, cancellation.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "engine/work_pool.hpp"

using namespace ipbench;

TEST(WorkPool, ResultsComeBackInItemOrderForAnyWorkerCount) {
  for (int jobs : {1, 2, 3, 8}) {
    // Later items finish first: order must come from the index, not from completion.
    const std::vector<int> out = engine::map_work<int>(
        40,
        [](std::size_t i) {
          std::this_thread::sleep_for(std::chrono::microseconds(40 - static_cast<int>(i)));
          return static_cast<int>(i * i);
        },
        {.jobs = jobs});
    ASSERT_EQ(out.size(), 40u) << jobs;
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], static_cast<int>(i * i)) << "jobs " << jobs;
  }
}

TEST(WorkPool, EveryItemRunsExactlyOnce) {
  std::vector<std::atomic<int>> calls(500);
  engine::run_work(calls.size(), [&](std::size_t i) { calls[i].fetch_add(1); }, {.jobs = 4});
  for (std::size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << i;
}

TEST(WorkPool, NoItemsIsNoWork) {
  EXPECT_TRUE(engine::map_work<int>(0, [](std::size_t) { return 1; }, {.jobs = 3}).empty());
}

TEST(WorkPool, TheLowestFailingItemsErrorIsRethrownAndTheOthersStop) {
  for (int jobs : {1, 2, 4}) {
    std::atomic<int> started{0};
    try {
      engine::run_work(
          1000,
          [&](std::size_t i) {
            started.fetch_add(1);
            // Item 7 fails late, item 9 early: the error of the lower index wins whatever the timing.
            if (i == 7) {
              std::this_thread::sleep_for(std::chrono::milliseconds(20));
              throw std::runtime_error("item 7");
            }
            if (i == 9) throw std::invalid_argument("item 9");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          },
          {.jobs = jobs});
      ADD_FAILURE() << "no exception with " << jobs << " workers";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 7") << jobs << " workers";
    }
    // Workers take no new item once one failed (each may finish the one it holds).
    EXPECT_LT(started.load(), 100) << jobs << " workers";
  }
}

TEST(WorkPool, CancellationStopsTakingItemsAndSaysSo) {
  std::atomic<bool> cancel{false};
  std::atomic<int> done{0};
  try {
    engine::run_work(
        10000,
        [&](std::size_t i) {
          if (i == 20) cancel = true;
          std::this_thread::sleep_for(std::chrono::microseconds(200));
          done.fetch_add(1);
        },
        {.jobs = 2, .cancel = &cancel});
    ADD_FAILURE() << "cancelled work returned normally";
  } catch (const engine::WorkCancelled& e) {
    EXPECT_NE(std::string(e.what()).find("of 10000 items"), std::string::npos) << e.what();
  }
  EXPECT_LT(done.load(), 100);
}

TEST(WorkPool, ProgressReportsTheLastCount) {
  std::ostringstream log;
  engine::run_work(25, [](std::size_t) {}, {.jobs = 2, .unit = "runs", .progress = &log});
  EXPECT_NE(log.str().find("25/25 runs"), std::string::npos) << log.str();
}

TEST(WorkPool, JobsZeroMeansOnePerCore) {
  EXPECT_GE(engine::resolve_jobs(0), 1);
  EXPECT_EQ(engine::resolve_jobs(3), 3);
}
