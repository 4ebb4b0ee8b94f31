#pragma once
// refine(): one FRoGGeR (or Wu) solve with NLopt LD_SLSQP from one initial guess, followed by
// the independent feasibility check at q* (method.md §6).
//
//   auto scene = RefineScene::create(robot, object, X_WO, options);   // once per request
//   RefineWorkspace workspace(scene);                                   // once per thread
//   RefineResult r = refine(workspace, q0, R_ref);                      // per candidate
//
// Reproducible: a result depends only on (scene, q0, R_ref, controls.seed) — the workspace's
// history does not matter — as long as no wall-clock limit binds.

#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlopt.hpp>

#include "refine/grasp_problem.hpp"
#include "refine/grasp_validation.hpp"
#include "refine/refine_result.hpp"
#include "refine/refine_scene.hpp"
#include "robot/base_pose.hpp"

namespace frogger {

/// Per-solve controls beyond the scene's options.
struct RefineControls {
  /// Seeds the SDF Hessian's random directions (HessianMethod::kPaper); unused otherwise.
  std::uint64_t seed = 0;
  /// Extra wall-clock cap on this solve (s), combined with RefineOptions::solve_time_limit_s
  /// (the smaller one applies); the trial loop passes its remaining time here.
  double time_limit_s = std::numeric_limits<double>::infinity();
  /// When set and it becomes true, the solve stops at the next evaluation (NLopt forced stop)
  /// and the best point so far is validated.
  const std::atomic<bool>* cancel = nullptr;
};

/// The mutable state of refinement on one thread: the problem's buffers, the validator and the
/// NLopt optimizer, built once per (scene, thread) and reused across candidates. Not copyable,
/// not movable (NLopt holds a pointer to it).
class RefineWorkspace {
 public:
  explicit RefineWorkspace(RefineScenePtr scene);
  RefineWorkspace(const RefineWorkspace&) = delete;
  RefineWorkspace& operator=(const RefineWorkspace&) = delete;
  RefineWorkspace(RefineWorkspace&&) = delete;
  RefineWorkspace& operator=(RefineWorkspace&&) = delete;

  const RefineScene& scene() const { return *scene_; }
  const RefineScenePtr& scene_ptr() const { return scene_; }
  /// The assembled problem (for tests and diagnostics).
  GraspProblem& problem() { return problem_; }
  GraspValidator& validator() { return validator_; }

 private:
  friend RefineResult refine(RefineWorkspace& workspace, const Eigen::Ref<const Eigen::VectorXd>& q0,
                             const Eigen::Matrix3d& R_ref, const RefineControls& controls);
  static double objective(unsigned n, const double* x, double* grad, void* data);
  static void equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data);
  static void inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data);
  void evaluate_or_stop(unsigned n, const double* x);

  RefineScenePtr scene_;
  GraspProblem problem_;
  GraspValidator validator_;
  KinematicsData chart_;  // R_ref bookkeeping (rebasing, base pose of q*)
  nlopt::opt optimizer_;
  std::vector<double> x_;
  const std::atomic<bool>* cancel_ = nullptr;
  std::string error_message_;
  // Per-solve counters of the callbacks (reset by refine()).
  int gradient_evaluations_ = 0;
  int constraint_evaluations_ = 0;
  double callback_time_s_ = 0.0;
};

/// Refines q0 (size nq, finite; floating base rotation relative to R_ref). The floating base is
/// rebased first (R_ref ← R_WB(q0), ω = 0) and q0 clamped into the bounds. Throws InputError
/// naming "q0" for a wrong size or a non-finite entry; solver failures are reported in the
/// result, never thrown.
RefineResult refine(RefineWorkspace& workspace, const Eigen::Ref<const Eigen::VectorXd>& q0,
                    const Eigen::Matrix3d& R_ref = Eigen::Matrix3d::Identity(),
                    const RefineControls& controls = {});

/// Same from a Configuration (base pose + joint positions in canonical order).
RefineResult refine(RefineWorkspace& workspace, const Configuration& initial,
                    const RefineControls& controls = {});

}  // namespace frogger
