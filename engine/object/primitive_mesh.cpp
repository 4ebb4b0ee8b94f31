#include "object/primitive_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include "common/error.hpp"
#include "object/mesh_cleaning.hpp"

namespace frogger {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr int kMinimumRoundSegments = 24;

void require_resolution(double max_edge_length) {
  require(std::isfinite(max_edge_length) && max_edge_length > 0.0,
          "tessellation: max_edge_length must be positive and finite");
}

int pieces_for(double length, double max_edge_length) {
  return std::max(1, static_cast<int>(std::ceil(length / max_edge_length - 1e-9)));
}

// Facets around the axis of a lathe mesh whose largest radius is `radius`.
int lathe_segments(double radius, double max_edge_length) {
  return std::max(kMinimumRoundSegments, pieces_for(2.0 * std::numbers::pi * radius, max_edge_length));
}

// Point at `radius` on the lathe's j-th meridian of `segments`, height z.
Vector3d lathe_point(double radius, int j, int segments, double z) {
  const double angle = 2.0 * std::numbers::pi * j / segments;
  return {radius * std::cos(angle), radius * std::sin(angle), z};
}

// The eight corners of the box [lower, upper].
std::vector<Vector3d> box_corners(const Vector3d& lower, const Vector3d& upper) {
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? upper.x() : lower.x(), (i & 2) ? upper.y() : lower.y(),
                         (i & 4) ? upper.z() : lower.z());
  }
  return corners;
}

// Outward orientation by the sign of the enclosed volume (the builders only guarantee that all
// faces agree with each other).
void orient_outward(TriangleMesh& mesh) {
  if (signed_volume(mesh) < 0.0) {
    for (Eigen::Vector3i& f : mesh.faces) std::swap(f[1], f[2]);
  }
}

// Profile of a quarter/half circle arc centred at (0, z_centre), polar angle from the -z axis.
void append_arc(std::vector<Vector2d>& profile, double radius, double z_centre, double from,
                double to, int pieces) {
  for (int i = 0; i <= pieces; ++i) {
    const double angle = from + (to - from) * i / pieces;
    profile.emplace_back(radius * std::sin(angle), z_centre - radius * std::cos(angle));
  }
}

TriangleMesh sphere_like(const Vector3d& semi_axes, double max_edge_length) {
  // Unit sphere lathe scaled per axis: the vertices land exactly on the ellipsoid.
  const double largest = semi_axes.maxCoeff();
  const int pieces = std::max(kMinimumRoundSegments / 2,
                              pieces_for(std::numbers::pi * largest, max_edge_length));
  std::vector<Vector2d> profile;
  append_arc(profile, 1.0, 0.0, 0.0, std::numbers::pi, pieces);
  profile.back().x() = 0.0;  // sin(pi) is not exactly zero
  TriangleMesh mesh = make_lathe_mesh(profile, 2.0 * std::numbers::pi / (2 * pieces) * 1.0001);
  for (Vector3d& v : mesh.vertices) v = v.cwiseProduct(semi_axes);
  orient_outward(mesh);
  return mesh;
}

}  // namespace

TriangleMesh make_lathe_mesh(const std::vector<Vector2d>& profile, double max_edge_length) {
  require_resolution(max_edge_length);
  require(profile.size() >= 3 && profile.front().x() == 0.0 && profile.back().x() == 0.0,
          "lathe: the profile must start and end on the axis (radius 0)");
  // Subdivide the profile so no segment exceeds the edge length.
  std::vector<Vector2d> points{profile.front()};
  double largest_radius = 0.0;
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const Vector2d& a = profile[i - 1];
    const Vector2d& b = profile[i];
    const int pieces = pieces_for((b - a).norm(), max_edge_length);
    for (int k = 1; k <= pieces; ++k) points.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
    largest_radius = std::max(largest_radius, b.x());
  }
  const int segments = lathe_segments(largest_radius, max_edge_length);
  TriangleMesh mesh;
  // Ring of vertex indices for each profile point (a single index for points on the axis).
  std::vector<std::vector<int>> rings(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double radius = points[i].x();
    const double z = points[i].y();
    if (radius == 0.0) {
      rings[i].assign(segments, static_cast<int>(mesh.vertices.size()));
      mesh.vertices.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      rings[i].push_back(static_cast<int>(mesh.vertices.size()));
      mesh.vertices.push_back(lathe_point(radius, j, segments, z));
    }
  }
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    for (int j = 0; j < segments; ++j) {
      const int next = (j + 1) % segments;
      const int a = rings[i][j];
      const int b = rings[i][next];
      const int c = rings[i + 1][next];
      const int d = rings[i + 1][j];
      if (a != b) mesh.faces.emplace_back(a, b, c);
      if (c != d) mesh.faces.emplace_back(a, c, d);
    }
  }
  orient_outward(mesh);
  return mesh;
}

TriangleMesh make_voxel_mesh(const Vector3d& lower, const Vector3d& cell_size,
                             const Eigen::Vector3i& cell_counts,
                             const std::function<bool(int, int, int)>& filled) {
  const auto inside = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < cell_counts.x() && j < cell_counts.y() &&
           k < cell_counts.z() && filled(i, j, k);
  };
  TriangleMesh mesh;
  std::map<std::tuple<int, int, int>, int> lattice_index;
  const auto vertex = [&](int i, int j, int k) {
    const auto [it, inserted] =
        lattice_index.try_emplace({i, j, k}, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      mesh.vertices.push_back(lower + cell_size.cwiseProduct(Vector3d(i, j, k)));
    }
    return it->second;
  };
  for (int i = 0; i < cell_counts.x(); ++i) {
    for (int j = 0; j < cell_counts.y(); ++j) {
      for (int k = 0; k < cell_counts.z(); ++k) {
        if (!inside(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            Eigen::Vector3i neighbour(i, j, k);
            neighbour[axis] += side == 0 ? -1 : 1;
            if (inside(neighbour.x(), neighbour.y(), neighbour.z())) continue;
            // The face lies at cell coordinate + side along `axis`; u, v span it so that
            // u x v points along +axis, flipped for the lower side.
            const int u = (axis + 1) % 3;
            const int v = (axis + 2) % 3;
            Eigen::Vector3i corner(i, j, k);
            corner[axis] += side;
            std::array<Eigen::Vector3i, 4> quad{corner, corner, corner, corner};
            quad[1][u] += 1;
            quad[2][u] += 1;
            quad[2][v] += 1;
            quad[3][v] += 1;
            if (side == 0) std::swap(quad[1], quad[3]);
            std::array<int, 4> id{};
            for (int c = 0; c < 4; ++c) id[c] = vertex(quad[c].x(), quad[c].y(), quad[c].z());
            mesh.faces.emplace_back(id[0], id[1], id[2]);
            mesh.faces.emplace_back(id[0], id[2], id[3]);
          }
        }
      }
    }
  }
  orient_outward(mesh);
  return mesh;
}

TriangleMesh tessellate(const Primitive& primitive, double max_edge_length) {
  require_resolution(max_edge_length);
  const double r = primitive.radius;
  const double half = 0.5 * primitive.length;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: return sphere_like(Vector3d::Constant(r), max_edge_length);
    case PrimitiveShape::kEllipsoid: return sphere_like(primitive.semi_axes, max_edge_length);
    case PrimitiveShape::kBox: {
      Eigen::Vector3i counts;
      for (int i = 0; i < 3; ++i) counts[i] = pieces_for(primitive.size[i], max_edge_length);
      const Vector3d cell = primitive.size.cwiseQuotient(counts.cast<double>());
      return make_voxel_mesh(-0.5 * primitive.size, cell, counts,
                             [](int, int, int) { return true; });
    }
    case PrimitiveShape::kCylinder:
      return make_lathe_mesh({{0.0, -half}, {r, -half}, {r, half}, {0.0, half}}, max_edge_length);
    case PrimitiveShape::kCapsule: {
      const int pieces = std::max(kMinimumRoundSegments / 4,
                                  pieces_for(0.5 * std::numbers::pi * r, max_edge_length));
      std::vector<Vector2d> profile;
      append_arc(profile, r, -half, 0.0, 0.5 * std::numbers::pi, pieces);
      // The top arc continues from the equator (polar angle pi/2) to the top pole (pi).
      append_arc(profile, r, half, 0.5 * std::numbers::pi, std::numbers::pi, pieces);
      profile.front().x() = 0.0;
      profile.back().x() = 0.0;
      return make_lathe_mesh(profile, max_edge_length);
    }
  }
  return {};
}

TriangleMesh make_cone_mesh(double radius, double height, double max_edge_length) {
  require(radius > 0.0 && height > 0.0, "cone: radius and height must be positive");
  return make_lathe_mesh({{0.0, -0.5 * height}, {radius, -0.5 * height}, {0.0, 0.5 * height}},
                         max_edge_length);
}

TriangleMesh make_cup_mesh(double outer_radius, double height, double wall_thickness,
                           double bottom_thickness, double max_edge_length) {
  require(outer_radius > wall_thickness && wall_thickness > 0.0 && height > bottom_thickness &&
              bottom_thickness > 0.0,
          "cup: need outer_radius > wall_thickness > 0 and height > bottom_thickness > 0");
  const double inner_radius = outer_radius - wall_thickness;
  return make_lathe_mesh({{0.0, 0.0},
                          {outer_radius, 0.0},
                          {outer_radius, height},
                          {inner_radius, height},
                          {inner_radius, bottom_thickness},
                          {0.0, bottom_thickness}},
                         max_edge_length);
}

TriangleMesh make_l_bracket_mesh(double leg_x, double leg_z, double thickness, double width,
                                 double cell) {
  require(cell > 0.0 && leg_x > thickness && leg_z > thickness && width > 0.0,
          "l-bracket: need legs longer than the thickness and positive width and cell");
  const int nx = pieces_for(leg_x, cell);
  const int nz = pieces_for(leg_z, cell);
  const int nt = pieces_for(thickness, cell);
  const int ny = pieces_for(width, cell);
  const Vector3d size = cell * Vector3d(nx, ny, nz);
  return make_voxel_mesh(-0.5 * size, Vector3d::Constant(cell), {nx, ny, nz},
                         [nt](int i, int, int k) { return k < nt || i < nt; });
}

std::vector<ConvexPiece> make_cup_convex_pieces(double outer_radius, double height, double wall_thickness,
                                                double bottom_thickness, double max_edge_length) {
  // Validates the arguments the same way.
  (void)make_cup_mesh(outer_radius, height, wall_thickness, bottom_thickness, max_edge_length);
  const double inner_radius = outer_radius - wall_thickness;
  // The lathe's facet count comes from its largest radius, the outer one.
  const int segments = lathe_segments(outer_radius, max_edge_length);
  std::vector<ConvexPiece> pieces;
  ConvexPiece bottom;
  for (int j = 0; j < segments; ++j) {
    bottom.push_back(lathe_point(outer_radius, j, segments, 0.0));
    bottom.push_back(lathe_point(outer_radius, j, segments, bottom_thickness));
  }
  pieces.push_back(std::move(bottom));
  for (int j = 0; j < segments; ++j) {
    ConvexPiece wall;
    for (const int meridian : {j, j + 1}) {
      for (const double radius : {inner_radius, outer_radius}) {
        for (const double z : {bottom_thickness, height}) wall.push_back(lathe_point(radius, meridian, segments, z));
      }
    }
    pieces.push_back(std::move(wall));
  }
  return pieces;
}

std::vector<ConvexPiece> make_l_bracket_convex_pieces(double leg_x, double leg_z, double thickness, double width,
                                                      double cell) {
  (void)make_l_bracket_mesh(leg_x, leg_z, thickness, width, cell);
  // The mesh's rounded dimensions, as make_l_bracket_mesh computes them.
  const Vector3d size = cell * Vector3d(pieces_for(leg_x, cell), pieces_for(width, cell), pieces_for(leg_z, cell));
  const double t = cell * pieces_for(thickness, cell);
  const Vector3d lower = -0.5 * size;
  const Vector3d upper = 0.5 * size;
  return {box_corners(lower, Vector3d(upper.x(), upper.y(), lower.z() + t)),
          box_corners(Vector3d(lower.x(), lower.y(), lower.z() + t), Vector3d(lower.x() + t, upper.y(), upper.z()))};
}

}  // namespace frogger
