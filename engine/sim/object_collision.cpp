#include "sim/object_collision.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/error.hpp"
#include "object/convex_piece_files.hpp"
#include "object/mass_properties.hpp"
#include "object/mesh_loading.hpp"
#include "robot/convex_hull.hpp"

namespace frogger {
namespace {

double hull_volume(const ConvexHull& hull) {
  TriangleMesh mesh{hull.vertices, hull.triangles};
  return std::abs(compute_mass_properties(mesh, 1.0).volume);
}

}  // namespace

const char* to_string(ObjectCollisionKind kind) {
  switch (kind) {
    case ObjectCollisionKind::kPrimitive: return "primitive";
    case ObjectCollisionKind::kConvexPieces: return "convex_pieces";
    case ObjectCollisionKind::kConvexHull: return "convex_hull";
  }
  return "unknown";
}

std::vector<std::vector<Eigen::Vector3d>> load_convex_pieces(const std::filesystem::path& directory,
                                                             double scale) {
  MeshLoadOptions options;
  options.scale = scale;
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  for (const auto& file : convex_piece_files(directory)) {
    TriangleMesh mesh = read_mesh_file(file, options);
    require(mesh.vertices.size() >= 4, "convex pieces: '" + file.string() + "' has fewer than 4 vertices");
    pieces.push_back(std::move(mesh.vertices));
  }
  return pieces;
}

ObjectCollisionGeometry object_collision_geometry(const ObjectModel& object,
                                                  std::vector<std::vector<Eigen::Vector3d>> pieces,
                                                  double convex_tolerance) {
  ObjectCollisionGeometry geometry;
  if (object.primitive() != nullptr) {
    geometry.kind = ObjectCollisionKind::kPrimitive;
    return geometry;
  }
  if (!pieces.empty()) {
    geometry.kind = ObjectCollisionKind::kConvexPieces;
    geometry.pieces = std::move(pieces);
    return geometry;
  }
  geometry.kind = ObjectCollisionKind::kConvexHull;
  const ConvexHull hull = convex_hull_of_points(object.mesh().vertices, object.name());
  const double mesh_volume = std::abs(object.mass_properties().volume);
  geometry.hull_excess_volume = mesh_volume > 0.0 ? hull_volume(hull) / mesh_volume - 1.0 : 0.0;
  if (geometry.hull_excess_volume > convex_tolerance) {
    std::ostringstream message;
    message << "physics approximate for non-convex shape (no convex decomposition supplied; the convex hull is "
            << std::fixed << std::setprecision(0) << 100.0 * geometry.hull_excess_volume
            << "% larger than the mesh)";
    geometry.warnings.push_back(message.str());
  }
  geometry.pieces.push_back(hull.vertices);
  return geometry;
}

}  // namespace frogger
