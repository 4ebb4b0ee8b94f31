#pragma once
// Collision geometry attached to a robot link.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fcl/geometry/collision_geometry.h>

namespace frogger {

enum class ShapeType { kBox, kSphere, kCylinder, kCapsule, kConvexMesh };

/// "box", "sphere", "cylinder", "capsule" or "convex_mesh".
const char* to_string(ShapeType type);

/// One URDF <collision> element, in the link frame L. The geometry frame G is the URDF
/// collision <origin>; cylinders and capsules have their axis along G's z axis, centred at G.
/// A capsule is a segment of `length` swept by a sphere of `radius` (total length + 2 radius).
struct CollisionShape {
  std::string name;  ///< URDF collision `name` attribute, may be empty
  ShapeType type = ShapeType::kSphere;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full side lengths (m), boxes only
  double radius = 0.0;  ///< sphere, cylinder, capsule (m)
  double length = 0.0;  ///< cylinder, capsule segment (m)
  std::string mesh_filename;  ///< convex meshes: the URDF filename
  /// Convex meshes: the hull's vertices in G (mesh scale applied) and its triangles
  /// (counter-clockwise seen from outside).
  std::shared_ptr<const std::vector<Eigen::Vector3d>> hull_vertices;
  std::shared_ptr<const std::vector<Eigen::Vector3i>> hull_triangles;
  /// The FCL shape in G, its local AABB already computed. Shared by every user of the model:
  /// treat it as read-only (FCL wants a non-const pointer for its CollisionObject).
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
};

}  // namespace frogger
