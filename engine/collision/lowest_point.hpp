#pragma once
// Support point of a convex robot collision shape along −z of the world: its lowest point. Its
// height is the exact signed distance of the shape to the table plane z = 0.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/collision_shape.hpp"

namespace frogger {

/// p_WS: a point of `shape` (posed at X_WG) with the smallest world z (m). Ties (e.g. a box
/// face parallel to the table) are broken deterministically; the height is the same.
Eigen::Vector3d lowest_point_W(const CollisionShape& shape, const Eigen::Isometry3d& X_WG);

}  // namespace frogger
