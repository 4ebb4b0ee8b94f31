#pragma once
// The last step of a point-cloud reconstruction: each vertex of the level-set mesh moves along
// the normal of the local plane of the samples around its nearest (denoised) sample
// (fit_robust_plane over that sample's `neighbours` nearest, so near a crease the plane of the
// face the sample is on wins) onto the weighted least-squares quadratic height field of those
// samples over that plane (onto the plane itself when fewer than 10 samples or a degenerate
// fit). Each sample's patch is fitted once and shared by the vertices nearest to it (about
// three per sample): a third of the fits and k-nearest queries of fitting at every vertex. The level
// set of the winding number on a grid is off the samples by a fraction of a cell (linear
// interpolation of a field that is not linear, the softening of each sample) and rounds
// creases by about a cell; the projection puts the surface where the samples are. Vertices
// with no sample within `max_gap` (the unseen side, closed by the reconstruction) stay.

#include <Eigen/Core>
#include <vector>

#include "object/point_kd_tree.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

struct SurfaceProjectionOptions {
  int neighbours = 16;     ///< samples per plane fit, >= 3
  double bandwidth = 0.0;  ///< of the reweighting [m]; 0: plain least squares
  double max_move = 0.0;   ///< a vertex moves at most this far [m] (the move is clamped)
  double max_gap = 0.0;    ///< vertices farther than this from every sample stay [m]
};

/// Moves the vertices of `mesh` (in place); `tree` is built over `samples`. Returns how many
/// vertices moved.
std::size_t project_vertices_onto_samples(TriangleMesh& mesh, const PointKdTree& tree,
                                          const std::vector<Eigen::Vector3d>& samples,
                                          const SurfaceProjectionOptions& options);

}  // namespace frogger
