#include "collision/shape_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace frogger {
namespace {

int divisions(double length, double spacing, int max_divisions) {
  const int n = static_cast<int>(std::ceil(length / spacing));
  return std::clamp(n, 1, max_divisions);
}

void sample_box(const Eigen::Vector3d& size, double spacing, int max_divisions,
                std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector3i n(divisions(size.x(), spacing, max_divisions),
                          divisions(size.y(), spacing, max_divisions),
                          divisions(size.z(), spacing, max_divisions));
  for (int i = 0; i <= n.x(); ++i) {
    for (int j = 0; j <= n.y(); ++j) {
      for (int k = 0; k <= n.z(); ++k) {
        const bool on_surface = i == 0 || i == n.x() || j == 0 || j == n.y() || k == 0 || k == n.z();
        if (!on_surface) continue;
        const Eigen::Vector3d u(static_cast<double>(i) / n.x(), static_cast<double>(j) / n.y(),
                                static_cast<double>(k) / n.z());
        out.push_back((u.array() - 0.5).matrix().cwiseProduct(size));
      }
    }
  }
}

// Rings of radius `radius` at heights z, `around` points each.
void add_ring(double radius, double z, int around, std::vector<Eigen::Vector3d>& out) {
  for (int a = 0; a < around; ++a) {
    const double angle = 2.0 * std::numbers::pi * a / around;
    out.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
  }
}

int points_around(double radius, double spacing, int max_divisions) {
  // At least 8 points, so a ring's sagitta stays below 8 % of the radius.
  return std::max(8, divisions(2.0 * std::numbers::pi * radius, spacing, 4 * max_divisions));
}

void sample_cylinder(double radius, double length, double spacing, int max_divisions,
                     std::vector<Eigen::Vector3d>& out) {
  const int around = points_around(radius, spacing, max_divisions);
  const int along = divisions(length, spacing, max_divisions);
  for (int k = 0; k <= along; ++k) {
    add_ring(radius, -0.5 * length + length * k / along, around, out);
  }
  const int radial = divisions(radius, spacing, max_divisions);
  for (const double z : {-0.5 * length, 0.5 * length}) {
    out.emplace_back(0.0, 0.0, z);
    for (int r = 1; r < radial; ++r) add_ring(radius * r / radial, z, around, out);
  }
}

// Hemisphere (sign = +1: z ≥ 0) or full sphere cap rings centred at (0, 0, z0).
void sample_hemisphere(double radius, double z0, double sign, double spacing, int max_divisions,
                       std::vector<Eigen::Vector3d>& out) {
  const int around = points_around(radius, spacing, max_divisions);
  const int latitudes = std::max(2, divisions(0.5 * std::numbers::pi * radius, spacing, max_divisions));
  for (int l = 1; l <= latitudes; ++l) {  // l = 0 is the equator, emitted by the caller
    const double polar = 0.5 * std::numbers::pi * l / latitudes;
    const double z = z0 + sign * radius * std::sin(polar);
    if (l == latitudes) {
      out.emplace_back(0.0, 0.0, z);
    } else {
      add_ring(radius * std::cos(polar), z, around, out);
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> sample_shape_surface(const CollisionShape& shape, double spacing,
                                                  int max_divisions) {
  std::vector<Eigen::Vector3d> out;
  spacing = std::max(spacing, 1e-4);
  max_divisions = std::max(max_divisions, 1);
  switch (shape.type) {
    case ShapeType::kBox:
      sample_box(shape.box_size, spacing, max_divisions, out);
      break;
    case ShapeType::kCylinder:
      sample_cylinder(shape.radius, shape.length, spacing, max_divisions, out);
      break;
    case ShapeType::kCapsule: {
      const int around = points_around(shape.radius, spacing, max_divisions);
      const int along = divisions(shape.length, spacing, max_divisions);
      for (int k = 0; k <= along; ++k) {
        add_ring(shape.radius, -0.5 * shape.length + shape.length * k / along, around, out);
      }
      sample_hemisphere(shape.radius, 0.5 * shape.length, 1.0, spacing, max_divisions, out);
      sample_hemisphere(shape.radius, -0.5 * shape.length, -1.0, spacing, max_divisions, out);
      break;
    }
    case ShapeType::kSphere: {
      add_ring(shape.radius, 0.0, points_around(shape.radius, spacing, max_divisions), out);
      sample_hemisphere(shape.radius, 0.0, 1.0, spacing, max_divisions, out);
      sample_hemisphere(shape.radius, 0.0, -1.0, spacing, max_divisions, out);
      break;
    }
    case ShapeType::kConvexMesh: {
      if (shape.hull_vertices) out = *shape.hull_vertices;
      if (shape.hull_vertices && shape.hull_triangles) {
        for (const Eigen::Vector3i& t : *shape.hull_triangles) {
          const auto& v = *shape.hull_vertices;
          out.push_back((v[static_cast<size_t>(t[0])] + v[static_cast<size_t>(t[1])] +
                         v[static_cast<size_t>(t[2])]) / 3.0);
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace frogger
