#pragma once
// Outward signs for the unsigned (PCA) normals of a point cloud, in two stages:
//  1. Confident signs where a camera saw the point: the point has that camera's view index (a
//     depth image's pixel), or, without view indices, lies on the surface nearest the camera
//     along its ray (point_visibility.hpp: within a bin-and-slope tolerance of the nearest
//     point of its z-buffer bin and the 8 around it); and its normal faces the ray within 60 degrees; the
//     normal is signed toward that camera (votes of every camera that saw it, weighted by the
//     cosine). The cameras are the cloud's viewpoints (a point with a view index only its own
//     camera), or, for a cloud without any, 14 virtual cameras far out around the cloud (the
//     six axis and eight diagonal directions): from outside, a closed object's visible side
//     faces out. A confident sign that most of its confident, nearly parallel neighbours
//     contradict is dropped, and so are confident clusters (connected through agreeing
//     neighbours) smaller than 1 % of the cloud: a few far-side points that passed the test
//     would otherwise sign a whole hidden face.
//  2. The rest by minimum-spanning-tree propagation (Hoppe et al. 1992: edges cost
//     1 - |n_i . n_j|, so signs travel across flat regions first, creases last) grown from all
//     confident points at once; a neighbour-graph part without any confident point is grown
//     from its topmost point and signed toward the viewpoints on balance (an open patch a camera
//     saw from too few samples), or without viewpoints by the vote of its highest 5 % (normals
//     up).
// Signing every point toward its camera (the previous rule) turns the far half of a full
// cloud with one viewpoint inward; propagating from the topmost point alone flips across thin
// rims (a YCB can's lip).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "object/point_neighbours.hpp"

namespace frogger {

struct OrientationSummary {
  std::size_t confident = 0;         ///< points signed by a camera (after the consistency check)
  std::size_t dropped = 0;           ///< confident signs dropped by the consistency checks
  std::size_t propagated = 0;        ///< points signed by propagation from confident ones
  std::size_t unanchored_parts = 0;  ///< neighbour-graph parts without a confident point
  bool virtual_cameras = false;      ///< no viewpoints: the 14 virtual cameras were used
};

/// Flips `normals` (unit, sign arbitrary) outward. `viewpoints` and `view_of_point` as in
/// PointCloud (either may be empty; view_of_point indexes viewpoints). `bin` [m] is the
/// z-buffer bin (about twice the sample spacing) and `noise` [m] the samples' noise, both > 0
/// or noise = 0. Deterministic.
OrientationSummary orient_normals(const std::vector<Eigen::Vector3d>& points, const NeighbourLists& neighbours,
                                  const std::vector<Eigen::Vector3d>& viewpoints,
                                  const std::vector<std::int32_t>& view_of_point, double bin, double noise,
                                  std::vector<Eigen::Vector3d>& normals);

/// Stage 2 alone: signs spread from the points with `fixed[i]` set (their signs kept) along the
/// minimum spanning tree of the symmetric neighbour graph; parts without a fixed point are
/// grown from their topmost point and signed so that their normals face their points' nearest
/// `viewpoints` on balance, or without viewpoints so that their highest 5 % of normals point up.
/// Returns the number of parts without a fixed point.
std::size_t propagate_signs(const std::vector<Eigen::Vector3d>& points, const NeighbourLists& neighbours,
                            const std::vector<char>& fixed, std::vector<Eigen::Vector3d>& normals,
                            const std::vector<Eigen::Vector3d>& viewpoints = {});

}  // namespace frogger
