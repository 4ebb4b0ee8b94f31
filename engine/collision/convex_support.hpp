#pragma once
// Support mappings of the convex shapes GJK works on: robot collision shapes and analytic
// primitive objects. A sphere is a point and a capsule a segment, each swept by a ball of
// radius `margin`: GJK runs on the core and the margins are subtracted afterwards, which is
// exact and keeps round shapes from slowing GJK's convergence.

#include <vector>

#include <Eigen/Core>

#include "object/primitive.hpp"
#include "robot/collision_shape.hpp"

namespace frogger {

struct ConvexSupport {
  enum class Kind { kPoint, kSegment, kBox, kCylinder, kEllipsoid, kVertices };
  Kind kind = Kind::kPoint;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box half sides, ellipsoid semi-axes (m)
  double half_length = 0.0;  ///< segment and cylinder: half length along z (m)
  double radius = 0.0;       ///< cylinder radius (m)
  double margin = 0.0;       ///< radius of the ball swept over the core (sphere, capsule) (m)
  /// kVertices: the convex hull's vertices (owned by the RobotModel's CollisionShape).
  const std::vector<Eigen::Vector3d>* vertices = nullptr;
  Eigen::Vector3d interior_point = Eigen::Vector3d::Zero();  ///< a point of the core, in G

  /// The core's farthest point along d_G (any d_G, zero included), in the shape frame G.
  Eigen::Vector3d support(const Eigen::Vector3d& d_G) const;
};

/// The support mapping of a robot collision shape, in its frame G.
ConvexSupport convex_support(const CollisionShape& shape);

/// The support mapping of an analytic primitive, in the object frame O.
ConvexSupport convex_support(const Primitive& primitive);

}  // namespace frogger
