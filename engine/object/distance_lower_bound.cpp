#include "object/distance_lower_bound.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "object/closest_point_triangle.hpp"

namespace frogger {
namespace {

// Squared distance from q to the box [lower, upper] (0 inside).
double squared_box_gap(const Eigen::Vector3d& q, const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  const Eigen::Vector3d gap = (lower - q).cwiseMax(q - upper).cwiseMax(0.0);
  return gap.squaredNorm();
}

}  // namespace

bool distance_proven_at_least(const ObjectModel& object, const Eigen::Vector3d& p_O, double bound) {
  const MeshDistanceField* field = object.mesh_field();
  if (field == nullptr || !(bound > 0.0) || !std::isfinite(bound)) return false;
  const SignGrid* grid = field->sign_grid();
  if (grid == nullptr || grid->sign(p_O) != 1) return false;
  const TriangleBvh& bvh = field->bvh();
  const auto& nodes = bvh.nodes();
  if (nodes.empty()) return false;
  const double bound_squared = bound * bound;
  std::array<std::int32_t, 2 * TriangleBvh::kMaxDepth + 4> stack;
  int top = 0;
  if (squared_box_gap(p_O, nodes[0].lower, nodes[0].upper) >= bound_squared) return true;
  stack[static_cast<std::size_t>(top++)] = 0;
  while (top > 0) {
    const TriangleBvh::Node& node = nodes[static_cast<std::size_t>(stack[static_cast<std::size_t>(--top)])];
    if (node.is_leaf()) {
      for (std::int32_t slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const TriangleBvh::Corners& t = bvh.corners(slot);
        const TriangleClosestPoint c = closest_point_on_triangle(p_O, t.a, t.b, t.c);
        if ((c.point - p_O).squaredNorm() < bound_squared) return false;
      }
      continue;
    }
    for (const std::int32_t child : {node.right_or_first, static_cast<std::int32_t>(&node - nodes.data()) + 1}) {
      const TriangleBvh::Node& n = nodes[static_cast<std::size_t>(child)];
      if (squared_box_gap(p_O, n.lower, n.upper) < bound_squared) stack[static_cast<std::size_t>(top++)] = child;
    }
  }
  return true;
}

}  // namespace frogger
