#include "object/triangle_bvh.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <utility>

namespace frogger {
namespace {

using Eigen::Vector3d;

constexpr int kLeafSize = 4;
constexpr int kBinCount = 16;

struct Box {
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Vector3d& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void grow(const Box& other) {
    lower = lower.cwiseMin(other.lower);
    upper = upper.cwiseMax(other.upper);
  }
  double half_area() const {
    if (!(upper.array() >= lower.array()).all()) return 0.0;
    const Vector3d e = upper - lower;
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
};

double squared_distance_to_box(const Vector3d& q, const Vector3d& lower, const Vector3d& upper) {
  const Vector3d outside = (lower - q).cwiseMax(q - upper).cwiseMax(0.0);
  return outside.squaredNorm();
}

struct Builder {
  const std::vector<Box>& boxes;
  const std::vector<Vector3d>& centroids;
  std::vector<std::int32_t>& order;
  std::vector<TriangleBvh::Node>& nodes;
  int max_depth_seen = 0;

  // Builds the subtree over order[begin, end) and returns its node index.
  int build(int begin, int end, int depth) {
    max_depth_seen = std::max(max_depth_seen, depth);
    const int index = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Box bounds;
    Box centroid_bounds;
    for (int i = begin; i < end; ++i) {
      bounds.grow(boxes[order[i]]);
      centroid_bounds.grow(centroids[order[i]]);
    }
    nodes[index].lower = bounds.lower;
    nodes[index].upper = bounds.upper;
    const int count = end - begin;
    const auto make_leaf = [&] {
      nodes[index].right_or_first = begin;
      nodes[index].count = count;
      return index;
    };
    if (count <= kLeafSize || depth >= TriangleBvh::kMaxDepth) return make_leaf();

    const int split = find_split(begin, end, centroid_bounds);
    if (split <= begin || split >= end) return make_leaf();
    build(begin, split, depth + 1);
    const int right = build(split, end, depth + 1);
    nodes[index].right_or_first = right;
    nodes[index].count = 0;
    return index;
  }

  // Binned surface-area heuristic over the widest centroid axis; falls back to a median split
  // when all centroids coincide on that axis. Returns the partition point.
  int find_split(int begin, int end, const Box& centroid_bounds) {
    const Vector3d extent = centroid_bounds.upper - centroid_bounds.lower;
    int axis = 0;
    extent.maxCoeff(&axis);
    const auto by_axis = [&](std::int32_t l, std::int32_t r) {
      return centroids[l][axis] < centroids[r][axis];
    };
    if (!(extent[axis] > 0.0)) {
      const int mid = (begin + end) / 2;
      std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, by_axis);
      return mid;
    }
    std::array<Box, kBinCount> bin_boxes;
    std::array<int, kBinCount> bin_counts{};
    const double scale = kBinCount / extent[axis];
    const auto bin_of = [&](std::int32_t t) {
      const int bin = static_cast<int>((centroids[t][axis] - centroid_bounds.lower[axis]) * scale);
      return std::clamp(bin, 0, kBinCount - 1);
    };
    for (int i = begin; i < end; ++i) {
      const int bin = bin_of(order[i]);
      bin_boxes[bin].grow(boxes[order[i]]);
      ++bin_counts[bin];
    }
    // Sweep from the right to get suffix costs, then from the left for the best boundary.
    std::array<double, kBinCount> right_cost{};
    Box right_box;
    int right_count = 0;
    for (int b = kBinCount - 1; b > 0; --b) {
      right_box.grow(bin_boxes[b]);
      right_count += bin_counts[b];
      right_cost[b] = right_box.half_area() * right_count;
    }
    Box left_box;
    int left_count = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    int best_boundary = -1;
    for (int b = 1; b < kBinCount; ++b) {
      left_box.grow(bin_boxes[b - 1]);
      left_count += bin_counts[b - 1];
      if (left_count == 0 || left_count == end - begin) continue;
      const double cost = left_box.half_area() * left_count + right_cost[b];
      if (cost < best_cost) {
        best_cost = cost;
        best_boundary = b;
      }
    }
    if (best_boundary < 0) {
      const int mid = (begin + end) / 2;
      std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, by_axis);
      return mid;
    }
    const auto middle = std::partition(order.begin() + begin, order.begin() + end,
                                       [&](std::int32_t t) { return bin_of(t) < best_boundary; });
    return static_cast<int>(middle - order.begin());
  }
};

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  const int face_count = static_cast<int>(mesh.faces.size());
  std::vector<Box> boxes(face_count);
  std::vector<Vector3d> centroids(face_count);
  for (int f = 0; f < face_count; ++f) {
    for (int k = 0; k < 3; ++k) boxes[f].grow(mesh.vertices[mesh.faces[f][k]]);
    centroids[f] = 0.5 * (boxes[f].lower + boxes[f].upper);
  }
  ordered_faces_.resize(face_count);
  std::iota(ordered_faces_.begin(), ordered_faces_.end(), 0);
  nodes_.reserve(2 * static_cast<std::size_t>(face_count / kLeafSize + 1));
  if (face_count > 0) {
    Builder builder{boxes, centroids, ordered_faces_, nodes_};
    builder.build(0, face_count, 0);
    depth_ = builder.max_depth_seen;
  }
  nodes_.shrink_to_fit();
  ordered_corners_.resize(face_count);
  for (int slot = 0; slot < face_count; ++slot) {
    const Eigen::Vector3i& face = mesh.faces[ordered_faces_[slot]];
    ordered_corners_[slot] = {mesh.vertices[face[0]], mesh.vertices[face[1]],
                              mesh.vertices[face[2]]};
  }
}

TriangleBvh::Hit TriangleBvh::closest_point(const Vector3d& q) const {
  Hit best;
  if (nodes_.empty()) return best;
  // Each stack entry carries its box's lower bound so stale entries are skipped on pop.
  std::array<std::pair<std::int32_t, double>, 2 * kMaxDepth + 4> stack;
  int top = 0;
  stack[top++] = {0, squared_distance_to_box(q, nodes_[0].lower, nodes_[0].upper)};
  while (top > 0) {
    const auto [index, bound] = stack[--top];
    if (bound >= best.squared_distance) continue;
    const Node& node = nodes_[index];
    if (node.is_leaf()) {
      for (int slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const Corners& t = ordered_corners_[slot];
        const TriangleClosestPoint candidate = closest_point_on_triangle(q, t.a, t.b, t.c);
        const double squared = (candidate.point - q).squaredNorm();
        if (squared < best.squared_distance) {
          best.squared_distance = squared;
          best.triangle = ordered_faces_[slot];
          best.closest = candidate;
        }
      }
      continue;
    }
    const std::int32_t left = index + 1;
    const std::int32_t right = node.right_or_first;
    const double left_bound = squared_distance_to_box(q, nodes_[left].lower, nodes_[left].upper);
    const double right_bound =
        squared_distance_to_box(q, nodes_[right].lower, nodes_[right].upper);
    // Push the farther child first so the nearer one is searched first.
    if (left_bound <= right_bound) {
      if (right_bound < best.squared_distance) stack[top++] = {right, right_bound};
      if (left_bound < best.squared_distance) stack[top++] = {left, left_bound};
    } else {
      if (left_bound < best.squared_distance) stack[top++] = {left, left_bound};
      if (right_bound < best.squared_distance) stack[top++] = {right, right_bound};
    }
  }
  return best;
}

std::size_t TriangleBvh::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + ordered_faces_.capacity() * sizeof(std::int32_t) +
         ordered_corners_.capacity() * sizeof(Corners);
}

}  // namespace frogger

