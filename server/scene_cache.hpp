#pragma once
// SceneCache: the ScenePools of the most recently used (robot, object, X_WO, options)
// combinations. Requests that share them (the usual case: a pipeline sends many batches for one
// object) reuse the scene and its warm workspaces.
//
// Memory: every scene (its CollisionScene with the object's FCL BVH, the sphere covers and
// samples: tens of MiB for a 50k-triangle mesh) and every workspace its pool builds is charged
// to the server's one budget (MemoryBudget, --cache-mb) before it is kept. To make room, pools
// that no request is using are dropped, least recently used first (and the budget evicts
// models that nothing uses); a scene or workspace that still cannot fit is refused with
// CacheBudgetError (RESOURCE_EXHAUSTED upstream). At most `capacity` pools are kept as well.
// Without a budget (tests), only the count bounds the cache. A pool charges its workspaces
// through the cache that made it, so pools must not outlive their cache (EngineCandidateSolver
// owns the cache, and every job holds the solver).

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "memory_estimates.hpp"
#include "refine/refine_options.hpp"
#include "scene_pool.hpp"

namespace frogger::server {

class SceneCache {
 public:
  explicit SceneCache(std::size_t capacity = 16);
  ~SceneCache();
  SceneCache(const SceneCache&) = delete;
  SceneCache& operator=(const SceneCache&) = delete;

  /// Charges scenes and workspaces to `budget` from now on (null: none). Call before serving.
  void set_budget(std::shared_ptr<MemoryBudget> budget);

  /// The pool for this combination, building the scene on a miss (RefineScene::create: throws
  /// InputError for options or poses the engine rejects; CacheBudgetError when it does not
  /// fit). Thread-safe; concurrent misses on the same key may build twice, and one is kept.
  std::shared_ptr<ScenePool> get(const RobotModelPtr& robot,
                                 const std::shared_ptr<const ObjectModel>& object,
                                 const Eigen::Isometry3d& X_WO, const RefineOptions& options);

  /// Drops the least recently used pool that no request is using and discharges its bytes.
  /// False when every cached pool is in use (or there is none).
  bool evict_one_unused();

  std::size_t size() const;
  std::size_t hits() const;
  std::size_t misses() const;
  /// Bytes charged for the cached pools (scenes, their workspaces and samplers).
  std::size_t charged_bytes() const;

 private:
  struct Entry {
    std::shared_ptr<ScenePool> pool;
    std::list<std::string>::iterator position;  // in lru_ (front: most recent)
  };

  // Charges `bytes`, dropping unused pools while it does not fit; throws CacheBudgetError
  // naming `what` and the budget when it still does not.
  void charge_locked(std::size_t bytes, const std::string& what);
  bool evict_one_unused_locked();
  void erase_locked(std::unordered_map<std::string, Entry>::iterator it);

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::shared_ptr<MemoryBudget> budget_;
  std::list<std::string> lru_;
  std::unordered_map<std::string, Entry> entries_;
  std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

/// The exact bytes that identify a scene: the model addresses (kept alive by the cached scene, so
/// they cannot be reused while it exists), X_WO and every engine option.
std::string scene_key(const RobotModel* robot, const ObjectModel* object,
                      const Eigen::Isometry3d& X_WO, const RefineOptions& options);

}  // namespace frogger::server
