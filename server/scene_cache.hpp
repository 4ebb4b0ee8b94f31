#pragma once
// SceneCache: the ScenePools of the most recently used (robot, object, X_WO, options)
// combinations. Requests that share them (the usual case: a pipeline sends many batches for one
// object) reuse the scene and its warm workspaces; the least recently used pool is dropped beyond
// `capacity` (jobs still running on it keep it alive through their shared_ptr).

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "refine/refine_options.hpp"
#include "scene_pool.hpp"

namespace frogger::server {

class SceneCache {
 public:
  explicit SceneCache(std::size_t capacity = 16);

  /// The pool for this combination, building the scene on a miss (RefineScene::create: throws
  /// InputError for options or poses the engine rejects). Thread-safe; concurrent misses on the
  /// same key may build twice, and one of the two is kept.
  std::shared_ptr<ScenePool> get(const RobotModelPtr& robot,
                                 const std::shared_ptr<const ObjectModel>& object,
                                 const Eigen::Isometry3d& X_WO, const RefineOptions& options);

  std::size_t size() const;
  std::size_t hits() const;
  std::size_t misses() const;

 private:
  struct Entry {
    std::shared_ptr<ScenePool> pool;
    std::list<std::string>::iterator position;  // in lru_ (front: most recent)
  };

  const std::size_t capacity_;
  mutable std::mutex mutex_;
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
