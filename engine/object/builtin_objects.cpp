#include "object/builtin_objects.hpp"

#include <optional>

#include "common/error.hpp"
#include "object/primitive_mesh.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// Resolution of the generated meshes: a few thousand triangles for hand-sized objects.
constexpr double kMeshEdge = 0.004;

// The primitives the generated meshes tessellate (also served analytically).
std::optional<Primitive> builtin_primitive(std::string_view name) {
  if (name == "sphere") return Primitive::sphere(0.035);
  if (name == "box") return Primitive::box(Vector3d(0.06, 0.05, 0.09));
  if (name == "cylinder") return Primitive::cylinder(0.03, 0.10);
  if (name == "capsule") return Primitive::capsule(0.025, 0.06);
  if (name == "ellipsoid") return Primitive::ellipsoid(Vector3d(0.045, 0.03, 0.025));
  if (name == "thin_rod") return Primitive::cylinder(0.005, 0.12);
  if (name == "slab") return Primitive::box(Vector3d(0.12, 0.09, 0.012));
  return std::nullopt;
}

std::string_view strip_analytic(std::string_view name) {
  constexpr std::string_view prefix = "analytic_";
  if (name.substr(0, prefix.size()) == prefix) name.remove_prefix(prefix.size());
  return name;
}

[[noreturn]] void throw_unknown_object(std::string_view name) {
  std::string valid;
  for (const std::string& n : builtin_object_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown builtin object '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace

const std::vector<BuiltinObjectInfo>& builtin_objects() {
  static const std::vector<BuiltinObjectInfo> objects{
      {"sphere", "sphere, radius 35 mm", "easy", false},
      {"box", "box 60 x 50 x 90 mm", "easy", false},
      {"cylinder", "cylinder, radius 30 mm, length 100 mm (axis z)", "easy", false},
      {"capsule", "capsule, radius 25 mm, segment 60 mm (total 110 mm, axis z)", "easy", false},
      {"ellipsoid", "ellipsoid, semi-axes 45 x 30 x 25 mm", "medium", false},
      {"cone", "cone, base radius 35 mm, height 90 mm (apex +z)", "medium", false},
      {"thin_rod", "thin rod: cylinder radius 5 mm, length 120 mm", "hard", false},
      {"slab", "slab 120 x 90 x 12 mm", "hard", false},
      {"l_bracket", "L-bracket, legs 80 mm (x) and 60 mm (z), 12 mm thick, 32 mm wide (y)",
       "hard", false},
      {"cup", "mug-like cup, outer radius 40 mm, height 100 mm, wall 4 mm, bottom 6 mm, open top",
       "hard", false},
      {"analytic_sphere", "analytic sphere, radius 35 mm", "easy", true},
      {"analytic_box", "analytic box 60 x 50 x 90 mm", "easy", true},
      {"analytic_cylinder", "analytic cylinder, radius 30 mm, length 100 mm", "easy", true},
      {"analytic_capsule", "analytic capsule, radius 25 mm, segment 60 mm", "easy", true},
      {"analytic_ellipsoid", "analytic ellipsoid, semi-axes 45 x 30 x 25 mm", "medium", true},
  };
  return objects;
}

std::vector<std::string> builtin_object_names() {
  std::vector<std::string> names;
  for (const BuiltinObjectInfo& info : builtin_objects()) names.push_back(info.name);
  return names;
}

TriangleMesh builtin_object_mesh(std::string_view name) {
  if (const auto primitive = builtin_primitive(name)) return tessellate(*primitive, kMeshEdge);
  if (name == "cone") return make_cone_mesh(0.035, 0.09, kMeshEdge);
  if (name == "cup") return make_cup_mesh(0.04, 0.10, 0.004, 0.006, kMeshEdge);
  if (name == "l_bracket") return make_l_bracket_mesh(0.08, 0.06, 0.012, 0.032, kMeshEdge);
  std::string valid;
  for (const BuiltinObjectInfo& info : builtin_objects()) {
    if (!info.analytic) valid += (valid.empty() ? "" : ", ") + info.name;
  }
  throw InputError("unknown builtin mesh object '" + std::string(name) + "' (valid: " + valid + ")");
}

std::vector<ConvexPiece> builtin_object_convex_pieces(std::string_view name) {
  if (name == "cup") return make_cup_convex_pieces(0.04, 0.10, 0.004, 0.006, kMeshEdge);
  if (name == "l_bracket") return make_l_bracket_convex_pieces(0.08, 0.06, 0.012, 0.032, kMeshEdge);
  for (const BuiltinObjectInfo& info : builtin_objects()) {
    if (info.name == name) return {};
  }
  throw_unknown_object(name);
}

std::shared_ptr<const ObjectModel> load_builtin_object(std::string_view name, double density) {
  for (const BuiltinObjectInfo& info : builtin_objects()) {
    if (info.name != name) continue;
    if (info.analytic) return ObjectModel::from_primitive(*builtin_primitive(strip_analytic(name)), density);
    MeshLoadOptions options;
    options.density = density;
    return ObjectModel::from_mesh(builtin_object_mesh(name), "builtin object '" + info.name + "'",
                                  options);
  }
  throw_unknown_object(name);
}

}  // namespace frogger
