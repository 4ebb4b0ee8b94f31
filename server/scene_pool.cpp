#include "scene_pool.hpp"

#include "memory_estimates.hpp"
#include "refine/trial_loop.hpp"

namespace frogger::server {

SceneWorkspace::SceneWorkspace(const RefineScenePtr& scene)
    : refine(scene), kinematics(scene->robot()) {}

ScenePool::ScenePool(RefineScenePtr scene, Charge charge)
    : scene_(std::move(scene)), charge_(std::move(charge)) {}

ScenePool::Lease ScenePool::borrow() {
  {
    std::lock_guard lock(mutex_);
    if (!free_.empty()) {
      std::unique_ptr<SceneWorkspace> workspace = std::move(free_.back());
      free_.pop_back();
      return Lease(*this, std::move(workspace));
    }
  }
  // Charged and built outside the lock: other workers keep borrowing meanwhile.
  if (charge_) {
    const std::size_t bytes = workspace_memory_bytes(*scene_);
    charge_(bytes);  // throws CacheBudgetError: nothing was built
    charged_ += bytes;
  }
  {
    std::lock_guard lock(mutex_);
    ++built_;
  }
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
  if (!sampler_) {
    HeuristicSampler sampler = make_sampler(*scene_);  // InputError: nothing charged
    if (charge_) {
      const std::size_t bytes = sampler_memory_bytes(*scene_);
      charge_(bytes);
      charged_ += bytes;
    }
    sampler_.emplace(std::move(sampler));
  }
  return *sampler_;
}

}  // namespace frogger::server
