#pragma once
// CollisionEvaluator: the mutable workspace that evaluates the collision constraints of a
// CollisionScene and their gradients. One per thread, reused across solves; after the first
// call evaluate() reuses its buffers.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include "collision/collision_scene.hpp"
#include "collision/shape_distance.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {

/// What evaluate() found for one pair (all in the world frame W).
struct PairWitness {
  bool active = false;      ///< false: culled by the broadphase, φ ≥ activation_distance
  double distance = 0.0;    ///< φ (m), negative when overlapping; activation_distance if inactive
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< witness point on link_a (m)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< witness point on link_b / object / table
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< unit, from B towards A
  int shape_a = -1;  ///< index into CollisionScene::shapes() of the deciding shape on link_a
  int shape_b = -1;  ///< same on link_b, −1 for object / table
};

class CollisionEvaluator {
 public:
  /// Throws InputError for a null scene.
  explicit CollisionEvaluator(std::shared_ptr<const CollisionScene> scene);

  const CollisionScene& scene() const { return *scene_; }
  int num_constraints() const { return scene_->num_constraints(); }

  /// After forward_kinematics(robot, kin, q): for every pair k,
  ///   g[k] = min(φ_k, activation_distance) − d_k     (≥ 0 means satisfied, m)
  /// and, when dg_dq is not null, dg_dq.row(k) = ∂g_k/∂q = n̂ᵀ (J_a − J_b) (zero when inactive);
  /// dg_dq is resized to num_constraints × nq if needed. g must have num_constraints entries.
  /// φ_k: exact for separated convex–convex pairs (FCL GJK), sphere–object (object SDF, both
  /// signs) and link–table (support point, both signs). Overlapping convex–convex: FCL
  /// collide()'s penetration depth and normal (MPR or dedicated routines; normal accurate to
  /// ~2e-3). Non-sphere shape vs a mesh object: the conservative sphere-cover value
  /// min_leaves s(c) − r of ShapeCollisionData::sphere_cover (see sphere_cover.hpp), both signs:
  /// φ_true − cover bulge ≤ φ ≤ φ_true, with the deciding leaf's ∇s as the normal. No FCL call
  /// and no allocation on that path; exact_signed_distances() stays exact. A pair the scene
  /// proved never_active() gets the inactive constant without any query.
  void evaluate(const KinematicsData& kin, Eigen::Ref<Eigen::VectorXd> g, Eigen::MatrixXd* dg_dq);

  /// Per-pair details of the last evaluate() call, indexed like CollisionScene::pairs().
  const std::vector<PairWitness>& witnesses() const { return witnesses_; }
  /// Object SDF queries the sphere covers spent in the last evaluate() call (profiling).
  int last_cover_sdf_queries() const { return sdf_queries_; }
  /// Shape-level distance queries (GJK, object SDF / sphere cover, table) the last evaluate()
  /// call ran, after the broadphase (profiling). The broadphase skips a shape pair whose
  /// lower bound — the larger of the world-AABB gap and the bounding-sphere gap
  /// (bounding_sphere.hpp) — is not below min(the pair's best φ so far, activation_distance):
  /// its exact value could neither enter the row nor beat the pair's minimum, so g and ∂g/∂q
  /// are those of querying every shape pair.
  int last_narrowphase_queries() const { return narrowphase_queries_; }

  /// Independent check at a configuration (after forward_kinematics): φ_k for every pair on the
  /// exact geometry without the activation cut-off. Exact for positive distances; negative
  /// whenever the geometries intersect (FCL collide() on the full object). Exception: a shape
  /// whose bounding sphere is ≥ 1 cm from a mesh object by its SDF reports that lower bound
  /// (≥ 1 cm, so clear of any clearance either way). phi must have num_constraints entries.
  /// Slow; for validation, not for the solver.
  void exact_signed_distances(const KinematicsData& kin, Eigen::Ref<Eigen::VectorXd> phi);

 private:
  void update_shape_poses(const KinematicsData& kin);
  /// FCL signed distance of two convex geometries (GJK apart, collide() depth overlapping);
  /// witness points in W. The validation's path, independent of the solver's.
  double fcl_convex_distance(const fcl::CollisionGeometryd* geometry_a, const Eigen::Isometry3d& X_WA,
                             const fcl::CollisionGeometryd* geometry_b, const Eigen::Isometry3d& X_WB,
                             Eigen::Vector3d& p_WA, Eigen::Vector3d& p_WB);
  /// The exact check's path: the smallest of three distance computations — FCL's libccd GJK,
  /// FCL's own GJK and ours — each an upper bound whenever its witness points are right, so
  /// one method's error (FCL's libccd box–box, FCL's GJK on cylinders) cannot hide a violation.
  double checked_convex_distance(const ShapeCollisionData& a, const Eigen::Isometry3d& X_WA,
                                 const ConvexSupport& support_b, const fcl::CollisionGeometryd* geometry_b,
                                 const Eigen::Isometry3d& X_WB);
  /// The solver's path: our GJK on the support mappings (exact, allocation-free) and FCL only
  /// when the cores overlap.
  double convex_distance(const ConvexSupport& support_a, const fcl::CollisionGeometryd* geometry_a,
                         const Eigen::Isometry3d& X_WA, const ConvexSupport& support_b,
                         const fcl::CollisionGeometryd* geometry_b, const Eigen::Isometry3d& X_WB,
                         Eigen::Vector3d& p_WA, Eigen::Vector3d& p_WB);
  /// Sphere shape vs object: s(centre) − r, exact.
  void sphere_object_distance(int shape, ShapeDistance& out) const;
  /// Any shape vs the object (dispatches on shape type and object representation). Mesh
  /// objects: φ is only computed below `cutoff` (m), +∞ otherwise.
  void shape_object_distance(int shape, double cutoff, ShapeDistance& out);
  /// Non-sphere shape vs a mesh object through its sphere cover (+∞ when not below cutoff).
  void cover_object_distance(int shape, double cutoff, ShapeDistance& out);
  /// Penetration estimate: the sample with the smallest SDF value (clamped to ≤ 0).
  void sampled_penetration(int shape, ShapeDistance& out) const;
  /// Shape vs the table plane z = 0: its lowest point, exact.
  void table_distance(int shape, ShapeDistance& out) const;

  std::shared_ptr<const CollisionScene> scene_;
  std::vector<PairWitness> witnesses_;
  /// Last well-defined normal of each pair, reused when φ is exactly zero.
  std::vector<Eigen::Vector3d> last_normal_W_;
  /// World pose and world AABB of every shape at the current configuration.
  std::vector<Eigen::Isometry3d> X_WG_;
  std::vector<Eigen::Vector3d> aabb_lower_W_, aabb_upper_W_;
  /// World centre of every shape's bounding sphere at the current configuration.
  std::vector<Eigen::Vector3d> sphere_center_W_;
  Eigen::Matrix3Xd J_a_, J_b_;
  int sdf_queries_ = 0;
  int narrowphase_queries_ = 0;
  fcl::DistanceRequestd distance_request_;
  fcl::DistanceResultd distance_result_;
  fcl::CollisionRequestd collision_request_;
  fcl::CollisionResultd collision_result_;
};

}  // namespace frogger
