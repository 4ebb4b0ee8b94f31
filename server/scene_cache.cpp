#include "scene_cache.hpp"

#include <cstring>
#include <type_traits>

namespace frogger::server {

namespace {

template <typename T>
void append_bytes(std::string& key, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  key.append(bytes, sizeof(T));
}

}  // namespace

std::string scene_key(const RobotModel* robot, const ObjectModel* object,
                      const Eigen::Isometry3d& X_WO, const RefineOptions& options) {
  std::string key;
  key.reserve(256);
  append_bytes(key, robot);
  append_bytes(key, object);
  for (int i = 0; i < 16; ++i) append_bytes(key, X_WO.matrix().data()[i]);
  // Field by field: the struct has padding, whose bytes are unspecified.
  append_bytes(key, options.method);
  append_bytes(key, options.friction_coefficient);
  append_bytes(key, options.pyramid_sides);
  append_bytes(key, options.min_normalized_min_weight);
  append_bytes(key, options.min_distance);
  append_bytes(key, options.fingertip_penetration);
  append_bytes(key, options.activation_distance);
  append_bytes(key, options.table);
  const RefineTolerances& t = options.tolerances;
  for (double value : {t.joint_limits, t.surface, t.collision, t.min_weight, t.force_closure,
                       t.coupling, t.edge_margin}) {
    append_bytes(key, value);
  }
  append_bytes(key, options.xtol_rel);
  append_bytes(key, options.xtol_abs);
  append_bytes(key, options.max_evaluations);
  append_bytes(key, options.solve_time_limit_s);
  append_bytes(key, options.trial_time_limit_s);
  append_bytes(key, options.max_solves_per_trial);
  append_bytes(key, options.hessian_method);
  append_bytes(key, options.seed);
  append_bytes(key, options.edge_margin);
  return key;
}

SceneCache::SceneCache(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

std::shared_ptr<ScenePool> SceneCache::get(const RobotModelPtr& robot,
                                           const std::shared_ptr<const ObjectModel>& object,
                                           const Eigen::Isometry3d& X_WO,
                                           const RefineOptions& options) {
  const std::string key = scene_key(robot.get(), object.get(), X_WO, options);
  {
    std::lock_guard lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      ++hits_;
      lru_.splice(lru_.begin(), lru_, it->second.position);
      return it->second.pool;
    }
    ++misses_;
  }
  // Built outside the lock: a scene (collision geometry) takes milliseconds.
  auto pool = std::make_shared<ScenePool>(RefineScene::create(robot, object, X_WO, options));
  std::lock_guard lock(mutex_);
  if (auto it = entries_.find(key); it != entries_.end()) return it->second.pool;
  lru_.push_front(key);
  entries_.emplace(key, Entry{pool, lru_.begin()});
  while (entries_.size() > capacity_) {
    entries_.erase(lru_.back());
    lru_.pop_back();
  }
  return pool;
}

std::size_t SceneCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}
std::size_t SceneCache::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}
std::size_t SceneCache::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

}  // namespace frogger::server
