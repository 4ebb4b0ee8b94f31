#pragma once
// Normals of a point cloud: the least-variance direction of each point's k nearest neighbours
// (principal component analysis), and two simple sign rules: toward the camera that saw the
// point, or propagated along a minimum spanning tree of the neighbour graph (Hoppe et al.
// 1992). The reconstruction signs normals with orient_normals (point_orientation.hpp), which
// combines both where each is reliable.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "object/point_neighbours.hpp"

namespace frogger {

/// The least-squares plane through points[i] and its neighbours: their mean and the unit normal
/// (sign arbitrary: the covariance's eigenvector of the smallest eigenvalue). False, with the
/// outputs unspecified, when i has fewer than `min_neighbours` neighbours or the fit is not finite.
bool fit_local_plane(const std::vector<Eigen::Vector3d>& points, const NeighbourLists& neighbours, std::size_t i,
                     int min_neighbours, Eigen::Vector3d& mean, Eigen::Vector3d& normal);

/// Unit normals (sign arbitrary) from the covariance of each point and its neighbours.
std::vector<Eigen::Vector3d> estimate_pca_normals(const std::vector<Eigen::Vector3d>& points,
                                                  const NeighbourLists& neighbours);

/// Flips each normal to face its viewpoint: viewpoints[view_of_point[i]], or with
/// `view_of_point` empty the nearest viewpoint (on a convex patch the camera that saw a point
/// is on its side; the nearer camera of two opposite ones is).
void orient_toward_viewpoints(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<Eigen::Vector3d>& viewpoints,
                              const std::vector<std::int32_t>& view_of_point,
                              std::vector<Eigen::Vector3d>& normals);

/// Consistent signs without viewpoints: in each connected part of the k-neighbour graph the sign
/// spreads along the minimum spanning tree, and the part's highest 5 % of points vote it so that
/// their normals point up (+z), as outward normals do at the top of a closed surface.
void orient_by_propagation(const std::vector<Eigen::Vector3d>& points, const NeighbourLists& neighbours,
                           std::vector<Eigen::Vector3d>& normals);

}  // namespace frogger
