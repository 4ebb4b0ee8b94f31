#include "engine_candidate_solver.hpp"

#include <chrono>
#include <limits>

#include "engine_result_conversion.hpp"
#include "proto_conversions.hpp"
#include "refine/refiner.hpp"
#include "refine/trial_loop.hpp"
#include "robot/base_pose.hpp"

namespace frogger::server {

namespace {

// Seconds left before the request's deadline (+∞ without one).
double seconds_left(const StopSignal& stop) {
  if (stop.deadline() == StopSignal::Clock::time_point::max()) {
    return std::numeric_limits<double>::infinity();
  }
  const auto left = stop.deadline() - StopSignal::Clock::now();
  return std::max(0.0, std::chrono::duration<double>(left).count());
}

SolveOutcome stopped_outcome() {
  SolveOutcome outcome;
  outcome.status = grpc::Status(grpc::StatusCode::CANCELLED,
                                "skipped: the request was cancelled, timed out or failed");
  return outcome;
}

}  // namespace

RefineOptions to_engine_options(const RefineSettings& s) {
  RefineOptions o;
  o.method = s.method == RefineMethod::kWu ? frogger::RefineMethod::kWu : frogger::RefineMethod::kFrogger;
  o.friction_coefficient = s.friction_coefficient;
  o.pyramid_sides = s.pyramid_sides;
  o.min_normalized_min_weight = s.min_normalized_min_weight;
  o.min_distance = s.min_distance;
  o.fingertip_penetration = s.fingertip_penetration;
  o.table = s.table;
  o.tolerances.joint_limits = s.tolerances.joint_limits;
  o.tolerances.surface = s.tolerances.surface;
  o.tolerances.collision = s.tolerances.collision;
  o.tolerances.min_weight = s.tolerances.min_weight;
  o.tolerances.force_closure = s.tolerances.force_closure;
  o.tolerances.coupling = s.tolerances.coupling;
  o.tolerances.edge_margin = s.tolerances.edge_margin;
  o.edge_margin = s.edge_margin;
  o.torque_reference =
      s.torques_about_center_of_mass ? TorqueReference::kCenterOfMass : TorqueReference::kObjectOrigin;
  o.xtol_rel = s.xtol_rel;
  o.xtol_abs = s.xtol_abs;
  o.max_evaluations = s.max_evaluations;
  o.solve_time_limit_s = s.solve_time_limit_s.value_or(std::numeric_limits<double>::infinity());
  o.trial_time_limit_s = s.trial_time_limit_s;
  o.max_solves_per_trial = s.max_solves_per_trial;
  o.hessian_method = s.hessian_method;
  o.seed = 0;  // per job: RefineControls::seed / the trial seed
  return o;
}

EngineCandidateSolver::EngineCandidateSolver(std::size_t scene_capacity) : scenes_(scene_capacity) {}

std::shared_ptr<ScenePool> EngineCandidateSolver::pool_for(const CandidateJob& job) {
  return scenes_.get(job.robot, job.object, job.X_WO, to_engine_options(*job.settings));
}

SolveOutcome EngineCandidateSolver::refine(const CandidateJob& job, const StopSignal& stop) {
  if (stop.stop_requested()) return stopped_outcome();
  const std::shared_ptr<ScenePool> pool = pool_for(job);
  ScenePool::Lease workspace = pool->borrow();
  RefineControls controls;
  controls.seed = job.seed;
  controls.time_limit_s = seconds_left(stop);
  controls.cancel = stop.flag();
  const RefineResult refined = frogger::refine(workspace->refine, job.configuration, controls);
  SolveOutcome outcome;
  fill_refine_result(*job.robot, refined, &outcome.result);
  return outcome;
}

SolveOutcome EngineCandidateSolver::evaluate(const CandidateJob& job, const StopSignal& stop) {
  if (stop.stop_requested()) return stopped_outcome();
  const RobotModel& robot = *job.robot;
  SolveOutcome outcome;
  Eigen::VectorXd q;
  Eigen::Matrix3d R_ref;
  Eigen::Matrix3Xd p_OC;
  Eigen::Matrix3Xd n_O;
  {
    // The workspace goes back to the pool before the (much longer) physics check.
    const std::shared_ptr<ScenePool> pool = pool_for(job);
    ScenePool::Lease workspace = pool->borrow();
    q = configuration_to_q(robot, workspace->kinematics, job.configuration);
    R_ref = workspace->kinematics.R_ref;
    const GraspEvaluation evaluation = workspace->refine.validator().evaluate(q, R_ref);
    const Eigen::VectorXd q_absolute = absolute_q(robot, q, R_ref);
    outcome.result.mutable_q()->Assign(q_absolute.data(), q_absolute.data() + q_absolute.size());
    fill_pose(base_pose(robot, workspace->kinematics, q), outcome.result.mutable_base_pose());
    fill_evaluation(robot, evaluation, &outcome.result);
    p_OC = evaluation.contact_points_O;
    n_O = evaluation.contact_normals_O;
  }
  if (job.picture != nullptr) {
    // Render: the picture of the grasp as evaluated, its contacts marked (no physics check).
    if (stop.stop_requested()) return stopped_outcome();
    outcome.picture = simulator_.render(job, q, R_ref, p_OC, n_O);
    return outcome;
  }
  if (job.simulation != nullptr) {
    // In the chart of the configuration as received (configuration_from_absolute_q, then
    // configuration_to_q): the numbers `frogger simulate` also derives from a saved grasp, so
    // in-process and remote simulations agree to the last bit.
    const auto should_stop = [&stop] { return stop.stop_requested(); };
    if (!simulator_.simulate(job, q, R_ref, should_stop, outcome.result.mutable_simulation())) {
      return stopped_outcome();
    }
  }
  return outcome;
}

SolveOutcome EngineCandidateSolver::generate_trial(const CandidateJob& job, const StopSignal& stop) {
  if (stop.stop_requested()) return stopped_outcome();
  const std::shared_ptr<ScenePool> pool = pool_for(job);
  const HeuristicSampler& sampler = pool->sampler();
  ScenePool::Lease workspace = pool->borrow();
  if (!workspace->sampler) workspace->sampler.emplace(*job.robot);
  const TrialResult trial =
      run_trial(workspace->refine, sampler, *workspace->sampler, job.seed, stop.flag());
  SolveOutcome outcome;
  fill_refine_result(*job.robot, trial.result, &outcome.result);
  if (!trial.solves.empty()) outcome.result.mutable_profile()->set_sample_time(trial.solves.back().sample_time_s);
  outcome.solves = static_cast<std::uint32_t>(trial.num_solves);
  return outcome;
}

}  // namespace frogger::server
