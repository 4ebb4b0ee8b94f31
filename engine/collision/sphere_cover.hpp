#pragma once
// SphereCover: a conservative sphere cover of one convex robot collision shape, arranged as a
// bounding-sphere tree, and its query against the object SDF.
//
// Why: the object SDF s is 1-Lipschitz, so for any sphere (c, r) containing part of a shape,
// s(c) − r is a lower bound of s over that part. With leaf spheres whose union contains the
// shape's surface, φ_cover = min_leaves s(c) − r ≤ min over the shape of s = φ_true (separated:
// the distance; overlapping: at most minus the depth of its deepest surface point). The solver
// therefore never accepts a real collision, and the error is bounded by the cover's bulge:
// φ_true − bulge ≤ φ_cover ≤ φ_true. One SDF query costs ~1 µs on a mesh, far less than an FCL
// BVH distance, and the tree prunes every part of the shape that cannot decide the minimum.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "robot/collision_shape.hpp"

namespace frogger {

struct SphereCoverSettings {
  /// Largest distance a leaf sphere may reach outside the shape (m), unless the cell size
  /// limit below stops the subdivision first.
  double max_bulge = 1.5e-3;
  /// Half size of the first grid cells (m); cells are split in 8 until their sphere's bulge is
  /// at most max_bulge or their half size is at most min_cell_half_size.
  double initial_cell_half_size = 4e-3;
  double min_cell_half_size = 4e-4;
};

/// Tree node: a sphere in the shape's geometry frame G containing every leaf sphere below it.
/// Internal nodes have two children (the first at index + 1); leaves have none.
struct SphereCoverNode {
  Eigen::Vector3d center_G = Eigen::Vector3d::Zero();  ///< m
  double radius = 0.0;                                 ///< m
  std::int32_t second_child = -1;  ///< index of the second child, −1 for leaves
  bool is_leaf() const { return second_child < 0; }
};

struct SphereCover {
  /// Depth-first node array, root first (empty for a shape without surface).
  std::vector<SphereCoverNode> nodes;
  int num_leaves = 0;
  /// Largest distance from the shape of any point of the leaf spheres (m), estimated on a fixed
  /// set of directions per sphere (exact for boxes, whose worst point lies on a cell axis).
  double bulge = 0.0;
  /// Traversal stacks are fixed arrays of this size; the builder never goes deeper.
  static constexpr int kMaxDepth = 64;
};

/// Builds the cover of a box, cylinder, capsule or convex mesh (spheres: the sphere itself).
SphereCover build_sphere_cover(const CollisionShape& shape, const SphereCoverSettings& settings);

/// Signed distance of `shape` at p_G (m, negative inside). For convex meshes outside the hull
/// this is the largest face-plane distance, a lower bound of the true distance.
double shape_signed_distance(const CollisionShape& shape, const Eigen::Vector3d& p_G);

/// Result of query_sphere_cover: the deciding leaf.
struct SphereCoverHit {
  /// min over the leaves of s(c) − r (m); +∞ when every leaf is at least the cutoff.
  double phi = std::numeric_limits<double>::infinity();
  Eigen::Vector3d center_O = Eigen::Vector3d::Zero();  ///< the deciding sphere's centre in O (m)
  double radius = 0.0;                                 ///< its radius (m)
  /// The deciding sphere: a leaf, or a coarse node (see coarse_above), −1 when none.
  SdfResult sdf;                                       ///< object SDF at center_O (no Hessian)
  int leaf = -1;
  int sdf_queries = 0;                                 ///< SDF evaluations spent
};

/// The minimum over the cover's leaves of s(c) − r when it is below `cutoff`, the shape posed
/// at X_OG in the object frame. Subtrees whose Lipschitz bound s(c) − R reaches the cutoff are
/// skipped, so the result does not depend on the pruning. A subtree whose bound is at least
/// `coarse_above` (m) is not opened: its bound stands for it. So the result is exact when the
/// leaf minimum is below coarse_above, and otherwise a lower bound of it that is itself at
/// least coarse_above (pass +∞ for the exact leaf minimum). Thread-safe, no allocation.
SphereCoverHit query_sphere_cover(const SphereCover& cover, const Eigen::Isometry3d& X_OG,
                                  const ObjectModel& object, double cutoff,
                                  double coarse_above = std::numeric_limits<double>::infinity());

}  // namespace frogger
