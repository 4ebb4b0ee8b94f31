#include "refine/refiner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <utility>

#include "common/error.hpp"
#include "refine/edge_margin.hpp"
#include "robot/base_pose.hpp"

namespace frogger {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the lifetime of the guard to `total` (s), also when the callback throws.
class CallbackTimer {
 public:
  explicit CallbackTimer(double& total) : total_(total), start_(Clock::now()) {}
  CallbackTimer(const CallbackTimer&) = delete;
  CallbackTimer& operator=(const CallbackTimer&) = delete;
  ~CallbackTimer() { total_ += seconds_since(start_); }

 private:
  double& total_;
  Clock::time_point start_;
};

std::vector<double> filled(int size, double value) {
  return std::vector<double>(static_cast<size_t>(size), value);
}

}  // namespace

RefineWorkspace::RefineWorkspace(RefineScenePtr scene)
    : scene_(std::move(scene)),
      problem_(scene_),
      validator_(scene_),
      chart_(scene_->robot()),
      optimizer_(nlopt::LD_SLSQP, static_cast<unsigned>(scene_->nq())),
      x_(static_cast<size_t>(scene_->nq()), 0.0) {
  const RobotModel& robot = scene_->robot();
  const RefineOptions& options = scene_->options();
  const RefineTolerances& tol = options.tolerances;
  optimizer_.set_lower_bounds(
      std::vector<double>(robot.q_lower().data(), robot.q_lower().data() + robot.nq()));
  optimizer_.set_upper_bounds(
      std::vector<double>(robot.q_upper().data(), robot.q_upper().data() + robot.nq()));
  optimizer_.set_xtol_rel(options.xtol_rel);
  optimizer_.set_xtol_abs(options.xtol_abs);
  optimizer_.set_ftol_rel(options.ftol_rel);
  optimizer_.set_maxeval(options.max_evaluations);
  optimizer_.set_min_objective(&RefineWorkspace::objective, this);

  // NLopt's constraint tolerances decide which point it keeps as the best feasible one; they
  // are the validation tolerances, so the point it returns is the one we would accept.
  std::vector<double> equality_tol = filled(problem_.num_equalities(), tol.surface);
  const int num_coupling = static_cast<int>(robot.coupling_A().rows());
  for (int r = 0; r < num_coupling; ++r) {
    equality_tol[static_cast<size_t>(problem_.coupling_row() + r)] = tol.coupling;
  }
  if (problem_.force_closure_row() >= 0) {
    equality_tol[static_cast<size_t>(problem_.force_closure_row())] = tol.force_closure;
  }
  optimizer_.add_equality_mconstraint(&RefineWorkspace::equalities, this, equality_tol);

  std::vector<double> inequality_tol = filled(problem_.num_inequalities(), tol.collision);
  if (problem_.min_weight_row() >= 0) {
    inequality_tol[static_cast<size_t>(problem_.min_weight_row())] = tol.min_weight;
  }
  for (int i = 0; problem_.edge_margin_row() >= 0 && i < problem_.num_contacts(); ++i) {
    // The rows are g − δ: NLopt's feasible points then pass the check's g ≤ tolerance.
    inequality_tol[static_cast<size_t>(problem_.edge_margin_row() + i)] =
        (1.0 - kEdgeMarginSlackFraction) * tol.edge_margin;
  }
  if (!inequality_tol.empty()) {
    optimizer_.add_inequality_mconstraint(&RefineWorkspace::inequalities, this, inequality_tol);
  }
}

void RefineWorkspace::evaluate_or_stop(unsigned n, const double* x) {
  if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) throw nlopt::forced_stop();
  try {
    problem_.evaluate(Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(n)));
  } catch (const std::exception& error) {
    // Keep the reason; NLopt's wrapper would replace it by a generic exception.
    error_message_ = error.what();
    throw nlopt::forced_stop();
  }
}

double RefineWorkspace::objective(unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<RefineWorkspace*>(data);
  const CallbackTimer timer(self->callback_time_s_);
  if (grad != nullptr) ++self->gradient_evaluations_;
  self->evaluate_or_stop(n, x);
  if (grad != nullptr) {
    std::memcpy(grad, self->problem_.objective_gradient().data(), n * sizeof(double));
  }
  return self->problem_.objective();
}

void RefineWorkspace::equalities(unsigned m, double* result, unsigned n, const double* x,
                                 double* grad, void* data) {
  auto* self = static_cast<RefineWorkspace*>(data);
  const CallbackTimer timer(self->callback_time_s_);
  ++self->constraint_evaluations_;
  self->evaluate_or_stop(n, x);
  std::memcpy(result, self->problem_.equality_values().data(), m * sizeof(double));
  // NLopt's grad is m × n row-major, exactly the layout of the row-major Jacobian.
  if (grad != nullptr) {
    std::memcpy(grad, self->problem_.equality_jacobian().data(), m * n * sizeof(double));
  }
}

void RefineWorkspace::inequalities(unsigned m, double* result, unsigned n, const double* x,
                                   double* grad, void* data) {
  auto* self = static_cast<RefineWorkspace*>(data);
  const CallbackTimer timer(self->callback_time_s_);
  ++self->constraint_evaluations_;
  self->evaluate_or_stop(n, x);
  std::memcpy(result, self->problem_.inequality_values().data(), m * sizeof(double));
  if (grad != nullptr) {
    std::memcpy(grad, self->problem_.inequality_jacobian().data(), m * n * sizeof(double));
  }
}

RefineResult refine(RefineWorkspace& workspace, const Eigen::Ref<const Eigen::VectorXd>& q0,
                    const Eigen::Matrix3d& R_ref, const RefineControls& controls) {
  const RefineScene& scene = workspace.scene();
  const RobotModel& robot = scene.robot();
  const RefineOptions& options = scene.options();
  require_valid_configuration(robot, q0, "q0");
  require(R_ref.allFinite() && (R_ref.transpose() * R_ref - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
              R_ref.determinant() > 0.0,
          "R_ref must be a rotation matrix");
  require(!std::isnan(controls.time_limit_s) && controls.time_limit_s >= 0.0,
          "RefineControls.time_limit_s must be >= 0, got " + std::to_string(controls.time_limit_s));

  const Clock::time_point setup_start = Clock::now();
  RefineResult result;
  // Rebase: the rotation vector starts at 0 in a chart centred on the initial base orientation,
  // far from the parametrization's singularity.
  KinematicsData& chart = workspace.chart_;
  chart.R_ref = R_ref;
  result.q0 = q0;
  rebase_reference(robot, chart, result.q0);
  result.R_ref = chart.R_ref;
  result.q0 = result.q0.cwiseMax(robot.q_lower()).cwiseMin(robot.q_upper());

  workspace.problem_.begin_solve(result.R_ref, controls.seed);
  workspace.cancel_ = controls.cancel;
  workspace.error_message_.clear();
  workspace.gradient_evaluations_ = 0;
  workspace.constraint_evaluations_ = 0;
  workspace.callback_time_s_ = 0.0;
  const double time_limit = std::min(options.solve_time_limit_s, controls.time_limit_s);
  // NLopt reads maxtime = 0 as "no limit": an exhausted budget becomes the smallest positive one.
  workspace.optimizer_.set_maxtime(std::isfinite(time_limit) ? std::max(time_limit, 1e-9) : 0.0);

  std::copy(result.q0.data(), result.q0.data() + robot.nq(), workspace.x_.begin());
  const Clock::time_point start = Clock::now();
  result.timings.setup_s = std::chrono::duration<double>(start - setup_start).count();
  double final_objective = 0.0;
  nlopt::result status = nlopt::FAILURE;
  try {
    status = workspace.optimizer_.optimize(workspace.x_, final_objective);
  } catch (const nlopt::roundoff_limited&) {
    status = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    status = nlopt::FORCED_STOP;
  } catch (const std::exception& error) {  // NLopt's generic failure or bad arguments
    status = workspace.optimizer_.last_optimize_result();
    if (status > 0) status = nlopt::FAILURE;
    if (workspace.error_message_.empty()) workspace.error_message_ = error.what();
  }
  result.solve_time_s = seconds_since(start);
  workspace.cancel_ = nullptr;

  result.q = Eigen::Map<const Eigen::VectorXd>(workspace.x_.data(), robot.nq());
  if (!result.q.allFinite()) {  // never validate garbage: fall back to the initial guess
    if (workspace.error_message_.empty()) workspace.error_message_ = "solver returned a non-finite point";
    result.q = result.q0;
  }
  result.nlopt_status = static_cast<int>(status);
  result.nlopt_status_name = nlopt_result_to_string(static_cast<nlopt_result>(status));
  result.error_message = workspace.error_message_;
  result.evaluations = workspace.optimizer_.get_numevals();
  result.point_evaluations = workspace.problem_.num_point_evaluations();
  result.lp_failures = workspace.problem_.num_lp_failures();
  result.iterations = workspace.gradient_evaluations_;
  result.constraint_evaluations = workspace.constraint_evaluations_;
  const EvaluationTimings& parts = workspace.problem_.timings();
  result.timings.kinematics_s = parts.kinematics_s;
  result.timings.sdf_s = parts.sdf_s;
  result.timings.metric_s = parts.metric_s;
  result.timings.collision_s = parts.collision_s;
  // The callbacks run inside optimize(): their total can exceed the solve's wall time only by
  // the rounding of summed clock reads (the test checks this on the unclamped value); NLopt's
  // own share is what is left, never negative.
  result.timings.callbacks_s = workspace.callback_time_s_;
  result.timings.nlopt_s = std::max(0.0, result.solve_time_s - result.timings.callbacks_s);

  const Clock::time_point validation_start = Clock::now();
  result.evaluation = workspace.validator_.evaluate(result.q, result.R_ref);
  result.validation_time_s = seconds_since(validation_start);
  chart.R_ref = result.R_ref;
  result.base = base_pose(robot, chart, result.q);
  return result;
}

RefineResult refine(RefineWorkspace& workspace, const Configuration& initial,
                    const RefineControls& controls) {
  const RobotModel& robot = workspace.scene().robot();
  KinematicsData chart(robot);  // only its R_ref is used
  const Eigen::VectorXd q0 = configuration_to_q(robot, chart, initial);
  return refine(workspace, q0, chart.R_ref, controls);
}

}  // namespace frogger
