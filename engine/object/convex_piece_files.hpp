#pragma once
// Where a mesh's convex decomposition lives on disk, by the convention of ../shared/ycb: the
// directory `collisions/` next to the mesh file, one mesh file (.obj, .stl, .ply, .off) per
// piece. Used by the physics check in-process (engine/sim) and by clients that send the pieces
// to a server with the mesh.

#include <filesystem>
#include <vector>

namespace frogger {

/// <dir of mesh_path>/collisions when it holds at least one mesh file, else an empty path.
std::filesystem::path find_convex_pieces_directory(const std::filesystem::path& mesh_path);

/// The mesh files in `directory`, sorted by name. InputError when it is not a directory or
/// holds no mesh file.
std::vector<std::filesystem::path> convex_piece_files(const std::filesystem::path& directory);

}  // namespace frogger
