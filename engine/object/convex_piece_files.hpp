#pragma once
// Where a mesh's convex decomposition lives on disk, by the convention of ../shared/ycb: the
// directory `collisions/` next to the mesh file, one mesh file (.obj, .stl, .ply, .off) per
// piece. Used by the physics check in-process (engine/sim) and by clients that send the pieces
// to a server with the mesh.

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "object/oriented_bounding_box.hpp"

namespace frogger {

/// <dir of mesh_path>/collisions when it holds at least one mesh file, else an empty path.
std::filesystem::path find_convex_pieces_directory(const std::filesystem::path& mesh_path);

/// The mesh files in `directory`, sorted by name. InputError when it is not a directory or
/// holds no mesh file.
std::vector<std::filesystem::path> convex_piece_files(const std::filesystem::path& directory);

/// How far (m) a convex decomposition's bounding box may differ from its mesh's, per face of
/// the box: max(2 mm, 10 % of the mesh box's largest extent). Decompositions bulge a little
/// past the surface; pieces in the wrong units (1000× or 0.001×) or with an offset do not fit.
double convex_pieces_box_slack(const AxisAlignedBox& mesh_box);

/// Refuses a decomposition that does not fit its mesh: throws InputError naming the file when
/// a piece reaches outside the mesh's bounding box grown by convex_pieces_box_slack(), and
/// naming `directory` when the pieces together leave a face of the mesh's box uncovered by
/// more than the slack. The message gives both boxes and suggests wrong units or an offset.
/// `pieces[k]` holds the vertices (in O, scaled like the mesh) read from `files[k]`.
void check_convex_pieces_fit_mesh(const AxisAlignedBox& mesh_box,
                                  const std::vector<std::vector<Eigen::Vector3d>>& pieces,
                                  const std::vector<std::filesystem::path>& files,
                                  const std::filesystem::path& directory);

}  // namespace frogger
