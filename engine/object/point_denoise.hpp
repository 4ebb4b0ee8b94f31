#pragma once
// Denoising of a point cloud by projection onto local planes: each point moves along the normal
// of a least-squares plane of itself and its neighbours onto that plane. Sensor noise across
// the surface drops by about sqrt(k + 1); on a surface of radius of curvature R, the
// neighbourhood's radius r biases the points inward by ~r^2 / (4R).
//
// With a bandwidth h > 0 the plane of the nearest 8 is refitted three times over all neighbours with Gaussian weights exp(-(d/h)^2) of each
// neighbour's distance d to the previous plane (iteratively reweighted least squares): near a
// crease, the neighbours on the other face lie far from the point's own face's plane and lose
// their weight, so the point stays on its face instead of being pulled toward the crease.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "object/point_neighbours.hpp"

namespace frogger {

/// The plane of `points` (at least 3, nearest first): least squares, or with bandwidth h > 0
/// the plane of the first 8 reweighted three times over all of them as described above. False, outputs unspecified, if a fit is not finite.
bool fit_robust_plane(std::span<const Eigen::Vector3d> points, double bandwidth, Eigen::Vector3d& mean,
                      Eigen::Vector3d& normal);

/// The projected points (one per input point, same order). `bandwidth` [m]: 0 for the plain
/// least-squares plane, > 0 for the reweighted one described above.
std::vector<Eigen::Vector3d> project_to_local_planes(const std::vector<Eigen::Vector3d>& points,
                                                     const NeighbourLists& neighbours, double bandwidth = 0.0);

/// The cloud's noise across its surface [m]: the median over points of the RMS distance of a
/// point and its neighbours to their least-squares plane (sqrt of the covariance's smallest
/// eigenvalue over the count). Curvature adds ~r^2 / (8R) for neighbourhoods of radius r.
double estimate_surface_noise(const std::vector<Eigen::Vector3d>& points, const NeighbourLists& neighbours);

}  // namespace frogger
