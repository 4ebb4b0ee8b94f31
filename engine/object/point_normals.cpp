#include "object/point_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "object/point_orientation.hpp"

namespace frogger {

using Eigen::Vector3d;

bool fit_local_plane(const std::vector<Vector3d>& points, const NeighbourLists& neighbours, std::size_t i,
                     int min_neighbours, Vector3d& mean, Vector3d& normal) {
  const int found = neighbours.count(i);
  if (found < min_neighbours) return false;
  mean = points[i];
  for (int m = 0; m < found; ++m) mean += points[neighbours.at(i, m)];
  mean /= found + 1;
  Eigen::Matrix3d covariance = (points[i] - mean) * (points[i] - mean).transpose();
  for (int m = 0; m < found; ++m) {
    const Vector3d d = points[neighbours.at(i, m)] - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  normal = solver.eigenvectors().col(0);  // eigenvalues ascending
  if (!(normal.allFinite() && normal.norm() > 0.5)) return false;
  normal.normalize();
  return true;
}

std::vector<Vector3d> estimate_pca_normals(const std::vector<Vector3d>& points, const NeighbourLists& neighbours) {
  std::vector<Vector3d> normals(points.size(), Vector3d::UnitZ());
  Vector3d mean, normal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (fit_local_plane(points, neighbours, i, 2, mean, normal)) normals[i] = normal;
  }
  return normals;
}

void orient_toward_viewpoints(const std::vector<Vector3d>& points, const std::vector<Vector3d>& viewpoints,
                              const std::vector<std::int32_t>& view_of_point, std::vector<Vector3d>& normals) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vector3d to_view = Vector3d::Zero();
    if (!view_of_point.empty()) {
      to_view = viewpoints[static_cast<std::size_t>(view_of_point[i])] - points[i];
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (const Vector3d& v : viewpoints) {
        const Vector3d d = v - points[i];
        if (d.squaredNorm() < best) {
          best = d.squaredNorm();
          to_view = d;
        }
      }
    }
    if (normals[i].dot(to_view) < 0.0) normals[i] = -normals[i];
  }
}

void orient_by_propagation(const std::vector<Vector3d>& points, const NeighbourLists& neighbours,
                           std::vector<Vector3d>& normals) {
  propagate_signs(points, neighbours, std::vector<char>(points.size(), 0), normals);
}

}  // namespace frogger
