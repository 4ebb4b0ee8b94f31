#pragma once
// Reading triangle meshes with assimp (OBJ, STL, PLY, OFF, glTF/GLB and every other format the
// installed assimp reads), from a file or from bytes received over the wire.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "object/triangle_mesh.hpp"

namespace frogger {

struct MeshLoadOptions {
  /// Multiplies every coordinate after the node transforms (unit conversion, e.g. 0.001 for a
  /// mesh in millimetres). Must be positive and finite.
  double scale = 1.0;
  /// Larger meshes are refused (InputError), bounding memory and preprocessing time.
  std::size_t max_triangles = 2'000'000;
  /// Uniform density for the mass properties [kg/m^3] (the paper uses 150).
  double density = 150.0;
};

/// Throws InputError naming the bad field.
void validate(const MeshLoadOptions& options);

/// Lower-case extension without the dot ("OBJ", ".obj" and "mesh.obj" all give "obj").
std::string normalize_format_hint(std::string_view hint);

/// True when assimp has a reader for the extension (as given by normalize_format_hint).
bool is_mesh_format_supported(std::string_view format);

/// Reads every mesh of the file's scene, merged with their node transforms and scaled, into a
/// raw triangle soup (not yet cleaned). Throws InputError for a missing, empty or unreadable
/// file, an unknown format, a file without triangles or more than max_triangles triangles.
TriangleMesh read_mesh_file(const std::filesystem::path& path, const MeshLoadOptions& options);

/// Same, from the bytes of a file; `format_hint` is its extension (e.g. "stl", "glb").
TriangleMesh read_mesh_bytes(std::string_view bytes, std::string_view format_hint,
                             const MeshLoadOptions& options);

/// Wavefront OBJ text of the mesh (vertices with 9 significant digits, 1-based faces), headed
/// by `comment` lines.
std::string to_obj_text(const TriangleMesh& mesh, std::string_view comment);

}  // namespace frogger
