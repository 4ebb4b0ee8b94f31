#pragma once
// Bounding spheres of collision shapes and the conservative distance lower bounds the solver's
// broadphase takes from them (CollisionEvaluator::evaluate): a pair whose bound is not below
// the value that would matter is skipped without its exact query.

#include <Eigen/Core>

#include "robot/collision_shape.hpp"

namespace frogger {

/// A sphere in the shape's frame G that contains the whole shape.
struct BoundingSphere {
  Eigen::Vector3d center_G = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< m
};

/// Sphere: itself. Box: its half diagonal. Cylinder: √(r² + (L/2)²). Capsule: L/2 + r, all
/// about G's origin. Convex mesh: about the centre of its hull vertices' box, the farthest
/// vertex (no hull: the sphere around the FCL geometry's local box; no
/// geometry either: an infinite radius, which never prunes). The radius is rounded up by a relative 1e-12 + 1e-12 m, so the containment survives
/// the rounding of the world-frame centre.
BoundingSphere bounding_sphere(const CollisionShape& shape);

/// Euclidean distance from point p to the axis-aligned box [lower, upper] (0 inside).
double point_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lower,
                          const Eigen::Vector3d& upper);

/// Lower bound on the distance between two shapes contained in spheres (c_a, r_a), (c_b, r_b)
/// (≤ 0 when the spheres overlap): ‖c_a − c_b‖ − r_a − r_b.
double sphere_sphere_lower_bound(const Eigen::Vector3d& c_a, double r_a, const Eigen::Vector3d& c_b,
                                 double r_b);

}  // namespace frogger
