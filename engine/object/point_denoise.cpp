#include "object/point_denoise.hpp"

#include <Eigen/Eigenvalues>

namespace frogger {

using Eigen::Vector3d;

std::vector<Vector3d> project_to_local_planes(const std::vector<Vector3d>& points, const NeighbourLists& neighbours) {
  std::vector<Vector3d> out = points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int found = neighbours.count(i);
    if (found < 3) continue;
    Vector3d mean = points[i];
    for (int m = 0; m < found; ++m) mean += points[neighbours.at(i, m)];
    mean /= found + 1;
    Eigen::Matrix3d covariance = (points[i] - mean) * (points[i] - mean).transpose();
    for (int m = 0; m < found; ++m) {
      const Vector3d d = points[neighbours.at(i, m)] - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    const Vector3d normal = solver.eigenvectors().col(0);
    if (!normal.allFinite() || normal.norm() < 0.5) continue;
    out[i] = points[i] - normal.normalized().dot(points[i] - mean) * normal.normalized();
  }
  return out;
}

}  // namespace frogger
