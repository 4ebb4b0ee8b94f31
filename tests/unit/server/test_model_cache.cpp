// ModelCache: content-addressed reuse, single flight, LRU eviction under a budget, pinning.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "model_cache.hpp"

namespace frogger::server {
namespace {

using Cache = ModelCache<std::shared_ptr<const int>>;

Cache::Builder builder(int value, std::size_t bytes, std::atomic<int>* builds = nullptr) {
  return [=] {
    if (builds) ++*builds;
    return Cache::Built{std::make_shared<const int>(value), bytes};
  };
}

TEST(ModelCache, SameIdIsBuiltOnceAndShared) {
  Cache cache(1000);
  std::atomic<int> builds{0};
  const auto first = cache.get_or_build("a", builder(1, 10, &builds));
  const auto second = cache.get_or_build("a", builder(2, 10, &builds));
  EXPECT_TRUE(first.built_now);
  EXPECT_FALSE(second.built_now);
  EXPECT_EQ(first.value.get(), second.value.get());  // the very same immutable model
  EXPECT_EQ(*second.value, 1);
  EXPECT_EQ(builds.load(), 1);
  EXPECT_EQ(cache.stats().hits, 1u);
  EXPECT_EQ(cache.stats().misses, 1u);
}

TEST(ModelCache, DifferentIdsAreDifferentEntries) {
  Cache cache(1000);
  cache.get_or_build("a", builder(1, 10));
  cache.get_or_build("b", builder(2, 10));
  EXPECT_EQ(**cache.find("a"), 1);
  EXPECT_EQ(**cache.find("b"), 2);
  EXPECT_FALSE(cache.find("c").has_value());
  EXPECT_EQ(cache.stats().entries, 2u);
}

TEST(ModelCache, ConcurrentRegistrationsOfTheSameContentBuildOnce) {
  Cache cache(1000);
  std::atomic<int> builds{0};
  auto slow = [&] {
    ++builds;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return Cache::Built{std::make_shared<const int>(7), 10};
  };
  constexpr int kThreads = 8;
  std::vector<const int*> seen(kThreads, nullptr);
  std::vector<bool> built(kThreads, false);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      const auto lookup = cache.get_or_build("same", slow);
      seen[static_cast<size_t>(i)] = lookup.value.get();
      built[static_cast<size_t>(i)] = lookup.built_now;
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(builds.load(), 1);
  int builders = 0;
  for (int i = 0; i < kThreads; ++i) {
    EXPECT_EQ(seen[static_cast<size_t>(i)], seen[0]);
    builders += built[static_cast<size_t>(i)] ? 1 : 0;
  }
  EXPECT_EQ(builders, 1);
}

TEST(ModelCache, FailedBuildReachesEveryWaiterAndIsNotCached) {
  Cache cache(1000);
  std::atomic<int> attempts{0};
  auto failing = [&]() -> Cache::Built {
    ++attempts;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    throw std::invalid_argument("bad mesh");
  };
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&] {
      try {
        cache.get_or_build("bad", failing);
      } catch (const std::invalid_argument&) {
        ++failures;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 4);
  EXPECT_LE(attempts.load(), 4);
  EXPECT_FALSE(cache.contains("bad"));
  // A later, good build of the same id succeeds.
  EXPECT_EQ(*cache.get_or_build("bad", builder(3, 1)).value, 3);
}

TEST(ModelCache, EvictsLeastRecentlyUsedUnderTheBudget) {
  Cache cache(30);
  cache.get_or_build("a", builder(1, 10));
  cache.get_or_build("b", builder(2, 10));
  cache.get_or_build("c", builder(3, 10));
  ASSERT_TRUE(cache.find("a").has_value());  // a is now the most recently used
  cache.get_or_build("d", builder(4, 10));   // over budget: b (least recent) goes
  EXPECT_FALSE(cache.contains("b"));
  EXPECT_TRUE(cache.contains("a"));
  EXPECT_TRUE(cache.contains("c"));
  EXPECT_TRUE(cache.contains("d"));
  cache.get_or_build("e", builder(5, 20));  // needs two slots: c, then a
  EXPECT_FALSE(cache.contains("c"));
  EXPECT_FALSE(cache.contains("a"));
  EXPECT_TRUE(cache.contains("d"));
  EXPECT_TRUE(cache.contains("e"));
  EXPECT_EQ(cache.stats().evictions, 3u);
  EXPECT_EQ(cache.stats().evictable_bytes, 30u);

  const auto listing = cache.snapshot();
  ASSERT_EQ(listing.size(), 2u);
  EXPECT_EQ(listing[0].id, "e");  // most recently used first
  EXPECT_EQ(listing[1].id, "d");
}

TEST(ModelCache, OversizedModelIsServedButNotKept) {
  Cache cache(10);
  const auto lookup = cache.get_or_build("huge", builder(9, 100));
  EXPECT_EQ(*lookup.value, 9);
  EXPECT_FALSE(cache.contains("huge"));
}

TEST(ModelCache, PinnedEntriesAreNeverEvictedNorCounted) {
  Cache cache(20);
  cache.insert_pinned("builtin", std::make_shared<const int>(0), 1000);
  cache.get_or_build("a", builder(1, 10));
  cache.get_or_build("b", builder(2, 10));
  cache.get_or_build("c", builder(3, 10));
  EXPECT_TRUE(cache.contains("builtin"));
  EXPECT_FALSE(cache.contains("a"));
  EXPECT_EQ(cache.stats().pinned_bytes, 1000u);
  EXPECT_EQ(cache.stats().evictable_bytes, 20u);
  EXPECT_EQ(cache.snapshot().front().id, "builtin");
  EXPECT_TRUE(cache.snapshot().front().pinned);
}

}  // namespace
}  // namespace frogger::server
