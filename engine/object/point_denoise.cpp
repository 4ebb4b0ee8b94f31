#include "object/point_denoise.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "object/point_normals.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

constexpr int kReweightings = 3;
constexpr std::size_t kSeedPoints = 8;

// The least-squares plane of `points` weighted by exp(-(d/h)^2), d the distance to the plane
// (mean, normal) given; updates both. False if the weights vanish or the fit is not finite.
bool refit_weighted_plane(std::span<const Vector3d> points, double bandwidth, Vector3d& mean, Vector3d& normal) {
  const double inverse_h2 = 1.0 / (bandwidth * bandwidth);
  double total = 0.0;
  Vector3d weighted_mean = Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Vector3d& p : points) {
    const double d = normal.dot(p - mean);
    const double w = std::exp(-d * d * inverse_h2);
    total += w;
    weighted_mean += w * (p - mean);
    second += w * (p - mean) * (p - mean).transpose();
  }
  if (!(total > 1e-12)) return false;
  const Vector3d shift = weighted_mean / total;
  const Eigen::Matrix3d covariance = second / total - shift * shift.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  const Vector3d fitted = solver.eigenvectors().col(0);
  if (!(fitted.allFinite() && fitted.norm() > 0.5 && shift.allFinite())) return false;
  mean += shift;
  normal = fitted.normalized();
  return true;
}

}  // namespace

bool fit_robust_plane(std::span<const Vector3d> points, double bandwidth, Vector3d& mean, Vector3d& normal) {
  if (points.size() < 3) return false;
  // The reweighting starts from the plane of the nearest few: near a crease they are on the
  // point's own face more often than the whole neighbourhood is.
  const std::span<const Vector3d> seed =
      bandwidth > 0.0 ? points.first(std::min<std::size_t>(points.size(), kSeedPoints)) : points;
  mean.setZero();
  for (const Vector3d& p : seed) mean += p;
  mean /= static_cast<double>(seed.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vector3d& p : seed) covariance += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  normal = solver.eigenvectors().col(0);
  if (!(normal.allFinite() && normal.norm() > 0.5 && mean.allFinite())) return false;
  normal.normalize();
  if (bandwidth > 0.0) {
    for (int pass = 0; pass < kReweightings; ++pass) {
      if (!refit_weighted_plane(points, bandwidth, mean, normal)) break;
    }
  }
  return true;
}

std::vector<Vector3d> project_to_local_planes(const std::vector<Vector3d>& points, const NeighbourLists& neighbours,
                                              double bandwidth) {
  std::vector<Vector3d> out = points;
  std::vector<Vector3d> local;
  Vector3d mean, normal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int found = neighbours.count(i);
    if (found < 3) continue;
    local.assign(1, points[i]);
    for (int m = 0; m < found; ++m) local.push_back(points[static_cast<std::size_t>(neighbours.at(i, m))]);
    if (!fit_robust_plane(local, bandwidth, mean, normal)) continue;
    out[i] = points[i] - normal.dot(points[i] - mean) * normal;
  }
  return out;
}

double estimate_surface_noise(const std::vector<Vector3d>& points, const NeighbourLists& neighbours) {
  std::vector<double> residuals;
  residuals.reserve(points.size());
  Vector3d mean, normal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!fit_local_plane(points, neighbours, i, 3, mean, normal)) continue;
    const int found = neighbours.count(i);
    double sum = normal.dot(points[i] - mean) * normal.dot(points[i] - mean);
    for (int m = 0; m < found; ++m) {
      const double d = normal.dot(points[static_cast<std::size_t>(neighbours.at(i, m))] - mean);
      sum += d * d;
    }
    residuals.push_back(std::sqrt(sum / (found + 1)));
  }
  if (residuals.empty()) return 0.0;
  const auto middle = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
  std::nth_element(residuals.begin(), middle, residuals.end());
  return *middle;
}

}  // namespace frogger
