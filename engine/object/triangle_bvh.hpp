#pragma once
// A compact bounding-volume hierarchy (axis-aligned boxes, binned SAH splits, flat depth-first
// node array) over a triangle mesh, answering exact closest-point queries without allocating.
// Chosen over FCL's BVH distance query on measured speed (see tests/bench/object).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "object/closest_point_triangle.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

class TriangleBvh {
 public:
  /// One node. Internal nodes: the left child follows at index + 1, the right child is at
  /// `right_or_first`. Leaves: triangles [right_or_first, right_or_first + count) of the ordered
  /// triangle list.
  struct Node {
    Eigen::Vector3d lower;
    Eigen::Vector3d upper;
    std::int32_t right_or_first = 0;
    std::int32_t count = 0;  ///< 0 for internal nodes
    bool is_leaf() const { return count > 0; }
  };

  /// The corners of one triangle, stored in slot order next to each other.
  struct Corners {
    Eigen::Vector3d a, b, c;
  };

  /// Result of a closest-point query.
  struct Hit {
    std::int32_t triangle = -1;  ///< index into the mesh's faces; -1 if nothing was found
    double squared_distance = std::numeric_limits<double>::infinity();
    TriangleClosestPoint closest{};
  };

  /// Builds the tree over `mesh` (which must outlive nothing: the triangle corners are copied).
  explicit TriangleBvh(const TriangleMesh& mesh);

  /// Exact closest point of the mesh to q. Thread-safe, no allocation.
  Hit closest_point(const Eigen::Vector3d& q) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  /// Mesh face index of the ordered triangle slot i (leaves refer to slots).
  const std::vector<std::int32_t>& ordered_faces() const { return ordered_faces_; }
  /// Corners of the triangle in slot i.
  const Corners& corners(std::int32_t slot) const { return ordered_corners_[slot]; }
  /// Depth of the deepest leaf (root = 0).
  int depth() const { return depth_; }
  std::size_t memory_bytes() const;

  /// Traversal stacks are fixed arrays of this size; the builder never goes deeper.
  static constexpr int kMaxDepth = 60;

 private:
  std::vector<Node> nodes_;
  std::vector<std::int32_t> ordered_faces_;
  std::vector<Corners> ordered_corners_;  // triangle corners in slot order, for cache locality
  int depth_ = 0;
};

}  // namespace frogger
