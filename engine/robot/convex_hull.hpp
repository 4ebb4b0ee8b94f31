#pragma once
// Convex hull of a mesh file, used as the collision geometry of URDF <mesh> elements.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frogger {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;   ///< hull vertices only
  std::vector<Eigen::Vector3i> triangles;  ///< counter-clockwise seen from outside
};

/// Most triangles a link mesh may have (its hull is what collides; qhull's time grows with it).
inline constexpr std::size_t kMaxLinkMeshTriangles = 1'000'000;

/// Loads mesh bytes with the process's mesh loader (read_mesh_bytes: format from `filename`'s
/// extension, allowlist, no external references, caps), scales the vertices per axis and
/// computes their convex hull with qhull. Throws InputError naming `filename` when the bytes are
/// not a readable mesh, have no triangles, or are degenerate (all points on a plane or a line).
ConvexHull convex_hull_of_mesh(const std::string& mesh_bytes, const std::string& filename,
                               const Eigen::Vector3d& scale);

/// Convex hull of a point cloud (at least 4 points not on one plane). `what` names the input
/// in error messages.
ConvexHull convex_hull_of_points(const std::vector<Eigen::Vector3d>& points, const std::string& what);

}  // namespace frogger
