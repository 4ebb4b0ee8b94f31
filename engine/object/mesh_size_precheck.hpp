#pragma once
// Cheap checks of mesh bytes before assimp parses them: what the file's header (or a linear
// scan) says about its size, against the caps and against what the bytes could possibly hold.
// Importers allocate from declared counts (an OFF or PLY header claiming 4e9 faces, a binary
// STL claiming more triangles than it has bytes), so these claims are refused first. glTF text
// (and GLB's JSON chunk) is also checked for nesting depth (assimp's JSON parser recurses) and
// for references to other files, which are refused here with the same message whether or not
// the file exists.

#include <cstddef>
#include <string>
#include <string_view>

namespace frogger {

struct MeshSizeLimits {
  std::size_t max_vertices = 0;
  std::size_t max_triangles = 0;
};

/// `format`: one of the loader's allowed formats (normalized, e.g. "ply"); `source` names the
/// input in messages. Throws InputError when a declared count exceeds the limits or the bytes,
/// when glTF JSON nests deeper than 64 levels, or when glTF refers to another file (a buffer or
/// image uri that is not a data: URI).
void precheck_mesh_size(std::string_view bytes, const std::string& format,
                        const std::string& source, const MeshSizeLimits& limits);

}  // namespace frogger
