#include "scene_pool.hpp"

#include "refine/trial_loop.hpp"

namespace frogger::server {

SceneWorkspace::SceneWorkspace(const RefineScenePtr& scene)
    : refine(scene), kinematics(scene->robot()) {}

ScenePool::ScenePool(RefineScenePtr scene) : scene_(std::move(scene)) {}

ScenePool::Lease ScenePool::borrow() {
  {
    std::lock_guard lock(mutex_);
    if (!free_.empty()) {
      std::unique_ptr<SceneWorkspace> workspace = std::move(free_.back());
      free_.pop_back();
      return Lease(*this, std::move(workspace));
    }
    ++built_;
  }
  // Built outside the lock: other workers keep borrowing meanwhile.
  return Lease(*this, std::make_unique<SceneWorkspace>(scene_));
}

void ScenePool::give_back(std::unique_ptr<SceneWorkspace> workspace) {
  std::lock_guard lock(mutex_);
  free_.push_back(std::move(workspace));
}

std::size_t ScenePool::workspaces_built() const {
  std::lock_guard lock(mutex_);
  return built_;
}

const HeuristicSampler& ScenePool::sampler() {
  std::lock_guard lock(sampler_mutex_);
  if (!sampler_) sampler_.emplace(make_sampler(*scene_));
  return *sampler_;
}

}  // namespace frogger::server
