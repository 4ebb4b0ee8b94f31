#pragma once
// EngineCandidateSolver: the CandidateSolver backed by the engine (engine/refine). Each call
// finds the ScenePool of its (robot, object, X_WO, options) in a small LRU cache, borrows a
// warm workspace from it, runs the engine and returns the workspace. The request's stop signal
// reaches the engine as RefineControls::cancel (cancellation) and as a time limit (deadline).
//
// Evaluate with a simulation request also runs the physics check (GraspSimulator) at the
// evaluated configuration; a Render job draws the evaluated grasp instead (GraspSimulator::render).
//
// Deterministic: a result depends on the job's (configuration, seed) and the scene only — the
// same as frogger::refine() in-process with RefineControls::seed = job.seed — as long as no
// wall-clock limit binds.

#include <cstddef>
#include <memory>

#include "candidate_solver.hpp"
#include "grasp_simulator.hpp"
#include "refine/refine_options.hpp"
#include "scene_cache.hpp"

namespace frogger::server {

/// The engine options of a request (the scene's seed is 0: jobs are seeded one by one).
RefineOptions to_engine_options(const RefineSettings& settings);

class EngineCandidateSolver final : public CandidateSolver {
 public:
  /// `scene_capacity`: how many (robot, object, pose, options) scenes stay warm.
  explicit EngineCandidateSolver(std::size_t scene_capacity = 16);

  SolveOutcome refine(const CandidateJob& job, const StopSignal& stop) override;
  SolveOutcome evaluate(const CandidateJob& job, const StopSignal& stop) override;
  SolveOutcome generate_trial(const CandidateJob& job, const StopSignal& stop) override;

  void use_memory_budget(std::shared_ptr<MemoryBudget> budget) override {
    scenes_.set_budget(std::move(budget));
  }
  bool reclaim_memory() override { return scenes_.evict_one_unused(); }

  const SceneCache& scenes() const { return scenes_; }

 private:
  std::shared_ptr<ScenePool> pool_for(const CandidateJob& job);

  SceneCache scenes_;
  GraspSimulator simulator_;
};

}  // namespace frogger::server
