#pragma once
// What one refinement (one SLSQP solve from one initial guess) produced.

#include <string>

#include <Eigen/Core>

#include "refine/grasp_validation.hpp"
#include "robot/base_pose.hpp"

namespace frogger {

/// Where one solve's time went (s), measured with std::chrono::steady_clock around each part
/// (two clock reads per part and evaluation; nothing allocated). The four callback parts are
/// inside `callbacks_s`; `nlopt_s` is the rest of the SLSQP wall time, NLopt's own work
/// (the dense QP subproblem, BFGS update, line search logic) plus the callbacks' glue.
struct SolveTimings {
  double setup_s = 0.0;       ///< per-solve set-up: rebasing, clamping, begin_solve()
  double kinematics_s = 0.0;  ///< forward kinematics and contact Jacobians
  double sdf_s = 0.0;         ///< object SDF queries at the contacts (and edge-margin balls)
  double metric_s = 0.0;      ///< wrench matrix, min-weight LP and its chain rule (Wu: h_fc)
  double collision_s = 0.0;   ///< collision pair distances and gradients
  double callbacks_s = 0.0;   ///< total time inside NLopt's objective and constraint callbacks
  double nlopt_s = 0.0;       ///< solve_time_s − callbacks_s (≥ 0)
};

struct RefineResult {
  /// q* (nq, canonical order). Floating base: q[3:6] is a rotation vector relative to R_ref.
  Eigen::VectorXd q;
  /// The chart of q's base rotation: R_WB = exp([q[3:6]]×) R_ref (identity for a fixed base).
  Eigen::Matrix3d R_ref = Eigen::Matrix3d::Identity();
  /// X_WB at q* (position + unit quaternion), the identity for a fixed base.
  BasePose base;
  /// The initial guess as the solver started from it: rebased (ω = 0) and clamped into the
  /// bounds, in the chart R_ref.
  Eigen::VectorXd q0;

  /// The independent check at q*: feasibility, violation of each group, m·l*, ε, contact
  /// points and normals (object frame).
  GraspEvaluation evaluation;
  bool feasible() const { return evaluation.feasible; }

  /// NLopt's return code (nlopt_result: 1..6 success codes, < 0 failures incl. −4
  /// roundoff-limited, −5 forced stop) and its name. Whatever it is, q* was validated.
  int nlopt_status = 0;
  std::string nlopt_status_name;
  /// Set when an evaluation raised an error and the solve was stopped (q* is then the best
  /// point NLopt had, or q0).
  std::string error_message;

  int evaluations = 0;        ///< objective evaluations counted by NLopt (≈ SLSQP iterations + line-search steps)
  /// SLSQP iterations, counted as objective evaluations that asked for the gradient: NLopt's
  /// SLSQP asks for it at the start and at the end of each line search (an accepted step), never
  /// during one. ≤ evaluations.
  int iterations = 0;
  /// Constraint callback invocations (equality and inequality blocks counted separately).
  int constraint_evaluations = 0;
  int point_evaluations = 0;  ///< distinct points the problem evaluated (kinematics, SDF, LP)
  int lp_failures = 0;        ///< evaluations where the min-weight LP had no solution
  double solve_time_s = 0.0;       ///< SLSQP wall-clock time
  double validation_time_s = 0.0;  ///< independent check (exact collision distances, ε)
  SolveTimings timings;            ///< the split of set-up and solve_time_s
};

}  // namespace frogger
