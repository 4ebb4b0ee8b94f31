// ModelCache: content-addressed reuse, single flight, LRU eviction under a budget, pinning,
// entries in use, reservations and charges of derived memory; SceneCache's charges to it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "model_cache.hpp"
#include "collision/object_geometry.hpp"
#include "model_registry.hpp"
#include "object/primitive_mesh.hpp"
#include "object/object_model.hpp"
#include "refine/refine_scene.hpp"
#include "robot/builtin_robots.hpp"
#include "scene_cache.hpp"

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


// In use: the value is held outside the cache (a request, a cached scene).
bool held_elsewhere(const std::shared_ptr<const int>& value) { return value.use_count() > 1; }

TEST(ModelCache, EntriesInUseAreNotEvictedAndWhatCannotFitIsRefused) {
  Cache cache(30, held_elsewhere);
  const auto a = cache.get_or_build("a", builder(1, 10)).value;  // held: in use
  cache.get_or_build("b", builder(2, 10));
  cache.get_or_build("c", builder(3, 10));
  cache.get_or_build("d", builder(4, 10));  // over budget: b goes, not a (least recent but in use)
  EXPECT_TRUE(cache.contains("a"));
  EXPECT_FALSE(cache.contains("b"));
  // 10 bytes in use (a) + 25 > 30: refused, and nothing is evicted for it.
  EXPECT_FALSE(cache.charge(25));
  EXPECT_TRUE(cache.contains("c"));
  EXPECT_TRUE(cache.contains("d"));
  // 20 fits once c and d go.
  ASSERT_TRUE(cache.charge(20));
  EXPECT_FALSE(cache.contains("c"));
  EXPECT_FALSE(cache.contains("d"));
  EXPECT_EQ(cache.stats().charged_bytes, 20u);
  EXPECT_EQ(cache.used_bytes(), 30u);
  EXPECT_FALSE(cache.reserve(1));  // full: a in use, the charge
  cache.discharge(20);
  EXPECT_TRUE(cache.reserve(20));
  EXPECT_EQ(cache.stats().reserved_bytes, 20u);
  cache.release(20);
  EXPECT_EQ(cache.used_bytes(), 10u);
}

TEST(ModelCache, AnEntryTakesItsReservationOverWithoutEvictingItself) {
  Cache cache(30, held_elsewhere);
  const auto a = cache.get_or_build("a", builder(1, 10)).value;  // in use
  ASSERT_TRUE(cache.reserve(20));
  // The build reserved 20 and its entry is 15: inserted in place of the reservation.
  const auto b = cache.get_or_build("b", [] { return Cache::Built{std::make_shared<const int>(2), 15, 20}; });
  EXPECT_TRUE(cache.contains("b"));
  EXPECT_EQ(cache.stats().reserved_bytes, 0u);
  EXPECT_EQ(cache.used_bytes(), 25u);
}

// SceneCache charges each scene and each workspace to the registry's budget, drops pools no
// request uses to make room, and refuses (CacheBudgetError naming the budget) what cannot fit
// next to the pools in use.
TEST(SceneCacheBudget, ScenesAndWorkspacesAreChargedToTheOneBudget) {
  const RobotModelPtr robot = load_builtin_robot("barrett_bh280");
  const auto object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  const RefineOptions options;
  const auto pose = [](double x) {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.translation() = Eigen::Vector3d(x, 0.0, 0.05);  // above the table
    return X_WO;
  };
  // One scene's size sets the budget: room for two scenes and their workspaces, not three.
  const std::size_t scene_bytes = scene_memory_bytes(*RefineScene::create(robot, object, pose(0.0), options));
  const std::size_t workspace_bytes =
      workspace_memory_bytes(*RefineScene::create(robot, object, pose(0.0), options));
  auto registry = std::make_shared<ModelRegistry>(2 * (scene_bytes + workspace_bytes) + scene_bytes / 2);
  SceneCache scenes(16);
  scenes.set_budget(registry);

  auto first = scenes.get(robot, object, pose(0.0), options);
  EXPECT_EQ(registry->stats().charged_bytes, scene_bytes);
  { const ScenePool::Lease lease = first->borrow(); }
  EXPECT_EQ(registry->stats().charged_bytes, scene_bytes + workspace_bytes);
  { const ScenePool::Lease lease = first->borrow(); }  // pooled: not charged again
  EXPECT_EQ(registry->stats().charged_bytes, scene_bytes + workspace_bytes);
  auto second = scenes.get(robot, object, pose(0.1), options);
  { const ScenePool::Lease lease = second->borrow(); }
  EXPECT_EQ(registry->stats().charged_bytes, 2 * (scene_bytes + workspace_bytes));
  EXPECT_EQ(scenes.charged_bytes(), registry->stats().charged_bytes);

  // Both pools in use: a third scene does not fit.
  try {
    scenes.get(robot, object, pose(0.2), options);
    FAIL() << "a third scene was cached past the budget";
  } catch (const CacheBudgetError& error) {
    EXPECT_NE(std::string(error.what()).find("--cache-mb"), std::string::npos) << error.what();
  }
  EXPECT_EQ(scenes.size(), 2u);

  // Released by its request, the least recently used pool makes room.
  first.reset();
  auto third = scenes.get(robot, object, pose(0.2), options);
  EXPECT_EQ(scenes.size(), 2u);
  EXPECT_LE(registry->stats().charged_bytes, registry->budget_bytes());
  EXPECT_EQ(scenes.charged_bytes(), registry->stats().charged_bytes);

  // A second workspace of a pool in use is refused the same way when nothing can make room.
  std::vector<ScenePool::Lease> held;
  bool refused = false;
  for (int i = 0; i < 10000 && !refused; ++i) {
    try {
      held.push_back(third->borrow());
    } catch (const CacheBudgetError& error) {
      refused = true;
      EXPECT_NE(std::string(error.what()).find("workspace"), std::string::npos) << error.what();
    }
  }
  EXPECT_TRUE(refused) << "workspaces were built past the budget";
  EXPECT_LE(registry->stats().charged_bytes, registry->budget_bytes());
  held.clear();
  // Dropping the cache gives everything back.
  second.reset();
  third.reset();
}

TEST(SceneCacheBudget, DroppedPoolsAreDischarged) {
  const RobotModelPtr robot = load_builtin_robot("barrett_bh280");
  const auto object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  auto registry = std::make_shared<ModelRegistry>(std::size_t{1} << 30);
  {
    SceneCache scenes(2);
    scenes.set_budget(registry);
    for (int i = 0; i < 4; ++i) {
      Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
      X_WO.translation() = Eigen::Vector3d(0.1 * i, 0.0, 0.05);
      auto pool = scenes.get(robot, object, X_WO, RefineOptions{});
      const ScenePool::Lease lease = pool->borrow();
    }
    EXPECT_EQ(scenes.size(), 2u);  // the count bound too
    EXPECT_EQ(scenes.charged_bytes(), registry->stats().charged_bytes);
    EXPECT_TRUE(scenes.evict_one_unused());
    EXPECT_EQ(scenes.size(), 1u);
    EXPECT_EQ(scenes.charged_bytes(), registry->stats().charged_bytes);
  }
  EXPECT_EQ(registry->stats().charged_bytes, 0u);
}

// The estimate registration uses before any scene exists (from the mesh's counts) is what a
// scene's FCL BVH of that mesh then takes (from FCL's own counts: one BV per node, 2·F − 1).
TEST(SceneCacheBudget, TheBvhEstimateFromCountsMatchesTheBuiltBvh) {
  const auto object = ObjectModel::from_mesh(
      tessellate(Primitive::ellipsoid(Eigen::Vector3d(0.05, 0.03, 0.02)), 0.004), "ellipsoid", MeshLoadOptions{});
  ASSERT_EQ(object->primitive(), nullptr);
  const RobotModelPtr robot = load_builtin_robot("barrett_bh280");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation().z() = 0.05;
  const RefineScenePtr scene = RefineScene::create(robot, object, X_WO, RefineOptions{});
  const auto& geometry = *scene->collision_scene()->object_geometry();
  const std::size_t from_counts = estimate_object_bvh_bytes(object->mesh().vertices.size(), object->mesh().faces.size());
  EXPECT_EQ(object_geometry_bytes(geometry), from_counts);
  EXPECT_GT(scene_memory_bytes(*scene), from_counts);  // plus the robot's samples and covers
}

}  // namespace
}  // namespace frogger::server
