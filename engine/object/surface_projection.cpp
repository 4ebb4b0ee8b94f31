#include "object/surface_projection.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "object/point_denoise.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d quadratic_basis(double x, double y) {
  Vector6d b;
  b << 1.0, x, y, x * x, x * y, y * y;
  return b;
}

}  // namespace

std::size_t project_vertices_onto_samples(TriangleMesh& mesh, const PointKdTree& tree,
                                          const std::vector<Vector3d>& samples,
                                          const SurfaceProjectionOptions& options) {
  const int k = std::max(3, options.neighbours);
  std::vector<PointKdTree::Neighbour> found(static_cast<std::size_t>(k));
  std::vector<Vector3d> local;
  local.reserve(static_cast<std::size_t>(k));
  const double max_gap_squared = options.max_gap * options.max_gap;
  const double inverse_h2 = options.bandwidth > 0.0 ? 1.0 / (options.bandwidth * options.bandwidth) : 0.0;
  std::size_t moved = 0;
  Vector3d mean, normal;
  for (Vector3d& v : mesh.vertices) {
    const int count = tree.k_nearest(v, k, -1, found);
    if (count < 3 || found[0].squared_distance > max_gap_squared) continue;
    local.clear();
    for (int m = 0; m < count; ++m) local.push_back(samples[static_cast<std::size_t>(found[m].index)]);
    if (!fit_robust_plane(local, options.bandwidth, mean, normal)) continue;
    // Height above the plane: the plane's, or with enough samples the weighted least-squares
    // quadratic height field over it (no r^2 / 4R sagitta on curved surfaces).
    const Vector3d t1 = normal.unitOrthogonal();
    const Vector3d t2 = normal.cross(t1);
    const Vector3d dv = v - mean;
    const double xv = t1.dot(dv), yv = t2.dot(dv);
    double height = 0.0;
    if (count >= 10) {
      Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
      Vector6d right = Vector6d::Zero();
      double scale = 0.0;
      for (const Vector3d& p : local) scale = std::max(scale, (p - mean).squaredNorm());
      const double inverse_scale = scale > 0.0 ? 1.0 / std::sqrt(scale) : 1.0;  // conditioning
      for (const Vector3d& p : local) {
        const Vector3d d = p - mean;
        const double z = normal.dot(d);
        const double w = inverse_h2 > 0.0 ? std::exp(-z * z * inverse_h2) : 1.0;
        const Vector6d b = quadratic_basis(t1.dot(d) * inverse_scale, t2.dot(d) * inverse_scale);
        normal_matrix += w * b * b.transpose();
        right += w * z * b;
      }
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal_matrix);
      const Vector6d coefficients = solver.solve(right);
      const double fitted = quadratic_basis(xv * inverse_scale, yv * inverse_scale).dot(coefficients);
      // Rank-deficient fits (samples on a line) or wild ones fall back to the plane.
      const double trust = std::sqrt(scale);
      if (solver.info() == Eigen::Success && std::isfinite(fitted) && std::abs(fitted) < 0.5 * trust &&
          solver.vectorD().cwiseAbs().minCoeff() > 1e-9 * solver.vectorD().cwiseAbs().maxCoeff()) {
        height = fitted;
      }
    }
    Vector3d move = (height - normal.dot(dv)) * normal;
    const double length = move.norm();
    if (length > options.max_move) move *= options.max_move / length;
    v += move;
    ++moved;
  }
  return moved;
}

}  // namespace frogger
