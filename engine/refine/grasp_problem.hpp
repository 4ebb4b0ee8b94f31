#pragma once
// GraspProblem: the FRoGGeR refinement problem (method.md §6) — or the Wu et al. baseline (§7) —
// assembled as an NLP over the robot configuration q, in NLopt's conventions:
//
//     minimize f(q)   s.t.   h(q) = 0,   c(q) ≤ 0,   q_lower ≤ q ≤ q_upper (bounds, not here).
//
//   f:  −l*(q) (FRoGGeR) or 0 (Wu).
//   h rows, in order:  s(p_i(q))           i = 0..nc−1   fingertip contact point on the surface (m)
//                      (A q + b)_r         r = 0..nr−1   coupled joints (rad or m)
//                      h_fc(q)             Wu only       force-closure residual
//   c rows, in order:  l̄ − m·l*(q)         FRoGGeR only  robust force closure
//                      r + s(p_i + r n̄_i) − δ   i = 0..nc−1   edge margin, only when r > 0 (m);
//                                          δ = kEdgeMarginSlackFraction × tolerances.edge_margin
//                      d_k − min(φ_k, a)   k ∈ solver_pairs()   collision pairs of the CollisionScene
//                                          that can become active (m): the self pairs proven
//                                          never within a (CollisionScene::never_active) are
//                                          the constant a − d_k with a zero gradient, left out
//
// Contact point p_i: the fingertip's p_LC in the world (forward kinematics), then in the object
// frame O; J_i = R_OW J_W,i. Wrenches take torques about the scene's reference point p_OR
// (RefineOptions::torque_reference): W is built from p_i − p_OR, whose Jacobian is J_i too.
// Inward normal n_i = −ŝ/‖ŝ‖ with ŝ the SDF's smooth gradient field,
// ∂n_i/∂p_i = −(I − n nᵀ) ∇²s / ‖ŝ‖. ∂l*/∂W = ν w*ᵀ (MinWeightLp) is chained to q through the
// contact positions and normals (contact_chain_rule.hpp). Edge margin (edge_margin.hpp, r =
// RefineOptions::edge_margin): c_i = p_i + r n̄_i, d/dq [r + s(c_i)] = ∇s(c_i)ᵀ (I + r ∂n̄_i/∂p_i) J_i,
// with n̄_i the inward exact SDF gradient (= n_i for primitives, the face normal on meshes).
//
// evaluate(q) computes every value and Jacobian at once and caches them: NLopt asks for the
// objective and each constraint block separately at the same x. A GraspProblem is the mutable
// workspace of one thread; it allocates nothing per evaluation once constructed.

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "collision/collision_evaluator.hpp"
#include "metrics/contact_chain_rule.hpp"
#include "metrics/contact_kinematics.hpp"
#include "metrics/force_closure_residual.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "object/sdf_query.hpp"
#include "refine/refine_scene.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {

/// m·l* reported when the min-weight LP has no solution (W of too low rank): a clearly
/// infeasible value with a zero gradient.
inline constexpr double kFailedNormalizedMinWeight = -1.0;

/// Time spent in each part of evaluate() since begin_solve() (s): steady_clock laps, a clock
/// read per part and contact, no allocation.
struct EvaluationTimings {
  double kinematics_s = 0.0;  ///< forward kinematics, contact positions and Jacobians
  double sdf_s = 0.0;         ///< SDF queries, contact normals, edge-margin rows
  double metric_s = 0.0;      ///< wrench matrix, min-weight LP + chain rule (Wu: h_fc)
  double collision_s = 0.0;   ///< collision rows
};

class GraspProblem {
 public:
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  explicit GraspProblem(RefineScenePtr scene);

  const RefineScene& scene() const { return *scene_; }
  int num_variables() const { return scene_->nq(); }
  int num_equalities() const { return static_cast<int>(equality_.size()); }
  int num_inequalities() const { return static_cast<int>(inequality_.size()); }
  int num_contacts() const { return scene_->num_contacts(); }
  /// First row of each block (see the layout above); −1 when the block is absent.
  int coupling_row() const { return num_contacts(); }
  int force_closure_row() const;  ///< equality row of h_fc (Wu), −1 for FRoGGeR
  int min_weight_row() const;     ///< inequality row of l̄ − m·l* (FRoGGeR), −1 for Wu
  int edge_margin_row() const;    ///< first inequality row of the nc edge margins, −1 when r = 0
  int collision_row() const;      ///< first inequality row of the collision pairs
  /// The collision pair (index into CollisionScene::pairs()) of collision row collision_row() + r.
  const std::vector<int>& collision_row_pairs() const { return scene_->collision_scene()->solver_pairs(); }

  /// Starts a solve: sets the floating base's rotation reference R_ref (R_WB = exp([ω]×) R_ref),
  /// forgets the cache, the LP warm start and the collision normals, and reseeds the Hessian
  /// generator (HessianMethod::kPaper) with `hessian_seed`. After this the sequence of values
  /// depends only on the points evaluated, which keeps solves reproducible.
  void begin_solve(const Eigen::Matrix3d& R_ref, std::uint64_t hessian_seed);

  /// Evaluates everything at q (size nq, in the chart of R_ref). A no-op when q equals the
  /// last point bit for bit.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q);

  // Results of the last evaluate().
  double objective() const { return objective_; }
  const Eigen::VectorXd& objective_gradient() const { return objective_gradient_; }
  const Eigen::VectorXd& equality_values() const { return equality_; }
  const RowMajorMatrix& equality_jacobian() const { return equality_jacobian_; }
  const Eigen::VectorXd& inequality_values() const { return inequality_; }
  const RowMajorMatrix& inequality_jacobian() const { return inequality_jacobian_; }

  /// m·l* at the last point (FRoGGeR; NaN for Wu, which does not solve the LP).
  double normalized_min_weight() const { return normalized_min_weight_; }
  /// Contact points and inward normals in O (3 × nc) at the last point.
  const Eigen::Matrix3Xd& contact_points_O() const { return p_OC_; }
  const Eigen::Matrix3Xd& contact_normals_O() const { return n_OC_; }

  /// Distinct points evaluated since begin_solve() and min-weight LP failures among them.
  int num_point_evaluations() const { return num_point_evaluations_; }
  int num_lp_failures() const { return num_lp_failures_; }
  /// Where evaluate() spent its time since begin_solve().
  const EvaluationTimings& timings() const { return timings_; }

  const KinematicsData& kinematics() const { return kinematics_; }

 private:
  void evaluate_contacts(const Eigen::Ref<const Eigen::VectorXd>& q);
  void evaluate_min_weight();
  void evaluate_force_closure();
  void evaluate_collisions();
  using Clock = std::chrono::steady_clock;
  // Adds the time since the last lap to `bucket` and starts the next lap.
  void lap(double& bucket) {
    const Clock::time_point now = Clock::now();
    bucket += std::chrono::duration<double>(now - lap_start_).count();
    lap_start_ = now;
  }

  RefineScenePtr scene_;
  bool is_frogger_;
  double edge_margin_;        // r (m); 0: no edge-margin rows
  double edge_margin_slack_;  // δ (m), see edge_margin.hpp
  KinematicsData kinematics_;
  std::optional<CollisionEvaluator> collision_;
  MinWeightLp lp_;
  std::optional<ForceClosureResidual> force_closure_;
  std::mt19937_64 hessian_rng_;
  SdfQueryOptions sdf_options_;

  // Per-evaluation buffers.
  SdfResult sdf_;
  SdfResult ball_sdf_;  // at the edge-margin ball centre c_i
  Eigen::Matrix3Xd J_WC_;  // 3 × nq, one fingertip at a time
  Eigen::Matrix3Xd p_OC_, n_OC_;
  Eigen::Matrix3Xd p_RC_;  // p_OC − p_OR: contacts relative to the torque reference (the wrenches' input)
  ContactKinematics contact_kinematics_;
  WrenchMatrixData wrench_;
  ContactGradient metric_gradient_;
  Matrix6X dh_dG_scratch_;
  Eigen::VectorXd collision_g_;
  Eigen::MatrixXd collision_dg_dq_;

  // Outputs and cache.
  Eigen::VectorXd q_;
  bool has_point_ = false;
  double objective_ = 0.0;
  Eigen::VectorXd objective_gradient_;
  Eigen::VectorXd equality_, inequality_;
  RowMajorMatrix equality_jacobian_, inequality_jacobian_;
  double normalized_min_weight_ = 0.0;
  int num_point_evaluations_ = 0;
  int num_lp_failures_ = 0;
  EvaluationTimings timings_;
  Clock::time_point lap_start_;
};

}  // namespace frogger
