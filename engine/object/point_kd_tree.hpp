#pragma once
// A kd-tree over a point cloud (median splits on the box's longest axis, flat depth-first node
// array, left child at index + 1) answering k-nearest-neighbour queries without allocating.
// Its nodes also carry the hierarchy of the point cloud's winding number (point_winding_number).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace frogger {

class PointKdTree {
 public:
  /// Internal nodes: left child at index + 1, right child at `right_or_first`. Leaves: points
  /// [right_or_first, right_or_first + count) of the ordered point list.
  struct Node {
    Eigen::Vector3d lower;
    Eigen::Vector3d upper;
    std::int32_t right_or_first = 0;
    std::int32_t count = 0;  ///< 0 for internal nodes
    bool is_leaf() const { return count > 0; }
  };

  /// One neighbour of a query: the point's index in the input and its squared distance.
  struct Neighbour {
    std::int32_t index = -1;
    double squared_distance = 0.0;
  };

  /// Builds the tree over `points` (copied). At most 2^31 - 1 points.
  explicit PointKdTree(const std::vector<Eigen::Vector3d>& points);

  /// The k nearest points to q (fewer when the cloud has fewer), nearest first, written to
  /// `out` (size >= k). Returns how many were found. `skip` (an input index, or -1) is left
  /// out, so a point's neighbours can exclude itself. Thread-safe, no allocation.
  int k_nearest(const Eigen::Vector3d& q, int k, std::int32_t skip, std::span<Neighbour> out) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  /// Input index of ordered slot i.
  const std::vector<std::int32_t>& order() const { return order_; }
  /// Position of ordered slot i.
  const Eigen::Vector3d& point(std::int32_t slot) const { return ordered_points_[slot]; }
  std::size_t size() const { return order_.size(); }

  static constexpr int kLeafSize = 8;
  static constexpr int kMaxDepth = 64;

 private:
  std::int32_t build(const std::vector<Eigen::Vector3d>& points, std::int32_t first, std::int32_t end,
                     int depth);

  std::vector<Node> nodes_;
  std::vector<std::int32_t> order_;
  std::vector<Eigen::Vector3d> ordered_points_;
};

}  // namespace frogger
