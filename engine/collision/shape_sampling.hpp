#pragma once
// Points on the surface of a robot collision shape, where the object SDF estimates how deep a
// shape sinks into a mesh object (the deepest point of a convex shape in a smooth object lies
// on the shape's surface; sampling it finely bounds the error by the object's curvature
// between samples).

#include <vector>

#include <Eigen/Core>

#include "robot/collision_shape.hpp"

namespace frogger {

/// Surface points of `shape` in its geometry frame G: vertices, edges and a grid on the faces
/// (boxes), rings on the side and caps (cylinders, capsules with their hemispheres), a latitude
/// grid (spheres), the hull vertices and face centroids (convex meshes). Consecutive samples are
/// at most about `spacing` apart (m), with at most `max_divisions` intervals along any edge or
/// ring segment so that large links stay cheap.
std::vector<Eigen::Vector3d> sample_shape_surface(const CollisionShape& shape, double spacing,
                                                  int max_divisions);

}  // namespace frogger
