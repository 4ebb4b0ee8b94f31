// WorkerPool: runs every job, admits batches all-or-nothing under the queue limit, drains on stop.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "worker_pool.hpp"

namespace frogger::server {
namespace {

TEST(WorkerPool, RunsEveryJobOnSeveralThreads) {
  std::atomic<int> done{0};
  std::mutex mutex;
  std::vector<std::thread::id> ids;
  {
    WorkerPool pool(3, 1000);
    std::vector<WorkerPool::Job> jobs;
    for (int i = 0; i < 300; ++i) {
      jobs.push_back([&] {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        std::lock_guard lock(mutex);
        ids.push_back(std::this_thread::get_id());
        ++done;
      });
    }
    ASSERT_TRUE(pool.try_submit(jobs));
    EXPECT_TRUE(jobs.empty());
  }  // the destructor drains the queue
  EXPECT_EQ(done.load(), 300);
  std::sort(ids.begin(), ids.end());
  EXPECT_GT(std::unique(ids.begin(), ids.end()) - ids.begin(), 1);
}

TEST(WorkerPool, RefusesBatchesBeyondTheQueueLimitAsAWhole) {
  WorkerPool pool(1, 4);
  std::mutex mutex;
  std::condition_variable released_cv;
  bool released = false;
  std::atomic<int> done{0};
  auto blocker = [&] {
    std::unique_lock lock(mutex);
    released_cv.wait(lock, [&] { return released; });
    ++done;
  };
  ASSERT_TRUE(pool.try_submit(blocker));
  while (pool.busy() == 0) std::this_thread::yield();  // the worker holds the blocker

  std::vector<WorkerPool::Job> five(5, [&] { ++done; });
  EXPECT_FALSE(pool.try_submit(five));  // 5 > 4: nothing queued
  EXPECT_EQ(five.size(), 5u);
  EXPECT_EQ(pool.queued(), 0u);
  std::vector<WorkerPool::Job> four(4, [&] { ++done; });
  EXPECT_TRUE(pool.try_submit(four));
  EXPECT_EQ(pool.queued(), 4u);
  EXPECT_FALSE(pool.try_submit([&] { ++done; }));
  {
    std::lock_guard lock(mutex);
    released = true;
  }
  released_cv.notify_all();
  pool.stop();
  EXPECT_EQ(done.load(), 5);
  EXPECT_FALSE(pool.try_submit([] {}));  // stopped
}

TEST(WorkerPool, RejectsZeroSizes) {
  EXPECT_THROW(WorkerPool(0, 1), std::invalid_argument);
  EXPECT_THROW(WorkerPool(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace frogger::server
