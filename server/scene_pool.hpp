#pragma once
// ScenePool: one RefineScene (robot, object, X_WO, options) and the per-thread state that works
// on it — RefineWorkspaces (with a KinematicsData for Evaluate and a SamplerWorkspace for
// Generate) kept in a free list. A worker borrows one for a candidate and gives it back after,
// so in steady state no workspace is built per candidate and nothing is allocated per
// evaluation; the pool grows to the number of workers that use the scene at once.
//
// Memory: each workspace the pool builds (and its sampler) is charged first through `charge`
// (workspace_memory_bytes each), which throws CacheBudgetError when the server's budget has no
// room; the pool keeps the total it was charged, for the SceneCache to discharge when it drops
// the pool.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "refine/refiner.hpp"
#include "robot/kinematics_data.hpp"
#include "sampler/heuristic_sampler.hpp"

namespace frogger::server {

/// The mutable state one worker needs for one candidate on a scene.
struct SceneWorkspace {
  explicit SceneWorkspace(const RefineScenePtr& scene);

  RefineWorkspace refine;
  KinematicsData kinematics;  ///< Configuration → q for Evaluate
  std::optional<SamplerWorkspace> sampler;  ///< built on the first Generate trial
};

class ScenePool {
 public:
  /// Charges bytes to the budget or throws CacheBudgetError.
  using Charge = std::function<void(std::size_t)>;

  /// `charge` null: nothing is charged (tests).
  explicit ScenePool(RefineScenePtr scene, Charge charge = {});

  /// A workspace borrowed from the pool; returned to it when the lease dies.
  class Lease {
   public:
    Lease(ScenePool& pool, std::unique_ptr<SceneWorkspace> workspace)
        : pool_(&pool), workspace_(std::move(workspace)) {}
    Lease(Lease&&) = default;
    Lease& operator=(Lease&&) = delete;
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() {
      if (workspace_) pool_->give_back(std::move(workspace_));
    }
    SceneWorkspace& operator*() { return *workspace_; }
    SceneWorkspace* operator->() { return workspace_.get(); }

   private:
    ScenePool* pool_;
    std::unique_ptr<SceneWorkspace> workspace_;
  };

  /// A free workspace, or a new one when all are in use (charged first: CacheBudgetError when
  /// it does not fit).
  Lease borrow();

  /// The heuristic sampler of the scene (method.md §8), built once on first use. Throws
  /// InputError when the scene does not admit one.
  const HeuristicSampler& sampler();

  const RefineScenePtr& scene() const { return scene_; }
  /// Workspaces built so far (borrowed or free).
  std::size_t workspaces_built() const;
  /// Bytes charged so far through `charge` (workspaces, sampler) plus those added by the owner.
  std::size_t charged_bytes() const { return charged_.load(); }
  void add_charged(std::size_t bytes) { charged_ += bytes; }

 private:
  void give_back(std::unique_ptr<SceneWorkspace> workspace);

  const RefineScenePtr scene_;
  const Charge charge_;
  std::atomic<std::size_t> charged_{0};
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<SceneWorkspace>> free_;
  std::size_t built_ = 0;
  std::mutex sampler_mutex_;
  std::optional<HeuristicSampler> sampler_;
};

}  // namespace frogger::server
