#include "object/closest_point_triangle.hpp"

namespace frogger {

using Eigen::Vector3d;

TriangleClosestPoint closest_point_on_triangle(const Vector3d& q, const Vector3d& a,
                                               const Vector3d& b, const Vector3d& c) {
  // Classify q against the Voronoi regions of the vertices, edges and face in turn.
  const Vector3d ab = b - a;
  const Vector3d ac = c - a;
  const Vector3d aq = q - a;
  const double d1 = ab.dot(aq);
  const double d2 = ac.dot(aq);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Vector3d(1, 0, 0), TriangleFeature::kVertex0};

  const Vector3d bq = q - b;
  const double d3 = ab.dot(bq);
  const double d4 = ac.dot(bq);
  if (d3 >= 0.0 && d4 <= d3) return {b, Vector3d(0, 1, 0), TriangleFeature::kVertex1};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return {a + t * ab, Vector3d(1 - t, t, 0), TriangleFeature::kEdge0};
  }

  const Vector3d cq = q - c;
  const double d5 = ab.dot(cq);
  const double d6 = ac.dot(cq);
  if (d6 >= 0.0 && d5 <= d6) return {c, Vector3d(0, 0, 1), TriangleFeature::kVertex2};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return {a + t * ac, Vector3d(1 - t, 0, t), TriangleFeature::kEdge2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + t * (c - b), Vector3d(0, 1 - t, t), TriangleFeature::kEdge1};
  }

  const double inverse = 1.0 / (va + vb + vc);
  const double v = vb * inverse;
  const double w = vc * inverse;
  return {a + v * ab + w * ac, Vector3d(1 - v - w, v, w), TriangleFeature::kFace};
}

}  // namespace frogger
