#include "collision/gjk_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "object/closest_point_triangle.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// Cores closer than this are treated as overlapping: the normal is no longer well defined.
constexpr double kCoreContact = 1e-10;
constexpr int kMaxIterations = 64;

// A simplex of the Minkowski difference A − B: vertex w_i = a_i − b_i, with a_i and b_i kept
// for the witness points.
struct Simplex {
  std::array<Vector3d, 4> w, a, b;
  std::array<double, 4> lambda{};  // barycentric weights of the closest point
  int size = 0;

  void keep(std::initializer_list<int> indices, std::initializer_list<double> weights) {
    std::array<Vector3d, 4> w2, a2, b2;
    int n = 0;
    auto weight = weights.begin();
    for (int i : indices) {
      w2[n] = w[i];
      a2[n] = a[i];
      b2[n] = b[i];
      lambda[n] = *weight++;
      ++n;
    }
    w = w2;
    a = a2;
    b = b2;
    size = n;
  }
};

Vector3d closest_on_segment(Simplex& s, int i, int j, bool reduce) {
  const Vector3d d = s.w[j] - s.w[i];
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? -s.w[i].dot(d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vector3d point = s.w[i] + t * d;
  if (reduce) {
    if (t <= 0.0) {
      s.keep({i}, {1.0});
    } else if (t >= 1.0) {
      s.keep({j}, {1.0});
    } else {
      s.keep({i, j}, {1.0 - t, t});
    }
  }
  return point;
}

// Closest point of triangle (i, j, k) to the origin; reduces the simplex to the feature.
Vector3d closest_on_triangle(Simplex& s, int i, int j, int k) {
  const Vector3d& A = s.w[i];
  const Vector3d& B = s.w[j];
  const Vector3d& C = s.w[k];
  const double scale = std::max({(B - A).squaredNorm(), (C - A).squaredNorm(), (C - B).squaredNorm()});
  if ((B - A).cross(C - A).squaredNorm() <= 1e-24 * scale * scale) {
    // Degenerate (collinear): the best of the three edges.
    Simplex best = s;
    Vector3d best_point = closest_on_segment(best, i, j, true);
    for (const auto& [p, q] : {std::pair{j, k}, std::pair{i, k}}) {
      Simplex candidate = s;
      const Vector3d point = closest_on_segment(candidate, p, q, true);
      if (point.squaredNorm() < best_point.squaredNorm()) {
        best = candidate;
        best_point = point;
      }
    }
    s = best;
    return best_point;
  }
  const TriangleClosestPoint c = closest_point_on_triangle(Vector3d::Zero(), A, B, C);
  switch (c.feature) {
    case TriangleFeature::kVertex0: s.keep({i}, {1.0}); break;
    case TriangleFeature::kVertex1: s.keep({j}, {1.0}); break;
    case TriangleFeature::kVertex2: s.keep({k}, {1.0}); break;
    case TriangleFeature::kEdge0: s.keep({i, j}, {c.barycentric[0], c.barycentric[1]}); break;
    case TriangleFeature::kEdge1: s.keep({j, k}, {c.barycentric[1], c.barycentric[2]}); break;
    case TriangleFeature::kEdge2: s.keep({i, k}, {c.barycentric[0], c.barycentric[2]}); break;
    case TriangleFeature::kFace: s.keep({i, j, k}, {c.barycentric[0], c.barycentric[1], c.barycentric[2]}); break;
  }
  return c.point;
}

// Closest point of the tetrahedron to the origin, or false when the origin is inside it.
bool closest_on_tetrahedron(Simplex& s, Vector3d& v) {
  constexpr std::array<std::array<int, 4>, 4> faces{{{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}}};
  bool outside_any = false;
  double best = std::numeric_limits<double>::infinity();
  Simplex best_simplex = s;
  for (const auto& f : faces) {
    const Vector3d n = (s.w[f[1]] - s.w[f[0]]).cross(s.w[f[2]] - s.w[f[0]]);
    const double side_origin = -n.dot(s.w[f[0]]);
    const double side_opposite = n.dot(s.w[f[3]] - s.w[f[0]]);
    // Origin strictly on the other side of this face than the fourth vertex (or a flat
    // tetrahedron): the closest point lies on this face.
    if (side_origin * side_opposite < 0.0 || side_opposite == 0.0) {
      outside_any = true;
      Simplex candidate = s;
      const Vector3d point = closest_on_triangle(candidate, f[0], f[1], f[2]);
      if (point.squaredNorm() < best) {
        best = point.squaredNorm();
        best_simplex = candidate;
        v = point;
      }
    }
  }
  if (!outside_any) return false;
  s = best_simplex;
  return true;
}

struct PosedSupport {
  const ConvexSupport& shape;
  const Eigen::Isometry3d& X_WG;
  Vector3d operator()(const Vector3d& d_W) const {
    return X_WG * shape.support(X_WG.linear().transpose() * d_W);
  }
};

}  // namespace

GjkDistance gjk_distance(const ConvexSupport& A, const Eigen::Isometry3d& X_WA, const ConvexSupport& B,
                         const Eigen::Isometry3d& X_WB, double tolerance) {
  const PosedSupport support_A{A, X_WA};
  const PosedSupport support_B{B, X_WB};
  GjkDistance result;

  Simplex s;
  Vector3d v = X_WA * A.interior_point - X_WB * B.interior_point;
  if (v.squaredNorm() == 0.0) v = Vector3d::UnitX();
  // Start from the support point along −v: a vertex of A − B.
  s.a[0] = support_A(-v);
  s.b[0] = support_B(v);
  s.w[0] = s.a[0] - s.b[0];
  s.lambda[0] = 1.0;
  s.size = 1;
  v = s.w[0];

  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    result.iterations = iteration;
    const double v_norm2 = v.squaredNorm();
    if (v_norm2 <= kCoreContact * kCoreContact) return result;  // cores touch or overlap
    const Vector3d a = support_A(-v);
    const Vector3d b = support_B(v);
    const Vector3d w = a - b;
    // ‖v‖ is an upper bound of the core distance, v·w/‖v‖ a lower bound.
    const double v_norm = std::sqrt(v_norm2);
    if (v_norm - v.dot(w) / v_norm <= tolerance) break;
    bool repeated = false;
    for (int i = 0; i < s.size; ++i) repeated = repeated || (s.w[i] - w).squaredNorm() <= 1e-30;
    if (repeated) break;

    const Simplex previous = s;
    s.w[s.size] = w;
    s.a[s.size] = a;
    s.b[s.size] = b;
    ++s.size;
    Vector3d next;
    switch (s.size) {
      case 2: next = closest_on_segment(s, 0, 1, true); break;
      case 3: next = closest_on_triangle(s, 0, 1, 2); break;
      default:
        if (!closest_on_tetrahedron(s, next)) return result;  // the origin is inside A − B
        break;
    }
    if (next.squaredNorm() >= v_norm2) {  // no progress (round-off): keep the last simplex
      s = previous;
      break;
    }
    v = next;
  }

  Vector3d p_A = Vector3d::Zero();
  Vector3d p_B = Vector3d::Zero();
  for (int i = 0; i < s.size; ++i) {
    p_A += s.lambda[i] * s.a[i];
    p_B += s.lambda[i] * s.b[i];
  }
  const Vector3d diff = p_A - p_B;
  const double core_distance = diff.norm();
  if (core_distance <= kCoreContact) return result;
  result.separated_cores = true;
  result.normal_W = diff / core_distance;
  result.distance = core_distance - A.margin - B.margin;
  result.p_WA = p_A - A.margin * result.normal_W;
  result.p_WB = p_B + B.margin * result.normal_W;
  return result;
}

}  // namespace frogger
