#pragma once
// CollisionScene: the immutable collision description of one (robot, object, object pose,
// settings) combination — the candidate pairs, the object's FCL geometry (built once) and
// per-shape data derived from the robot. Shared read-only by the CollisionEvaluators of a
// request (one per thread).

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fcl/geometry/collision_geometry.h>

#include "collision/bounding_sphere.hpp"
#include "collision/collision_pair.hpp"
#include "collision/collision_settings.hpp"
#include "collision/convex_support.hpp"
#include "collision/sphere_cover.hpp"
#include "object/object_model.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// Derived data of one robot collision shape (geometry frame G on link L).
/// The exact check's surface samples of a shape (1 mm apart, at most 40 divisions per edge),
/// grouped under their nearest coarse sample (ShapeCollisionData::surface_samples_G): group c is
/// fine_G[group_begin[c], group_begin[c + 1]) and lies within group_radius[c] of coarse sample c.
/// The SDF is 1-Lipschitz, so a group whose coarse value minus its radius cannot beat the best
/// value found needs no query (CollisionEvaluator::sampled_penetration).
struct PenetrationSamples {
  std::vector<Eigen::Vector3d> fine_G;
  std::vector<int> group_begin;  ///< one more entry than there are coarse samples
  std::vector<double> group_radius;
};

struct ShapeCollisionData {
  int link = -1;
  const CollisionShape* shape = nullptr;  ///< owned by the RobotModel (kept alive by the scene)
  /// Centre and half extents of the shape's bounding box in G (m), for the broadphase.
  Eigen::Vector3d aabb_center_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_half_extents_G = Eigen::Vector3d::Zero();
  /// A sphere containing the shape (bounding_sphere.hpp), for the broadphase's second bound.
  BoundingSphere bounding_sphere;
  /// Points on the shape's surface in G (vertices, edge and face points, ~4 mm apart), for
  /// diagnostics; evaluate() queries sphere_cover instead.
  std::vector<Eigen::Vector3d> surface_samples_G;
  /// Built only when the object is a mesh: the exact check's samples.
  PenetrationSamples penetration_samples;
  /// Support mapping of the shape in G, for GJK (gjk_distance.hpp).
  ConvexSupport support;
  /// Conservative sphere cover of the shape (built only when the object is a mesh): what
  /// CollisionEvaluator::evaluate() queries against the mesh SDF instead of FCL.
  SphereCover sphere_cover;
};

class CollisionScene {
 public:
  /// `object` may be null (self and table pairs only). X_WO: pose of the object in the world.
  /// Throws InputError for a null robot, non-finite settings, d_min < 0, d_pen < 0 or
  /// activation_distance ≤ max(d_min, 0).
  CollisionScene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                 const Eigen::Isometry3d& X_WO, const CollisionSettings& settings);

  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robot_ptr() const { return robot_; }
  /// Null when the scene has no object.
  const ObjectModel* object() const { return object_.get(); }
  const Eigen::Isometry3d& X_WO() const { return X_WO_; }
  const Eigen::Isometry3d& X_OW() const { return X_OW_; }
  const CollisionSettings& settings() const { return settings_; }

  /// Candidate pairs, in this order: self pairs (RobotModel::collision_pairs()), link–object
  /// pairs (every link with geometry), link–table pairs (when settings().table).
  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  int num_constraints() const { return static_cast<int>(pairs_.size()); }
  /// True for a self pair proven to stay at least activation_distance apart for every
  /// configuration within the joint limits (self_pair_reach.hpp; only with
  /// settings().prune_far_self_pairs): evaluate() gives it the constant inactive value without
  /// any query, and the solver leaves its row out.
  bool never_active(int k) const { return never_active_[static_cast<size_t>(k)] != 0; }
  /// Indices into pairs() of the pairs that are not never_active(), ascending: the solver's
  /// collision rows.
  const std::vector<int>& solver_pairs() const { return solver_pairs_; }

  /// Every robot collision shape, grouped by link in link order.
  const std::vector<ShapeCollisionData>& shapes() const { return shapes_; }
  /// Indices into shapes() of link `link`'s shapes: [first, last) (empty when it has none).
  std::pair<int, int> link_shape_range(int link) const {
    return link_shape_ranges_.at(static_cast<size_t>(link));
  }

  /// The object's FCL geometry in O: a native shape for primitives, a BVHModel<OBBRSS> of
  /// ObjectModel::mesh() otherwise; null without an object. Read-only (FCL's API wants non-const).
  const std::shared_ptr<fcl::CollisionGeometryd>& object_geometry() const {
    return object_geometry_;
  }
  /// Largest bulge of the shapes' sphere covers (m, 0 without a mesh object): how much lower
  /// than the true distance evaluate() may report a non-sphere shape vs a mesh object.
  double max_cover_bulge() const { return max_cover_bulge_; }
  /// Support mapping of a primitive object in O (GJK); meaningless for a mesh object.
  const ConvexSupport& object_support() const { return object_support_; }
  /// True when the object is a mesh (object_geometry() is a BVH), false for primitives.
  bool object_is_mesh() const { return object_is_mesh_; }
  /// World-frame bounding box of the object (m).
  const Eigen::Vector3d& object_aabb_lower_W() const { return object_aabb_lower_W_; }
  const Eigen::Vector3d& object_aabb_upper_W() const { return object_aabb_upper_W_; }

  /// Estimated resident bytes of what this scene owns (pairs, per-shape samples and sphere
  /// covers, the object's FCL geometry), not counting the robot and object models it shares.
  std::size_t memory_bytes() const;

 private:
  RobotModelPtr robot_;
  std::shared_ptr<const ObjectModel> object_;
  Eigen::Isometry3d X_WO_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_OW_ = Eigen::Isometry3d::Identity();
  CollisionSettings settings_;
  std::vector<CollisionPair> pairs_;
  std::vector<char> never_active_;
  std::vector<int> solver_pairs_;
  std::vector<ShapeCollisionData> shapes_;
  std::vector<std::pair<int, int>> link_shape_ranges_;
  std::shared_ptr<fcl::CollisionGeometryd> object_geometry_;
  ConvexSupport object_support_;
  bool object_is_mesh_ = false;
  double max_cover_bulge_ = 0.0;
  Eigen::Vector3d object_aabb_lower_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_aabb_upper_W_ = Eigen::Vector3d::Zero();
};

using CollisionScenePtr = std::shared_ptr<const CollisionScene>;

}  // namespace frogger
