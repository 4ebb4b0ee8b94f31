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
  append_bytes(key, options.fingertip_penetration.has_value());
  append_bytes(key, options.fingertip_penetration.value_or(0.0));
  append_bytes(key, options.activation_distance);
  append_bytes(key, options.table);
  const RefineTolerances& t = options.tolerances;
  for (double value : {t.joint_limits, t.surface, t.collision, t.min_weight, t.force_closure,
                       t.coupling, t.edge_margin}) {
    append_bytes(key, value);
  }
  append_bytes(key, options.xtol_rel);
  append_bytes(key, options.xtol_abs);
  append_bytes(key, options.ftol_rel);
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

SceneCache::~SceneCache() {
  std::lock_guard lock(mutex_);
  while (!entries_.empty()) erase_locked(entries_.begin());
}

void SceneCache::set_budget(std::shared_ptr<MemoryBudget> budget) {
  std::lock_guard lock(mutex_);
  budget_ = std::move(budget);
}

void SceneCache::erase_locked(std::unordered_map<std::string, Entry>::iterator it) {
  if (budget_) budget_->discharge(it->second.pool->charged_bytes());
  lru_.erase(it->second.position);
  entries_.erase(it);
}

bool SceneCache::evict_one_unused_locked() {
  for (auto it = lru_.rbegin(); it != lru_.rend(); ++it) {
    const auto entry = entries_.find(*it);
    // Only this cache holds it: no request can be using it, and none can get it meanwhile (get
    // copies under this lock).
    if (entry->second.pool.use_count() == 1) {
      erase_locked(entry);
      return true;
    }
  }
  return false;
}

bool SceneCache::evict_one_unused() {
  std::lock_guard lock(mutex_);
  return evict_one_unused_locked();
}

void SceneCache::charge_locked(std::size_t bytes, const std::string& what) {
  if (!budget_) return;
  while (!budget_->charge(bytes)) {
    if (!evict_one_unused_locked()) {
      throw CacheBudgetError(what + " needs an estimated " + mebibytes(bytes) + ", which does not fit " +
                             budget_text(budget_->budget_bytes()) +
                             " next to the models and scenes in use; retry later, or raise --cache-mb");
    }
  }
}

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
  // Built outside the lock: a scene (collision geometry) takes milliseconds. Charged once
  // built, when its size is known: until then it exceeds the budget by at most one scene per
  // worker building one.
  RefineScenePtr scene = RefineScene::create(robot, object, X_WO, options);
  const std::size_t bytes = scene_memory_bytes(*scene);
  auto pool = std::make_shared<ScenePool>(std::move(scene), [this](std::size_t workspace_bytes) {
    std::lock_guard lock(mutex_);
    charge_locked(workspace_bytes, "a workspace");
  });
  std::lock_guard lock(mutex_);
  if (auto it = entries_.find(key); it != entries_.end()) return it->second.pool;
  charge_locked(bytes, "the scene of this robot and object (collision geometry)");
  pool->add_charged(bytes);
  lru_.push_front(key);
  entries_.emplace(key, Entry{pool, lru_.begin()});
  // Beyond the count too, drop unused pools from the least recently used end.
  while (entries_.size() > capacity_ && evict_one_unused_locked()) {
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
std::size_t SceneCache::charged_bytes() const {
  std::lock_guard lock(mutex_);
  std::size_t bytes = 0;
  for (const auto& [key, entry] : entries_) bytes += entry.pool->charged_bytes();
  return bytes;
}

}  // namespace frogger::server
