#include "object/winding_number.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

#include "object/dipole_far_field.hpp"

namespace frogger {

using Eigen::Vector3d;

double triangle_solid_angle(const Vector3d& q, const Vector3d& a, const Vector3d& b,
                            const Vector3d& c) {
  // Van Oosterom & Strackee: tan(Omega / 2) = det[a b c] / (|a||b||c| + ...), all from q.
  const Vector3d qa = a - q;
  const Vector3d qb = b - q;
  const Vector3d qc = c - q;
  const double la = qa.norm();
  const double lb = qb.norm();
  const double lc = qc.norm();
  const double numerator = qa.dot(qb.cross(qc));
  const double denominator =
      la * lb * lc + qa.dot(qb) * lc + qa.dot(qc) * lb + qb.dot(qc) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

WindingNumberField::WindingNumberField(const TriangleBvh& bvh) : bvh_(&bvh) {
  const auto& nodes = bvh.nodes();
  dipoles_.resize(nodes.size());
  // Children always have larger indices than their parent, so a reverse sweep is bottom-up.
  std::vector<double> areas(nodes.size(), 0.0);
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const TriangleBvh::Node& node = nodes[i];
    Dipole& dipole = dipoles_[i];
    Vector3d weighted_centre = Vector3d::Zero();
    double area = 0.0;
    dipole.area_normal.setZero();
    dipole.moment.setZero();
    if (node.is_leaf()) {
      for (int slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const auto& t = bvh.corners(slot);
        const Vector3d normal = 0.5 * (t.b - t.a).cross(t.c - t.a);
        const double triangle_area = normal.norm();
        dipole.area_normal += normal;
        weighted_centre += triangle_area * (t.a + t.b + t.c) / 3.0;
        area += triangle_area;
      }
      dipole.centre = area > 0.0 ? Vector3d(weighted_centre / area)
                                 : Vector3d(0.5 * (node.lower + node.upper));
      for (int slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const auto& t = bvh.corners(slot);
        const Vector3d normal = 0.5 * (t.b - t.a).cross(t.c - t.a);
        dipole.moment += ((t.a + t.b + t.c) / 3.0 - dipole.centre) * normal.transpose();
      }
    } else {
      const std::size_t left = i + 1;
      const auto right = static_cast<std::size_t>(node.right_or_first);
      dipole.area_normal = dipoles_[left].area_normal + dipoles_[right].area_normal;
      weighted_centre = areas[left] * dipoles_[left].centre + areas[right] * dipoles_[right].centre;
      area = areas[left] + areas[right];
      dipole.centre = area > 0.0 ? Vector3d(weighted_centre / area)
                                 : Vector3d(0.5 * (node.lower + node.upper));
      // Shift each child's moment to the parent's centre.
      for (const std::size_t child : {left, right}) {
        dipole.moment += dipoles_[child].moment +
                         (dipoles_[child].centre - dipole.centre) * dipoles_[child].area_normal.transpose();
      }
    }
    areas[i] = area;
    // The farthest box corner bounds the distance of every triangle point from the centre.
    const Vector3d far_corner =
        (node.upper - dipole.centre).cwiseAbs().cwiseMax((dipole.centre - node.lower).cwiseAbs());
    dipole.radius = far_corner.norm();
  }
}

double WindingNumberField::evaluate(const Vector3d& q) const {
  const auto& nodes = bvh_->nodes();
  if (nodes.empty()) return 0.0;
  double solid_angle = 0.0;
  std::array<std::int32_t, 2 * TriangleBvh::kMaxDepth + 4> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::int32_t index = stack[--top];
    const Dipole& dipole = dipoles_[index];
    const Vector3d offset = dipole.centre - q;
    const double distance = offset.norm();
    if (distance > kAccuracy * dipole.radius) {
      solid_angle += dipole_far_field(dipole.area_normal, dipole.moment, offset, distance);
      continue;
    }
    const TriangleBvh::Node& node = nodes[index];
    if (node.is_leaf()) {
      for (int slot = node.right_or_first; slot < node.right_or_first + node.count; ++slot) {
        const auto& t = bvh_->corners(slot);
        solid_angle += triangle_solid_angle(q, t.a, t.b, t.c);
      }
      continue;
    }
    stack[top++] = index + 1;
    stack[top++] = node.right_or_first;
  }
  return solid_angle / (4.0 * std::numbers::pi);
}

double WindingNumberField::evaluate_exact(const Vector3d& q) const {
  double solid_angle = 0.0;
  for (std::size_t slot = 0; slot < bvh_->ordered_faces().size(); ++slot) {
    const auto& t = bvh_->corners(static_cast<std::int32_t>(slot));
    solid_angle += triangle_solid_angle(q, t.a, t.b, t.c);
  }
  return solid_angle / (4.0 * std::numbers::pi);
}

}  // namespace frogger
