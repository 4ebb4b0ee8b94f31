#include "object/point_kd_tree.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "common/error.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

double box_squared_distance(const Vector3d& q, const Vector3d& lower, const Vector3d& upper) {
  const Vector3d below = (lower - q).cwiseMax(0.0);
  const Vector3d above = (q - upper).cwiseMax(0.0);
  return (below + above).squaredNorm();
}

}  // namespace

PointKdTree::PointKdTree(const std::vector<Vector3d>& points) {
  require(points.size() < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()),
          "PointKdTree: too many points (" + std::to_string(points.size()) + ")");
  const auto n = static_cast<std::int32_t>(points.size());
  order_.resize(points.size());
  for (std::int32_t i = 0; i < n; ++i) order_[i] = i;
  if (n > 0) {
    nodes_.reserve(2 * static_cast<std::size_t>(n / kLeafSize + 1));
    build(points, 0, n, 0);
  }
  ordered_points_.resize(points.size());
  for (std::int32_t i = 0; i < n; ++i) ordered_points_[i] = points[order_[i]];
}

std::int32_t PointKdTree::build(const std::vector<Vector3d>& points, std::int32_t first,
                                std::int32_t end, int depth) {
  const auto index = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = -lower;
  for (std::int32_t i = first; i < end; ++i) {
    lower = lower.cwiseMin(points[order_[i]]);
    upper = upper.cwiseMax(points[order_[i]]);
  }
  nodes_[index].lower = lower;
  nodes_[index].upper = upper;
  const std::int32_t count = end - first;
  // Median splits halve the count, so depth stays below log2(2^31) < kMaxDepth; the depth
  // test only guards against that reasoning being wrong.
  if (count <= kLeafSize || !((upper - lower).maxCoeff() > 0.0) || depth >= kMaxDepth) {
    nodes_[index].right_or_first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (upper - lower).maxCoeff(&axis);
  const std::int32_t middle = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + end,
                   [&](std::int32_t a, std::int32_t b) { return points[a][axis] < points[b][axis]; });
  build(points, first, middle, depth + 1);  // lands at index + 1
  const std::int32_t right = build(points, middle, end, depth + 1);
  nodes_[index].right_or_first = right;
  nodes_[index].count = 0;
  return index;
}

int PointKdTree::k_nearest(const Vector3d& q, int k, std::int32_t skip,
                           std::span<Neighbour> out) const {
  if (nodes_.empty() || k <= 0) return 0;
  int found = 0;
  double worst = std::numeric_limits<double>::infinity();
  // Each entry carries its box's squared distance, computed once when its parent is opened; a
  // child already farther than the k-th nearest is not pushed.
  struct Entry {
    std::int32_t node;
    double squared_distance;
  };
  std::array<Entry, 2 * kMaxDepth + 4> stack;
  int top = 0;
  stack[top++] = {0, box_squared_distance(q, nodes_[0].lower, nodes_[0].upper)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.squared_distance >= worst) continue;  // worst is +inf until k are found
    const Node& node = nodes_[entry.node];
    if (node.is_leaf()) {
      for (std::int32_t slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const double d2 = (ordered_points_[slot] - q).squaredNorm();
        if (d2 >= worst || order_[slot] == skip) continue;
        // Insertion into the sorted list (k is small).
        int position = found < k ? found++ : k - 1;
        while (position > 0 && out[position - 1].squared_distance > d2) {
          out[position] = out[position - 1];
          --position;
        }
        out[position] = {order_[slot], d2};
        if (found == k) worst = out[k - 1].squared_distance;
      }
      continue;
    }
    const std::int32_t left = entry.node + 1;
    const std::int32_t right = node.right_or_first;
    const double d_left = box_squared_distance(q, nodes_[left].lower, nodes_[left].upper);
    const double d_right = box_squared_distance(q, nodes_[right].lower, nodes_[right].upper);
    // Push the farther child first so the nearer one is searched first.
    const bool left_nearer = d_left <= d_right;
    const Entry nearer = left_nearer ? Entry{left, d_left} : Entry{right, d_right};
    const Entry farther = left_nearer ? Entry{right, d_right} : Entry{left, d_left};
    if (farther.squared_distance < worst) stack[top++] = farther;
    if (nearer.squared_distance < worst) stack[top++] = nearer;
  }
  return found;
}

}  // namespace frogger
