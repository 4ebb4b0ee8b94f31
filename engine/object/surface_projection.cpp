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

namespace {

// The fitted surface near one sample: a frame (origin, unit normal, tangents), the quadratic
// height field's coefficients in it (or none: the plane), and the scale of its coordinates.
struct Patch {
  enum State : char { kUnfitted = 0, kFailed = 1, kFitted = 2 };
  State state = kUnfitted;
  bool quadratic = false;
  Vector3d mean = Vector3d::Zero();
  Vector3d normal = Vector3d::UnitZ();
  Vector3d t1 = Vector3d::UnitX();
  Vector3d t2 = Vector3d::UnitY();
  double inverse_scale = 1.0;
  Vector6d coefficients = Vector6d::Zero();
  double trust = 0.0;  ///< the patch's radius: heights beyond half of it are not trusted

  double height(const Vector3d& v) const {
    if (!quadratic) return 0.0;
    const Vector3d dv = v - mean;
    return quadratic_basis(t1.dot(dv) * inverse_scale, t2.dot(dv) * inverse_scale).dot(coefficients);
  }
};

Patch fit_patch(const Vector3d& centre, const PointKdTree& tree, const std::vector<Vector3d>& samples,
                const SurfaceProjectionOptions& options, std::vector<PointKdTree::Neighbour>& found,
                std::vector<Vector3d>& local) {
  Patch patch;
  patch.state = Patch::kFailed;
  const int k = static_cast<int>(found.size());
  const int count = tree.k_nearest(centre, k, -1, found);
  if (count < 3) return patch;
  local.clear();
  for (int m = 0; m < count; ++m) local.push_back(samples[static_cast<std::size_t>(found[m].index)]);
  if (!fit_robust_plane(local, options.bandwidth, patch.mean, patch.normal)) return patch;
  patch.state = Patch::kFitted;
  patch.t1 = patch.normal.unitOrthogonal();
  patch.t2 = patch.normal.cross(patch.t1);
  if (count < 10) return patch;
  // The weighted least-squares quadratic height field over the plane (no r^2 / 4R sagitta on
  // curved surfaces).
  const double inverse_h2 = options.bandwidth > 0.0 ? 1.0 / (options.bandwidth * options.bandwidth) : 0.0;
  double scale = 0.0;
  for (const Vector3d& p : local) scale = std::max(scale, (p - patch.mean).squaredNorm());
  patch.inverse_scale = scale > 0.0 ? 1.0 / std::sqrt(scale) : 1.0;  // conditioning
  Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
  Vector6d right = Vector6d::Zero();
  for (const Vector3d& p : local) {
    const Vector3d d = p - patch.mean;
    const double z = patch.normal.dot(d);
    const double w = inverse_h2 > 0.0 ? std::exp(-z * z * inverse_h2) : 1.0;
    const Vector6d b = quadratic_basis(patch.t1.dot(d) * patch.inverse_scale, patch.t2.dot(d) * patch.inverse_scale);
    normal_matrix += w * b * b.transpose();
    right += w * z * b;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal_matrix);
  const Vector6d coefficients = solver.solve(right);
  // Rank-deficient fits (samples on a line) fall back to the plane.
  if (solver.info() == Eigen::Success && coefficients.allFinite() &&
      solver.vectorD().cwiseAbs().minCoeff() > 1e-9 * solver.vectorD().cwiseAbs().maxCoeff()) {
    patch.quadratic = true;
    patch.coefficients = coefficients;
    patch.trust = std::sqrt(scale);
  }
  return patch;
}

}  // namespace

std::size_t project_vertices_onto_samples(TriangleMesh& mesh, const PointKdTree& tree,
                                          const std::vector<Vector3d>& samples,
                                          const SurfaceProjectionOptions& options) {
  const int k = std::max(3, options.neighbours);
  std::vector<PointKdTree::Neighbour> found(static_cast<std::size_t>(k));
  std::vector<PointKdTree::Neighbour> nearest(1);
  std::vector<Vector3d> local;
  local.reserve(static_cast<std::size_t>(k));
  const double max_gap_squared = options.max_gap * options.max_gap;
  // Patches are fitted once per sample, at the sample, when a vertex first needs it: a
  // level-set mesh has about three vertices per sample, and neighbouring vertices share their
  // nearest sample's neighbourhood.
  std::vector<Patch> patches(samples.size());
  std::size_t moved = 0;
  for (Vector3d& v : mesh.vertices) {
    if (tree.k_nearest(v, 1, -1, nearest) < 1 || nearest[0].squared_distance > max_gap_squared) continue;
    const auto s = static_cast<std::size_t>(nearest[0].index);
    Patch& patch = patches[s];
    if (patch.state == Patch::kUnfitted) patch = fit_patch(samples[s], tree, samples, options, found, local);
    if (patch.state != Patch::kFitted) continue;
    double height = patch.height(v);
    // A wild extrapolation (beyond half the patch's radius) falls back to the plane.
    if (!(std::isfinite(height) && std::abs(height) < 0.5 * patch.trust)) height = 0.0;
    Vector3d move = (height - patch.normal.dot(v - patch.mean)) * patch.normal;
    const double length = move.norm();
    if (length > options.max_move) move *= options.max_move / length;
    v += move;
    ++moved;
  }
  return moved;
}

}  // namespace frogger
