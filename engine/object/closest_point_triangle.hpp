#pragma once
// Closest point on one triangle, with the feature (face, edge, vertex) it lies on: the sign and
// the normal of a mesh distance field depend on that feature's pseudonormal.

#include <Eigen/Core>
#include <cstdint>

namespace frogger {

/// The part of a triangle (a, b, c) that holds the closest point. Edge k joins vertex k and
/// vertex (k+1) mod 3.
enum class TriangleFeature : std::uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

struct TriangleClosestPoint {
  Eigen::Vector3d point;        ///< the closest point
  Eigen::Vector3d barycentric;  ///< weights of (a, b, c) that give `point`, summing to one
  TriangleFeature feature;
};

/// Exact closest point of triangle (a, b, c) to q (Voronoi-region walk; no division by a
/// vanishing area for the non-degenerate triangles the mesh cleaner keeps).
TriangleClosestPoint closest_point_on_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                               const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace frogger
