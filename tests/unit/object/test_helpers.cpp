#include "test_helpers.hpp"

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "object/closest_point_triangle.hpp"
#include "object/winding_number.hpp"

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

double brute_force_distance(const TriangleMesh& mesh, const Vector3d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& f : mesh.faces) {
    const auto c = closest_point_on_triangle(q, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                             mesh.vertices[f[2]]);
    best = std::min(best, (c.point - q).squaredNorm());
  }
  return std::sqrt(best);
}

double brute_force_winding_number(const TriangleMesh& mesh, const Vector3d& q) {
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    total += triangle_solid_angle(q, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]);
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
