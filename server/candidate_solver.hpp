#pragma once
// CandidateSolver: the seam between the server's request plumbing and the engine. The server
// validates a request, splits it into per-candidate CandidateJobs, runs them on the worker pool
// and streams the outcomes; a CandidateSolver does the work of one job. The engine-backed
// implementation arrives with the refiner; until then UnavailableSolver answers UNIMPLEMENTED,
// and tests plug in their own solvers.
//
// Implementations are shared by all worker threads: each call must be thread-safe and keep its
// mutable state in per-call or pooled workspaces (see architecture.md, Model / workspace split).

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <grpcpp/support/status.h>

#include "frogger/v1/frogger.pb.h"
#include "refine_settings.hpp"
#include "robot/base_pose.hpp"
#include "memory_estimates.hpp"
#include "robot/robot_model.hpp"
#include "simulation_request.hpp"
#include "stop_signal.hpp"

namespace frogger {
class ObjectModel;
}

namespace frogger::server {

using ObjectModelPtr = std::shared_ptr<const ObjectModel>;

/// One candidate of a request, validated: everything a solver needs and nothing it must check.
struct CandidateJob {
  RobotModelPtr robot;
  ObjectModelPtr object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object pose in the world
  std::shared_ptr<const RefineSettings> settings;          ///< shared by the request's jobs
  /// Initial guess (Refine), grasp to evaluate (Evaluate); unused by Generate trials.
  Configuration configuration;
  std::uint32_t index = 0;  ///< candidate (or trial) index within the request
  std::uint64_t seed = 0;   ///< candidate_seed(settings->seed, index)
  /// Evaluate: also run the physics check (null: no simulation). Shared by the request's jobs.
  std::shared_ptr<const SimulationRequest> simulation;
  /// Render: draw the evaluated grasp (null: no picture); `simulation` is then set too.
  std::shared_ptr<const PictureRequest> picture;
};

/// What one job produced: a result, or the status that ends the request (INVALID_ARGUMENT for
/// engine InputErrors, UNIMPLEMENTED, INTERNAL, ...). `result.candidate_index` is set by the
/// server.
struct SolveOutcome {
  grpc::Status status;
  frogger::v1::GraspResult result;
  std::uint32_t solves = 1;  ///< initial guesses tried (Generate trials)
  double wall_time_s = 0.0;  ///< measured by the server around the solver call
  Picture picture;           ///< Render's picture (empty otherwise)
};

class CandidateSolver {
 public:
  virtual ~CandidateSolver() = default;

  /// Refines job.configuration (method.md §6) and reports q*, feasibility and metrics.
  virtual SolveOutcome refine(const CandidateJob& job, const StopSignal& stop) = 0;
  /// Metrics and violations of job.configuration as given (no optimization).
  virtual SolveOutcome evaluate(const CandidateJob& job, const StopSignal& stop) = 0;
  /// One Generate trial: sample initial guesses (method.md §8) with job.seed and refine them
  /// until one is feasible or job.settings->trial_time_limit_s passes. A trial that ends without
  /// a feasible grasp returns OK with result.feasible() false.
  virtual SolveOutcome generate_trial(const CandidateJob& job, const StopSignal& stop) = 0;

  /// Memory the solver derives from the models (scenes, workspaces) is charged to `budget`
  /// from now on. Default: the solver keeps nothing worth charging.
  virtual void use_memory_budget(std::shared_ptr<MemoryBudget> budget) { (void)budget; }
  /// Frees one unit of that memory that no request is using; false when there is none.
  virtual bool reclaim_memory() { return false; }
};

/// The solver of a server built before the refiner exists: every call is UNIMPLEMENTED with a
/// message saying so. Registration, model queries and request validation still work.
class UnavailableSolver final : public CandidateSolver {
 public:
  SolveOutcome refine(const CandidateJob& job, const StopSignal& stop) override;
  SolveOutcome evaluate(const CandidateJob& job, const StopSignal& stop) override;
  SolveOutcome generate_trial(const CandidateJob& job, const StopSignal& stop) override;
};

}  // namespace frogger::server
