#pragma once
// Denoising of a point cloud by projection onto local planes: each point moves along the normal
// of the least-squares plane of itself and its neighbours (the PCA plane through their mean)
// onto that plane. Sensor noise across the surface drops by about sqrt(k + 1); on a surface of
// radius of curvature R, the neighbourhood's radius r biases the points inward by ~r^2 / (4R).

#include <Eigen/Core>
#include <vector>

#include "object/point_neighbours.hpp"

namespace frogger {

/// The projected points (one per input point, same order).
std::vector<Eigen::Vector3d> project_to_local_planes(const std::vector<Eigen::Vector3d>& points,
                                                     const NeighbourLists& neighbours);

}  // namespace frogger
