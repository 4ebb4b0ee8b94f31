#include "object/oriented_bounding_box.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Tight box of the vertices along the given orthonormal axes, axes sorted by extent.
OrientedBox fit_box(const TriangleMesh& mesh, const Matrix3d& axes) {
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = -lower;
  for (const Vector3d& v : mesh.vertices) {
    const Vector3d local = axes.transpose() * v;
    lower = lower.cwiseMin(local);
    upper = upper.cwiseMax(local);
  }
  const Vector3d half = 0.5 * (upper - lower);
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return half[a] > half[b]; });
  OrientedBox box;
  box.center = axes * (0.5 * (upper + lower));
  for (int i = 0; i < 3; ++i) {
    box.axes.col(i) = axes.col(order[i]);
    box.half_extents[i] = half[order[i]];
  }
  if (box.axes.determinant() < 0.0) box.axes.col(2) = -box.axes.col(2);
  return box;
}

}  // namespace

AxisAlignedBox compute_axis_aligned_box(const TriangleMesh& mesh) {
  AxisAlignedBox box;
  if (mesh.vertices.empty()) return box;
  box.lower = box.upper = mesh.vertices.front();
  for (const Vector3d& v : mesh.vertices) {
    box.lower = box.lower.cwiseMin(v);
    box.upper = box.upper.cwiseMax(v);
  }
  return box;
}

OrientedBox compute_oriented_box(const TriangleMesh& mesh) {
  // Surface covariance: uniform density on each triangle, whose second moment is
  // (sum_i v_i v_i^T + s s^T) / 12 with s the sum of its corners.
  double total_area = 0.0;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d& b = mesh.vertices[f[1]];
    const Vector3d& c = mesh.vertices[f[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const Vector3d sum = a + b + c;
    total_area += area;
    first += area * sum / 3.0;
    second += area / 12.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  const OrientedBox aligned = fit_box(mesh, Matrix3d::Identity());
  if (!(total_area > 0.0)) return aligned;
  const Vector3d mean = first / total_area;
  const Matrix3d covariance = second / total_area - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> solver(covariance);
  const OrientedBox principal = fit_box(mesh, solver.eigenvectors());
  return principal.half_extents.prod() < aligned.half_extents.prod() ? principal : aligned;
}

}  // namespace frogger
