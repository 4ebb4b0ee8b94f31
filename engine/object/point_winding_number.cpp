#include "object/point_winding_number.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "object/dipole_far_field.hpp"

namespace frogger {

using Eigen::Vector3d;

PointWindingNumber::PointWindingNumber(const PointKdTree& tree, const std::vector<Vector3d>& normals,
                                       const std::vector<double>& areas)
    : tree_(&tree) {
  require(normals.size() == tree.size() && areas.size() == tree.size(),
          "PointWindingNumber: normals and areas must have one entry per point");
  const std::size_t n = tree.size();
  slot_area_normals_.resize(n);
  slot_softening_squared_.resize(n);
  for (std::size_t slot = 0; slot < n; ++slot) {
    const std::int32_t i = tree.order()[slot];
    slot_area_normals_[slot] = areas[i] * normals[i];
    slot_softening_squared_[slot] = areas[i] / std::numbers::pi;
  }
  const auto& nodes = tree.nodes();
  dipoles_.resize(nodes.size());
  std::vector<double> total_area(nodes.size(), 0.0);
  // Children have larger indices than their parent: a reverse sweep is bottom-up.
  for (std::size_t index = nodes.size(); index-- > 0;) {
    const PointKdTree::Node& node = nodes[index];
    Dipole& dipole = dipoles_[index];
    dipole.area_normal.setZero();
    dipole.moment.setZero();
    double area = 0.0;
    Vector3d weighted = Vector3d::Zero();
    if (node.is_leaf()) {
      for (std::int32_t slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const double a = areas[tree.order()[slot]];
        area += a;
        weighted += a * tree.point(slot);
        dipole.area_normal += slot_area_normals_[slot];
      }
      dipole.centre = area > 0.0 ? Vector3d(weighted / area) : Vector3d(0.5 * (node.lower + node.upper));
      for (std::int32_t slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        dipole.moment += (tree.point(slot) - dipole.centre) * slot_area_normals_[slot].transpose();
      }
    } else {
      const std::size_t left = index + 1;
      const auto right = static_cast<std::size_t>(node.right_or_first);
      area = total_area[left] + total_area[right];
      weighted = total_area[left] * dipoles_[left].centre + total_area[right] * dipoles_[right].centre;
      dipole.centre = area > 0.0 ? Vector3d(weighted / area) : Vector3d(0.5 * (node.lower + node.upper));
      for (const std::size_t child : {left, right}) {
        dipole.area_normal += dipoles_[child].area_normal;
        dipole.moment += dipoles_[child].moment +
                         (dipoles_[child].centre - dipole.centre) * dipoles_[child].area_normal.transpose();
      }
    }
    total_area[index] = area;
    const Vector3d far_corner =
        (node.upper - dipole.centre).cwiseAbs().cwiseMax((dipole.centre - node.lower).cwiseAbs());
    dipole.far_squared = kAccuracy * kAccuracy * far_corner.squaredNorm();
  }
}

double PointWindingNumber::point_term(const Vector3d& q, const Vector3d& p, const Vector3d& area_normal,
                                      double softening_squared) {
  const Vector3d offset = p - q;
  const double r2 = offset.squaredNorm() + softening_squared;
  return area_normal.dot(offset) / (r2 * std::sqrt(r2));
}

double PointWindingNumber::evaluate(const Vector3d& q) const {
  const auto& nodes = tree_->nodes();
  if (nodes.empty()) return 0.0;
  double sum = 0.0;
  std::array<std::int32_t, 2 * PointKdTree::kMaxDepth + 4> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::int32_t index = stack[--top];
    const Dipole& dipole = dipoles_[index];
    const Vector3d offset = dipole.centre - q;
    const double squared = offset.squaredNorm();
    if (squared > dipole.far_squared) {
      sum += dipole_far_field(dipole.area_normal, dipole.moment, offset, std::sqrt(squared));
      continue;
    }
    const PointKdTree::Node& node = nodes[index];
    if (node.is_leaf()) {
      for (std::int32_t slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        sum += point_term(q, tree_->point(slot), slot_area_normals_[slot], slot_softening_squared_[slot]);
      }
      continue;
    }
    stack[top++] = index + 1;
    stack[top++] = node.right_or_first;
  }
  return sum / (4.0 * std::numbers::pi);
}

double PointWindingNumber::evaluate_exact(const Vector3d& q) const {
  double sum = 0.0;
  for (std::size_t slot = 0; slot < tree_->size(); ++slot) {
    const auto s = static_cast<std::int32_t>(slot);
    sum += point_term(q, tree_->point(s), slot_area_normals_[slot], slot_softening_squared_[slot]);
  }
  return sum / (4.0 * std::numbers::pi);
}

}  // namespace frogger
