#pragma once
// Bounding boxes of a mesh. The oriented box feeds the initial-guess sampler (method.md §8),
// which aligns the palm with its axes.

#include <Eigen/Core>

#include "object/triangle_mesh.hpp"

namespace frogger {

struct AxisAlignedBox {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();  ///< [m], in O
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();  ///< [m], in O
};

/// Box B with pose X_OB = (axes, center): points p_OB + axes * u for |u_i| <= half_extents_i.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< p_OB [m]
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();      ///< R_OB, right-handed, columns = axes
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< [m], along each axis
};

AxisAlignedBox compute_axis_aligned_box(const TriangleMesh& mesh);

/// Principal axes of the surface (area-weighted covariance of the triangles), fitted tightly to
/// the vertices; the axis-aligned box is returned instead when it is smaller. Axes are sorted
/// by decreasing half extent.
OrientedBox compute_oriented_box(const TriangleMesh& mesh);

}  // namespace frogger
