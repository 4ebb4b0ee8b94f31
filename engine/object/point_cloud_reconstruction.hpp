#pragma once
// From an observed point cloud to a closed triangle mesh: validation, voxel averaging,
// statistical outlier removal, a noise estimate and denoising onto reweighted local planes
// (point_denoise.hpp), normals (given, or PCA oriented toward the camera), per-point patch
// areas from tangential distances, the cloud's fast winding number (point_winding_number.hpp)
// on a grid refined near the points and the surface, its 1/2 level set by marching tetrahedra,
// and that surface's vertices projected onto the samples' local planes (surface_projection.hpp).
//
// The unseen side is CLOSED by the reconstruction: where the cameras saw nothing, the winding
// number's 1/2 level spans the hole with the smoothest membrane the seen patches imply, so the
// object is a solid the refiner's signed distance, mass properties and collision checks can
// use unchanged. Contacts there are a guess, which the report says (single-view warning).

#include <string>
#include <vector>

#include "object/point_cloud.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

/// Throws InputError naming the field (points[i], normals, viewpoints, view_of_point, an
/// option) and the reason, for NaN or infinite values, too few or too many points, a cloud
/// smaller than 1 mm or larger than 10 m, mismatched sizes or out-of-range options.
void validate_point_cloud(const PointCloud& cloud, const PointCloudOptions& options, const std::string& name);

/// The closed, outward-oriented surface of `cloud` (validated first). Fills every field of
/// `report` but the distances (ObjectModel::from_point_cloud measures them on the built model)
/// and appends warnings (sparse cloud, single view, unoriented cloud, many outliers).
TriangleMesh reconstruct_point_cloud(const PointCloud& cloud, const PointCloudOptions& options,
                                     const std::string& name, PointCloudReport& report,
                                     std::vector<std::string>& warnings);

}  // namespace frogger
