#pragma once
// Independent feasibility check of a configuration (method.md §6: "whatever status it returns,
// re-evaluate every constraint at q*"). Nothing is reused from the solver's evaluations: fresh
// kinematics, fresh SDF queries, the collision pairs on the exact geometry
// (CollisionEvaluator::exact_signed_distances, no activation cut-off) and a cold min-weight LP.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "collision/collision_evaluator.hpp"
#include "metrics/ferrari_canny.hpp"
#include "metrics/force_closure_residual.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "refine/refine_scene.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {

/// Largest violation of each constraint group (≥ 0; 0 when satisfied). Units as the tolerances.
struct ConstraintViolations {
  double joint_limits = 0.0;   ///< max over coordinates of the distance outside the bounds
  double surface = 0.0;        ///< max_i |s(p_i)| (m)
  double collision = 0.0;      ///< max_k (d_k − φ_k)⁺ on the exact geometry (m)
  double min_weight = 0.0;     ///< (l̄ − m·l*)⁺ (FRoGGeR; 0 for Wu)
  double force_closure = 0.0;  ///< |h_fc| (Wu; 0 for FRoGGeR)
  double coupling = 0.0;       ///< max_r |(A q + b)_r|
  double edge_margin = 0.0;    ///< max_i (r + s(p_i + r n_i))⁺ (m); 0 when the margin r is off
};

/// Everything the check found at one configuration.
struct GraspEvaluation {
  bool feasible = false;  ///< every violation within RefineOptions::tolerances
  ConstraintViolations violations;
  /// Name of the first group out of tolerance ("surface", "collision", ...); empty if feasible.
  std::string first_violated;
  /// m·l* from a cold LP solve at the contacts (both methods; torques about RefineScene::p_OR(),
  /// as for ε and h_fc); kFailedNormalizedMinWeight if the LP has no solution.
  double normalized_min_weight = 0.0;
  /// h_fc (computed for both methods).
  double force_closure_residual = 0.0;
  /// Ferrari–Canny ε of W (−1 when not in force closure), qhull.
  double epsilon = -1.0;
  EpsilonStatus epsilon_status = EpsilonStatus::kQhullFailure;
  Eigen::Matrix3Xd contact_points_O;   ///< p_i in O (m), 3 × nc
  Eigen::Matrix3Xd contact_normals_O;  ///< inward unit normals in O, 3 × nc
  Eigen::VectorXd surface_distances;   ///< s(p_i) (m), nc
  /// r + s(p_i + r n_i) (m), nc, with r = RefineOptions::edge_margin; empty when r = 0.
  Eigen::VectorXd edge_margins;
  Eigen::VectorXd collision_distances; ///< exact φ_k (m), one per CollisionScene pair
  int worst_collision_pair = -1;       ///< index of the pair with the largest d_k − φ_k
};

/// Workspace of the check (one per thread). Not thread-safe.
class GraspValidator {
 public:
  explicit GraspValidator(RefineScenePtr scene);

  /// Checks q (size nq; floating base rotation relative to R_ref). Throws InputError for a q of
  /// the wrong size or with non-finite entries.
  GraspEvaluation evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Matrix3d& R_ref);

 private:
  RefineScenePtr scene_;
  KinematicsData kinematics_;
  CollisionEvaluator collision_;
  MinWeightLp lp_;
  ForceClosureResidual force_closure_;
  WrenchMatrixData wrench_;
};

/// Throws InputError naming `field` unless q has the robot's nq entries, all finite.
void require_valid_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const std::string& field);

}  // namespace frogger
