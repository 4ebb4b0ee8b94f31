#pragma once
// The object's collision geometry in the simulator. MuJoCo collides meshes as their convex
// hulls, so a non-convex object needs a convex decomposition to behave right:
//   primitive object                  → the native MuJoCo primitive (exact);
//   mesh with supplied convex pieces  → one convex mesh geom per piece (e.g. the V-HACD /
//                                       CoACD pieces in ../shared/ycb/<name>/collisions/);
//   other meshes                      → the convex hull of the whole mesh, with a warning when
//                                       the mesh is noticeably non-convex.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "object/convex_piece_files.hpp"
#include "object/object_model.hpp"

namespace frogger {

enum class ObjectCollisionKind { kPrimitive, kConvexPieces, kConvexHull };

/// "primitive", "convex_pieces" or "convex_hull".
const char* to_string(ObjectCollisionKind kind);

struct ObjectCollisionGeometry {
  ObjectCollisionKind kind = ObjectCollisionKind::kConvexHull;
  /// Convex pieces / the hull: vertices in the object frame O (m). Empty for primitives.
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  /// Volume of the hull of everything over the mesh volume − 1 (0 for convex shapes); hull only.
  double hull_excess_volume = 0.0;
  /// e.g. "physics approximate for non-convex shape (convex hull 38% larger than the mesh)".
  std::vector<std::string> warnings;
};

/// Reads every mesh file (convex_piece_files(), the collisions/ convention; the directory of a
/// mesh file: find_convex_pieces_directory()) in `directory` (sorted by name; lengths × `scale`) as one piece.
/// InputError naming the file for an unreadable one, or when there is no mesh at all.
std::vector<std::vector<Eigen::Vector3d>> load_convex_pieces(const std::filesystem::path& directory,
                                                             double scale);

/// The geometry of `object`: the primitive, else `pieces` when given, else the hull (warned
/// about when its volume exceeds the mesh's by more than `convex_tolerance`, default 5 %).
ObjectCollisionGeometry object_collision_geometry(const ObjectModel& object,
                                                  std::vector<std::vector<Eigen::Vector3d>> pieces = {},
                                                  double convex_tolerance = 0.05);

}  // namespace frogger
