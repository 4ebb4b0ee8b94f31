#pragma once
// Our own test objects (assets/objects/*.obj and analytic primitives), available by name to the
// benchmark, the CLI and the server without any file: the meshes are regenerated in memory by
// the same code that wrote the committed OBJ files.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "object/object_model.hpp"
#include "object/primitive_mesh.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

struct BuiltinObjectInfo {
  std::string name;         ///< e.g. "cup"; the OBJ file is assets/objects/<name>.obj
  std::string description;  ///< shape and dimensions
  std::string difficulty;   ///< "easy", "medium" or "hard" (for grasping)
  bool analytic = false;    ///< true: an exact Primitive, no mesh file
};

/// Every builtin object: the generated meshes first, then the analytic primitives
/// ("analytic_sphere", ...) of the same dimensions.
const std::vector<BuiltinObjectInfo>& builtin_objects();

/// Names of builtin_objects(), in the same order.
std::vector<std::string> builtin_object_names();

/// Builds the named object (InputError listing the valid names for an unknown one).
std::shared_ptr<const ObjectModel> load_builtin_object(std::string_view name,
                                                       double density = 150.0);

/// The generated mesh of a non-analytic builtin object (what assets/objects/<name>.obj holds).
TriangleMesh builtin_object_mesh(std::string_view name);

/// The exact convex decomposition of a non-convex builtin mesh (cup, l_bracket), for physics
/// engines that collide meshes as their hulls; empty for convex builtins and analytic ones.
/// InputError for an unknown name.
std::vector<ConvexPiece> builtin_object_convex_pieces(std::string_view name);

}  // namespace frogger
