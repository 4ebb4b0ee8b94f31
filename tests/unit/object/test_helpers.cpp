#include "test_helpers.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>
#include <sstream>


namespace frogger::test {

using Eigen::Vector3d;

Vector3d random_point(std::mt19937_64& rng, const Vector3d& half) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(half);
}

Vector3d random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector3d v(normal(rng), normal(rng), normal(rng));
  return v.normalized();
}

namespace {

// Closest point of segment [a, b] to q: the clamped orthogonal projection.
Vector3d closest_on_segment(const Vector3d& q, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double length_sq = ab.squaredNorm();
  if (length_sq == 0.0) return a;
  const double t = std::clamp((q - a).dot(ab) / length_sq, 0.0, 1.0);
  return a + t * ab;
}

}  // namespace

Vector3d oracle_closest_point_on_triangle(const Vector3d& q, const Vector3d& a, const Vector3d& b,
                                          const Vector3d& c) {
  // Project q onto the triangle's plane and solve for its barycentric coordinates with the
  // 2x2 normal equations; inside (all >= 0) it is the answer, otherwise the nearest point lies
  // on the boundary: the best of the three clamped edge projections. (Written independently of
  // the engine's Voronoi-region walk in closest_point_triangle.cpp.)
  const Vector3d e0 = b - a;
  const Vector3d e1 = c - a;
  Eigen::Matrix2d gram;
  gram << e0.dot(e0), e0.dot(e1), e0.dot(e1), e1.dot(e1);
  const Eigen::Vector2d rhs((q - a).dot(e0), (q - a).dot(e1));
  const double det = gram.determinant();
  if (std::abs(det) > 1e-30 * gram.cwiseAbs().maxCoeff() * gram.cwiseAbs().maxCoeff()) {
    const Eigen::Vector2d st = gram.inverse() * rhs;
    if (st[0] >= 0.0 && st[1] >= 0.0 && st[0] + st[1] <= 1.0) return a + st[0] * e0 + st[1] * e1;
  }
  Vector3d best = closest_on_segment(q, a, b);
  for (const Vector3d& candidate : {closest_on_segment(q, b, c), closest_on_segment(q, c, a)}) {
    if ((candidate - q).squaredNorm() < (best - q).squaredNorm()) best = candidate;
  }
  return best;
}

double oracle_triangle_solid_angle(const Vector3d& q, const Vector3d& a, const Vector3d& b,
                                   const Vector3d& c) {
  // L'Huilier's theorem on the spherical triangle that a, b, c cut from the unit sphere about
  // q: with side arcs (angles between the directions) θa, θb, θc and s their half sum,
  //   tan(E/4) = sqrt(tan(s/2) tan((s−θa)/2) tan((s−θb)/2) tan((s−θc)/2)),
  // E the spherical excess = the solid angle; its sign is that of det[a−q, b−q, c−q]. (The
  // engine uses the Van Oosterom–Strackee formula: a different route to the same value.)
  const Vector3d u = (a - q).normalized(), v = (b - q).normalized(), w = (c - q).normalized();
  const auto arc = [](const Vector3d& x, const Vector3d& y) {
    return std::atan2(x.cross(y).norm(), x.dot(y));
  };
  const double theta_a = arc(v, w), theta_b = arc(u, w), theta_c = arc(u, v);
  const double s = 0.5 * (theta_a + theta_b + theta_c);
  const double product = std::tan(0.5 * s) * std::tan(0.5 * (s - theta_a)) *
                         std::tan(0.5 * (s - theta_b)) * std::tan(0.5 * (s - theta_c));
  const double excess = 4.0 * std::atan(std::sqrt(std::max(0.0, product)));
  const double orientation = (a - q).dot((b - q).cross(c - q));
  return orientation >= 0.0 ? excess : -excess;
}

double brute_force_distance(const TriangleMesh& mesh, const Vector3d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Vector3d c = oracle_closest_point_on_triangle(q, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                        mesh.vertices[f[2]]);
    best = std::min(best, (c - q).squaredNorm());
  }
  return std::sqrt(best);
}

double brute_force_winding_number(const TriangleMesh& mesh, const Vector3d& q) {
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    total += oracle_triangle_solid_angle(q, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                         mesh.vertices[f[2]]);
  }
  return total / (4.0 * 3.14159265358979323846);
}

namespace {
Vector3d face_normal(const TriangleMesh& mesh, const Eigen::Vector3i& f) {
  return (mesh.vertices[f[1]] - mesh.vertices[f[0]])
      .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]])
      .normalized();
}
}  // namespace

std::string to_ascii_stl(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(9);
  out << "solid test\n";
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Vector3d n = face_normal(mesh, f);
    out << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vector3d& v = mesh.vertices[f[k]];
      out << "   vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

std::string to_binary_stl(const TriangleMesh& mesh) {
  std::string bytes(80, ' ');
  const auto append = [&](const void* data, std::size_t size) {
    bytes.append(static_cast<const char*>(data), size);
  };
  const auto count = static_cast<std::uint32_t>(mesh.faces.size());
  append(&count, 4);
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3f n = face_normal(mesh, f).cast<float>();
    append(n.data(), 12);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f v = mesh.vertices[f[k]].cast<float>();
      append(v.data(), 12);
    }
    const std::uint16_t attribute = 0;
    append(&attribute, 2);
  }
  return bytes;
}

std::string to_ascii_ply(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(9);
  out << "ply\nformat ascii 1.0\nelement vertex " << mesh.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << mesh.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vector3d& v : mesh.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Eigen::Vector3i& f : mesh.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return out.str();
}

std::string to_off(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(9);
  out << "OFF\n" << mesh.vertices.size() << ' ' << mesh.faces.size() << " 0\n";
  for (const Vector3d& v : mesh.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Eigen::Vector3i& f : mesh.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return out.str();
}

}  // namespace frogger::test
