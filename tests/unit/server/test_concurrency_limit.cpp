// ConcurrencyLimit: at most `limit` permits at once, refused (not waited for) beyond it,
// released when a permit dies or is moved out of; under contention from many threads the count
// never exceeds the limit and returns to zero.
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "concurrency_limit.hpp"

namespace frogger::server {
namespace {

TEST(ConcurrencyLimit, RefusesBeyondTheLimitAndReleasesOnDestruction) {
  ConcurrencyLimit limit(2);
  std::optional<ConcurrencyLimit::Permit> a = limit.try_acquire();
  std::optional<ConcurrencyLimit::Permit> b = limit.try_acquire();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(limit.in_flight(), 2u);
  EXPECT_FALSE(limit.try_acquire().has_value());
  EXPECT_EQ(limit.in_flight(), 2u);  // a refusal takes nothing
  a.reset();
  EXPECT_EQ(limit.in_flight(), 1u);
  std::optional<ConcurrencyLimit::Permit> c = limit.try_acquire();
  EXPECT_TRUE(c.has_value());
  {
    ConcurrencyLimit::Permit moved(std::move(*c));  // the moved-from permit releases nothing
    c.reset();
    EXPECT_EQ(limit.in_flight(), 2u);
  }
  EXPECT_EQ(limit.in_flight(), 1u);
  b.reset();
  EXPECT_EQ(limit.in_flight(), 0u);
}

TEST(ConcurrencyLimit, NeverExceedsTheLimitUnderContention) {
  ConcurrencyLimit limit(3);
  std::atomic<int> holders{0};
  std::atomic<int> most{0};
  std::atomic<int> granted{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 2000; ++i) {
        std::optional<ConcurrencyLimit::Permit> permit = limit.try_acquire();
        if (!permit) continue;
        granted.fetch_add(1);
        const int now = holders.fetch_add(1) + 1;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        std::this_thread::yield();
        holders.fetch_sub(1);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_LE(most.load(), 3);
  EXPECT_GE(most.load(), 1);
  EXPECT_GT(granted.load(), 0);
  EXPECT_EQ(limit.in_flight(), 0u);
}

}  // namespace
}  // namespace frogger::server
