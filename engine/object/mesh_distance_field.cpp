#include "object/mesh_distance_field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include "common/error.hpp"

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Relative to the bounding-box diagonal: below it (p - c) is rounding noise, so the gradient
// falls back to the closest feature's pseudonormal.
constexpr double kRelativeSurfaceBand = 1e-9;

// kPaper: the step is this many mean edge lengths (the paper's choice).
constexpr double kPaperStepInEdgeLengths = 10.0;

// Uniform double in [0, 1) from the top 53 bits: portable, unlike std distributions.
double uniform_unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Vector3d random_unit_vector(std::mt19937_64& rng) {
  const double z = 2.0 * uniform_unit(rng) - 1.0;
  const double azimuth = 2.0 * std::numbers::pi * uniform_unit(rng);
  const double planar = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {planar * std::cos(azimuth), planar * std::sin(azimuth), z};
}

double angle_between(const Vector3d& u, const Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Below this many triangles the hierarchical winding number is a few cluster evaluations per
// query, cheaper than building the grid (0.4-0.7 s on a YCB raw scan) ever pays back.
constexpr std::size_t kMinTrianglesForSignGrid = 1000;

}  // namespace

MeshDistanceField::MeshDistanceField(TriangleMesh mesh, bool watertight, SignGridUse sign_grid)
    : mesh_(std::move(mesh)), watertight_(watertight), bvh_(mesh_), winding_(bvh_) {
  const bool build_grid = sign_grid == SignGridUse::kAlways ||
                          (sign_grid == SignGridUse::kLargeMeshes && mesh_.faces.size() >= kMinTrianglesForSignGrid);
  if (!watertight_ && build_grid) sign_grid_ = std::make_unique<const SignGrid>(bvh_, winding_);
  const std::size_t face_count = mesh_.faces.size();
  face_normals_.resize(face_count);
  vertex_normals_.assign(mesh_.vertices.size(), Vector3d::Zero());
  double total_edge_length = 0.0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const Eigen::Vector3i& face = mesh_.faces[f];
    const Vector3d& a = mesh_.vertices[face[0]];
    const Vector3d& b = mesh_.vertices[face[1]];
    const Vector3d& c = mesh_.vertices[face[2]];
    face_normals_[f] = (b - a).cross(c - a).normalized();
    const std::array<Vector3d, 3> corners{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Vector3d& here = corners[k];
      const Vector3d& next = corners[(k + 1) % 3];
      const Vector3d& previous = corners[(k + 2) % 3];
      vertex_normals_[face[k]] += angle_between(next - here, previous - here) * face_normals_[f];
      total_edge_length += (next - here).norm();
    }
  }
  mean_edge_length_ = face_count > 0 ? total_edge_length / (3.0 * static_cast<double>(face_count)) : 0.0;
  for (Vector3d& n : vertex_normals_) {
    const double norm = n.norm();
    n = norm > 0.0 ? Vector3d(n / norm) : Vector3d::UnitZ();
  }

  // Edge pseudonormal: sum of the normals of all triangles sharing the edge.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edge_uses;  // (edge key, face * 3 + k)
  edge_uses.reserve(3 * face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::uint32_t>(mesh_.faces[f][k]);
      const auto j = static_cast<std::uint32_t>(mesh_.faces[f][(k + 1) % 3]);
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j);
      edge_uses.emplace_back(key, static_cast<std::uint32_t>(3 * f + static_cast<std::size_t>(k)));
    }
  }
  std::sort(edge_uses.begin(), edge_uses.end());
  edge_normals_.resize(face_count);
  for (std::size_t i = 0; i < edge_uses.size();) {
    std::size_t j = i;
    Vector3d sum = Vector3d::Zero();
    while (j < edge_uses.size() && edge_uses[j].first == edge_uses[i].first) {
      sum += face_normals_[edge_uses[j].second / 3];
      ++j;
    }
    const double norm = sum.norm();
    for (std::size_t u = i; u < j; ++u) {
      const std::uint32_t use = edge_uses[u].second;
      edge_normals_[use / 3][use % 3] = norm > 0.0 ? Vector3d(sum / norm) : face_normals_[use / 3];
    }
    i = j;
  }

  Vector3d lower = Vector3d::Zero();
  Vector3d upper = Vector3d::Zero();
  if (!mesh_.vertices.empty()) {
    lower = upper = mesh_.vertices.front();
    for (const Vector3d& v : mesh_.vertices) {
      lower = lower.cwiseMin(v);
      upper = upper.cwiseMax(v);
    }
  }
  surface_band_ = kRelativeSurfaceBand * (upper - lower).norm();
}

MeshDistanceField::Closest MeshDistanceField::find_closest(const Vector3d& p) const {
  Closest closest;
  closest.hit = bvh_.closest_point(p);
  closest.distance = std::sqrt(closest.hit.squared_distance);
  const std::int32_t f = closest.hit.triangle;
  switch (closest.hit.closest.feature) {
    case TriangleFeature::kFace: closest.feature_normal = face_normals_[f]; break;
    case TriangleFeature::kEdge0: closest.feature_normal = edge_normals_[f][0]; break;
    case TriangleFeature::kEdge1: closest.feature_normal = edge_normals_[f][1]; break;
    case TriangleFeature::kEdge2: closest.feature_normal = edge_normals_[f][2]; break;
    case TriangleFeature::kVertex0: closest.feature_normal = vertex_normals_[mesh_.faces[f][0]]; break;
    case TriangleFeature::kVertex1: closest.feature_normal = vertex_normals_[mesh_.faces[f][1]]; break;
    case TriangleFeature::kVertex2: closest.feature_normal = vertex_normals_[mesh_.faces[f][2]]; break;
  }
  if (watertight_) {
    // Angle-weighted pseudonormals give the exact sign for closed meshes (Baerentzen-Aanaes).
    closest.sign = (p - closest.hit.closest.point).dot(closest.feature_normal) < 0.0 ? -1.0 : 1.0;
  } else {
    // Either orientation of a holed surface counts: |w| near 1 is inside. The grid answers
    // where it is sure (far enough from the surface), the winding number elsewhere.
    const int grid_sign = sign_grid_ ? sign_grid_->sign(p) : 0;
    closest.sign = grid_sign != 0 ? static_cast<double>(grid_sign)
                                  : (std::abs(winding_.evaluate(p)) >= 0.5 ? -1.0 : 1.0);
  }
  return closest;
}

Vector3d MeshDistanceField::exact_gradient(const Vector3d& p, const Closest& closest) const {
  if (closest.distance > surface_band_) {
    return closest.sign * (p - closest.hit.closest.point) / closest.distance;
  }
  return closest.feature_normal;
}

double MeshDistanceField::signed_distance(const Vector3d& p_OQ) const {
  const Closest closest = find_closest(p_OQ);
  return closest.sign * closest.distance;
}

void MeshDistanceField::query(const Vector3d& p_OQ, const SdfQueryOptions& options,
                              SdfResult& result) const {
  const Closest closest = find_closest(p_OQ);
  result.distance = closest.sign * closest.distance;
  result.closest_point = closest.hit.closest.point;
  result.gradient = exact_gradient(p_OQ, closest);
  result.smooth_gradient = result.gradient;
  result.triangle = closest.hit.triangle;
  result.hessian.setZero();
  switch (options.hessian) {
    case HessianMethod::kNone: break;
    case HessianMethod::kSmooth: smooth_hessian(closest, result); break;
    case HessianMethod::kPaper:
      require(options.rng != nullptr,
              "SdfQueryOptions: HessianMethod::kPaper needs a seeded rng (options.rng is null)");
      paper_hessian(p_OQ, *options.rng, result);
      break;
  }
}

void MeshDistanceField::smooth_hessian(const Closest& closest, SdfResult& result) const {
  // g(p) = N / |N|, N = sum_i b_i(c(p)) n_i: vertex normals interpolated at the closest point.
  const std::int32_t f = closest.hit.triangle;
  const Eigen::Vector3i& face = mesh_.faces[f];
  const Vector3d& v0 = mesh_.vertices[face[0]];
  const Vector3d& v1 = mesh_.vertices[face[1]];
  const Vector3d& v2 = mesh_.vertices[face[2]];
  const Vector3d& n0 = vertex_normals_[face[0]];
  const Vector3d& n1 = vertex_normals_[face[1]];
  const Vector3d& n2 = vertex_normals_[face[2]];
  const Vector3d& weights = closest.hit.closest.barycentric;
  const Vector3d blended = weights[0] * n0 + weights[1] * n1 + weights[2] * n2;
  const double blended_norm = blended.norm();
  if (!(blended_norm > 1e-12)) return;  // opposite normals cancel: keep the exact gradient
  const Vector3d g = blended / blended_norm;
  result.smooth_gradient = g;

  // Barycentric weights are affine in c within the triangle's plane: d(b1, b2)/dc = G^-1 E^T.
  Eigen::Matrix<double, 3, 2> edges;
  edges.col(0) = v1 - v0;
  edges.col(1) = v2 - v0;
  const Eigen::Matrix2d gram = edges.transpose() * edges;
  // A sliver that survived cleaning (edges of 1e14 and 1e-17 m in one triangle) has a Gram
  // matrix too ill-conditioned to invert: its inverse is inf/NaN. Keep the exact gradient's
  // zero Hessian there, as for cancelling normals (found by tests/fuzz/fuzz_mesh_loader.cpp).
  const double gram_det = gram.determinant();
  if (!(gram_det > 1e-12 * gram.trace() * gram.trace())) return;
  const Eigen::Matrix<double, 2, 3> d_weights_dc = gram.inverse() * edges.transpose();
  const Matrix3d d_blended_dc =
      (n1 - n0) * d_weights_dc.row(0) + (n2 - n0) * d_weights_dc.row(1);

  // How the closest point moves with p depends on the feature it lies on.
  Matrix3d dc_dp = Matrix3d::Zero();
  const TriangleFeature feature = closest.hit.closest.feature;
  if (feature == TriangleFeature::kFace) {
    dc_dp = Matrix3d::Identity() - face_normals_[f] * face_normals_[f].transpose();
  } else if (feature == TriangleFeature::kEdge0 || feature == TriangleFeature::kEdge1 ||
             feature == TriangleFeature::kEdge2) {
    const int k = static_cast<int>(feature) - static_cast<int>(TriangleFeature::kEdge0);
    const Vector3d direction =
        (mesh_.vertices[face[(k + 1) % 3]] - mesh_.vertices[face[k]]).normalized();
    dc_dp = direction * direction.transpose();
  }
  result.hessian = (Matrix3d::Identity() - g * g.transpose()) / blended_norm * d_blended_dc * dc_dp;
}

void MeshDistanceField::paper_hessian(const Vector3d& p, std::mt19937_64& rng,
                                      SdfResult& result) const {
  const double step = kPaperStepInEdgeLengths * mean_edge_length_;
  const Vector3d g0 = result.gradient;
  // Draw until [n v1 v2] is well conditioned (almost always the first draw).
  Vector3d v1 = random_unit_vector(rng);
  Vector3d v2 = random_unit_vector(rng);
  Matrix3d directions;
  for (int attempt = 0; attempt < 32; ++attempt) {
    directions << g0, v1, v2;
    if (std::abs(directions.determinant()) > 0.1) break;
    v1 = random_unit_vector(rng);
    v2 = random_unit_vector(rng);
  }
  directions << g0, v1, v2;
  const Vector3d q1 = p + step * v1;
  const Vector3d q2 = p + step * v2;
  Matrix3d differences;
  differences.col(0).setZero();  // the gradient barely changes along the normal
  differences.col(1) = (exact_gradient(q1, find_closest(q1)) - g0) / step;
  differences.col(2) = (exact_gradient(q2, find_closest(q2)) - g0) / step;
  const Matrix3d estimate = differences * directions.inverse();
  result.hessian = 0.5 * (estimate + estimate.transpose());
}

std::size_t MeshDistanceField::memory_bytes() const {
  return sizeof(*this) + mesh_.vertices.capacity() * sizeof(Vector3d) +
         mesh_.faces.capacity() * sizeof(Eigen::Vector3i) + bvh_.memory_bytes() +
         winding_.memory_bytes() + (sign_grid_ ? sign_grid_->memory_bytes() : 0) + face_normals_.capacity() * sizeof(Vector3d) +
         edge_normals_.capacity() * sizeof(std::array<Vector3d, 3>) +
         vertex_normals_.capacity() * sizeof(Vector3d);
}

}  // namespace frogger
