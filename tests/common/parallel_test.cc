// ParallelFor: every index once, errors independent of scheduling, nested loops serial.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/parallel.h"

namespace bt {
namespace {

TEST(ParallelFor, EveryIndexRunsOnceIntoItsOwnSlot) {
  for (int jobs : {0, 1, 2, 7}) {
    std::vector<int> hits(100, 0);
    ParallelFor(hits.size(), ResolveJobs(jobs), [&](std::size_t i) { hits[i] += 1; });
    for (std::size_t i = 0; i < hits.size(); ++i)
      EXPECT_EQ(hits[i], 1) << "jobs " << jobs << " i " << i;
  }
  ParallelFor(0, 4, [](std::size_t) { FAIL() << "no task for n = 0"; });
}

TEST(ParallelFor, UsesSeveralThreadsAndNestedLoopsStaySerial) {
  std::mutex m;
  std::set<std::thread::id> outer, inner_per_task;
  std::atomic<int> inner_threads_max{0};
  ParallelFor(4, 2, [&](std::size_t) {
    {
      std::lock_guard<std::mutex> lock(m);
      outer.insert(std::this_thread::get_id());
    }
    std::set<std::thread::id> mine;
    std::mutex mm;
    ParallelFor(8, 4, [&](std::size_t) {
      std::lock_guard<std::mutex> lock(mm);
      mine.insert(std::this_thread::get_id());
    });
    int n = static_cast<int>(mine.size());
    int prev = inner_threads_max.load();
    while (n > prev && !inner_threads_max.compare_exchange_weak(prev, n)) {
    }
    // Slow enough that the second thread takes a task.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  });
  EXPECT_EQ(outer.size(), 2u);
  EXPECT_EQ(inner_threads_max.load(), 1);  // The nested loop ran in its caller's thread.
}

TEST(ParallelFor, RethrowsTheLowestFailingIndex) {
  for (int jobs : {1, 2, 3}) {
    try {
      ParallelFor(20, jobs, [](std::size_t i) {
        if (i == 5 || i == 13) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception, jobs " << jobs;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 5") << "jobs " << jobs;
    }
  }
}

TEST(ParallelFor, ResolveJobsKeepsPositiveAndFillsZero) {
  EXPECT_EQ(ResolveJobs(3), 3);
  EXPECT_GE(ResolveJobs(0), 1);
}

}  // namespace
}  // namespace bt
