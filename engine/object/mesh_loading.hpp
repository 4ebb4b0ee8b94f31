#pragma once
// The one mesh loader of the process: every mesh that enters it (objects, convex pieces, robot
// link meshes, CLI files) goes through read_mesh_bytes. Hardened for bytes from a hostile client:
//   * a format allowlist (supported_mesh_formats: obj, stl, ply, off, gltf, glb), and assimp is
//     left with only the importers of the named format, so content sniffing cannot reach others;
//   * an in-memory file system (SealedIOSystem) that refuses every other file: glTF buffers and
//     images (absolute, file://, ../), OBJ mtllib, ... — a file path from the CLI is read into
//     memory first and goes through the same sealed import;
//   * byte, vertex and triangle caps, checked on the header's declared counts before assimp
//     allocates (mesh_size_precheck) and again on the scene;
//   * assimp's ValidateDataStructure, then our own index, NaN and coordinate-range checks.
// Every refusal is an InputError naming the input and the reason.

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
  /// Vertices read (before merging duplicates), same purpose.
  std::size_t max_vertices = 6'000'000;
  /// Larger files are refused before parsing.
  std::size_t max_bytes = std::size_t{256} << 20;
  /// Uniform density for the mass properties [kg/m^3] (the paper uses 150).
  double density = 150.0;
};

/// Throws InputError naming the bad field.
void validate(const MeshLoadOptions& options);

/// Lower-case extension without the dot ("OBJ", ".obj" and "mesh.obj" all give "obj").
std::string normalize_format_hint(std::string_view hint);

/// The allowed formats (normalized extensions): obj, stl, ply, off, gltf, glb.
const std::vector<std::string>& supported_mesh_formats();

/// True when the format (as given by normalize_format_hint) is allowed and assimp reads it.
bool is_mesh_format_supported(std::string_view format);

/// Largest |coordinate| of a loaded vertex after scaling (m): a mesh beyond it has the wrong
/// scale, and the geometry code's squared distances stay far from overflow.
inline constexpr double kMaxMeshCoordinate = 1e4;

/// Reads every mesh of the scene in `bytes`, merged with their node transforms and scaled, into
/// a raw triangle soup (not yet cleaned). `format_hint` is its extension (e.g. "stl", "glb").
/// `what` names the input in messages (default: "mesh bytes (format '...')"). Throws InputError
/// for empty or oversized bytes, a format outside the allowlist, an external reference, an
/// unreadable file, bad indices, non-finite or out-of-range vertices, a file without triangles
/// or beyond the caps.
TriangleMesh read_mesh_bytes(std::string_view bytes, std::string_view format_hint,
                             const MeshLoadOptions& options, std::string_view what = {});

/// Same for a file on disk: its bytes are read into memory and go through read_mesh_bytes (the
/// file's own references, such as an OBJ's mtllib, are not followed either). Throws InputError
/// for a missing, empty or unreadable file too.
TriangleMesh read_mesh_file(const std::filesystem::path& path, const MeshLoadOptions& options);

/// Wavefront OBJ text of the mesh (vertices with 9 significant digits, 1-based faces), headed
/// by `comment` lines.
std::string to_obj_text(const TriangleMesh& mesh, std::string_view comment);

}  // namespace frogger
