#include "collision/bounding_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace frogger {
namespace {

// Rounding allowance on a radius: relative and absolute (m).
constexpr double kRelativeSlack = 1e-12;
constexpr double kAbsoluteSlack = 1e-12;

}  // namespace

BoundingSphere bounding_sphere(const CollisionShape& shape) {
  BoundingSphere sphere;
  switch (shape.type) {
    case ShapeType::kSphere:
      sphere.radius = shape.radius;
      break;
    case ShapeType::kBox:
      sphere.radius = 0.5 * shape.box_size.norm();
      break;
    case ShapeType::kCylinder:
      sphere.radius = std::hypot(shape.radius, 0.5 * shape.length);
      break;
    case ShapeType::kCapsule:
      sphere.radius = 0.5 * shape.length + shape.radius;
      break;
    case ShapeType::kConvexMesh: {
      if (!shape.hull_vertices || shape.hull_vertices->empty()) {
        // No hull to bound: the sphere around the FCL box, or none at all (never prunes).
        if (!shape.geometry) {
          sphere.radius = std::numeric_limits<double>::infinity();
          return sphere;
        }
        const fcl::AABBd& box = shape.geometry->aabb_local;
        sphere.center_G = 0.5 * (box.min_ + box.max_);
        sphere.radius = 0.5 * (box.max_ - box.min_).norm();
        break;
      }
      Eigen::Vector3d lower = shape.hull_vertices->front(), upper = lower;
      for (const Eigen::Vector3d& v : *shape.hull_vertices) {
        lower = lower.cwiseMin(v);
        upper = upper.cwiseMax(v);
      }
      sphere.center_G = 0.5 * (lower + upper);
      for (const Eigen::Vector3d& v : *shape.hull_vertices) {
        sphere.radius = std::max(sphere.radius, (v - sphere.center_G).norm());
      }
      break;
    }
  }
  sphere.radius = sphere.radius * (1.0 + kRelativeSlack) + kAbsoluteSlack;
  return sphere;
}

double point_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lower,
                          const Eigen::Vector3d& upper) {
  return (lower - p).cwiseMax(p - upper).cwiseMax(0.0).norm();
}

double sphere_sphere_lower_bound(const Eigen::Vector3d& c_a, double r_a, const Eigen::Vector3d& c_b,
                                 double r_b) {
  return (c_a - c_b).norm() - r_a - r_b;
}

}  // namespace frogger
