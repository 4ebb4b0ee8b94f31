#include "collision/lowest_point.hpp"

#include <cmath>
#include <limits>

namespace frogger {
namespace {

// +1 or −1 so that sign · v ≤ 0 (−1 for v ≥ 0): the direction that lowers the point.
double lowering_sign(double v) { return v > 0.0 ? -1.0 : 1.0; }

}  // namespace

Eigen::Vector3d lowest_point_W(const CollisionShape& shape, const Eigen::Isometry3d& X_WG) {
  const Eigen::Matrix3d& R_WG = X_WG.linear();
  const Eigen::Vector3d p_WG = X_WG.translation();
  const Eigen::Vector3d down_G = R_WG.transpose() * -Eigen::Vector3d::UnitZ();
  switch (shape.type) {
    case ShapeType::kSphere:
      return p_WG - shape.radius * Eigen::Vector3d::UnitZ();
    case ShapeType::kBox: {
      Eigen::Vector3d corner_G;
      for (int i = 0; i < 3; ++i) {
        corner_G[i] = -lowering_sign(down_G[i]) * 0.5 * shape.box_size[i];
      }
      return X_WG * corner_G;
    }
    case ShapeType::kCylinder: {
      // Lowest end cap, then the rim point furthest down in that cap's plane.
      const double end = -lowering_sign(down_G.z()) * 0.5 * shape.length;
      Eigen::Vector3d radial_G(down_G.x(), down_G.y(), 0.0);
      const double norm = radial_G.norm();
      radial_G = norm > 1e-12 ? Eigen::Vector3d(radial_G / norm) : Eigen::Vector3d::Zero();
      return X_WG * (Eigen::Vector3d(0.0, 0.0, end) + shape.radius * radial_G);
    }
    case ShapeType::kCapsule: {
      const double end = -lowering_sign(down_G.z()) * 0.5 * shape.length;
      return X_WG * Eigen::Vector3d(0.0, 0.0, end) - shape.radius * Eigen::Vector3d::UnitZ();
    }
    case ShapeType::kConvexMesh: {
      Eigen::Vector3d best = p_WG;
      double best_z = std::numeric_limits<double>::infinity();
      if (shape.hull_vertices) {
        for (const Eigen::Vector3d& v_G : *shape.hull_vertices) {
          const Eigen::Vector3d v_W = X_WG * v_G;
          if (v_W.z() < best_z) {
            best_z = v_W.z();
            best = v_W;
          }
        }
      }
      return best;
    }
  }
  return p_WG;
}

}  // namespace frogger
