#pragma once
// Voxel-grid averaging of a point cloud: the points (and normals) of each voxel of a regular
// grid, per camera, are replaced by their mean. Reconstruction at a grid cell h gains nothing
// from more than a few samples per cell; averaging reduces sensor noise, and the neighbourhoods
// of the normal estimation then span a few cells instead of a fraction of the noise.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "object/point_cloud.hpp"

namespace frogger {

struct DownsampledCloud {
  PointCloud cloud;                  ///< means (normals normalised), with the viewpoints copied
  std::vector<std::uint32_t> weight;  ///< input points averaged into each sample
};

/// Averages `cloud` (validated) over voxels of edge `voxel` [m] anchored at `lower`; points
/// seen from different viewpoints (view_of_point) are never mixed. Samples come out in voxel
/// order, so the result does not depend on the input's order beyond rounding.
DownsampledCloud voxel_downsample(const PointCloud& cloud, const Eigen::Vector3d& lower, double voxel);

}  // namespace frogger
