#pragma once
// Which points of a cloud a camera could have seen: a z-buffer over the rays from the
// viewpoint. The rays to the points are binned by their gnomonic projection onto the plane
// perpendicular to the axis from the viewpoint to the points' centroid (bins `bin` wide at the
// nearest point's distance), and each point gets its distance beyond the nearest point of its
// bin and the eight bins around it: within about bin * (1 + 2 tan(angle)) on the surface the
// camera faces at that angle, about the object's thickness on the far side.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace frogger {

/// For each points[subset[m]], its distance from `viewpoint` minus the smallest such distance
/// in its bin and the 8 neighbouring bins, in [0, inf); +inf for points the binning cannot
/// place: more than ~84 degrees off the axis, behind the viewpoint, or within two bins of the
/// silhouette (an empty bin), where the far side lies just behind the near one. `bin` > 0 [m].
/// With `subset` empty, every point.
std::vector<double> depth_behind_nearest(const std::vector<Eigen::Vector3d>& points,
                                         std::span<const std::int32_t> subset, const Eigen::Vector3d& viewpoint,
                                         double bin);

}  // namespace frogger
