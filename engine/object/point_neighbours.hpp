#pragma once
// The k nearest neighbours of every point of a cloud, computed once and shared by the outlier
// statistics, normal estimation, orientation and patch areas.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "object/point_kd_tree.hpp"

namespace frogger {

struct NeighbourLists {
  int k = 0;
  /// Row i holds point i's neighbours (itself excluded), nearest first; -1 pads rows of clouds
  /// with fewer than k + 1 points.
  std::vector<std::int32_t> index;
  std::vector<double> squared_distance;
  int count(std::size_t i) const {
    int c = 0;
    while (c < k && index[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(c)] >= 0) ++c;
    return c;
  }
  std::int32_t at(std::size_t i, int m) const { return index[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(m)]; }
  double squared_distance_at(std::size_t i, int m) const {
    return squared_distance[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(m)];
  }
};

/// Neighbour lists of every point; `tree` is built over `points`.
NeighbourLists find_neighbours(const PointKdTree& tree, const std::vector<Eigen::Vector3d>& points, int k);

/// The lists after removing the points with keep[i] == 0 from the cloud `lists` were found in:
/// `tree` is built over the kept points (in their order). A kept point whose full list kept
/// every neighbour has the same k nearest among the kept points, renumbered; the others (near
/// a removed point) are queried again. The same lists as find_neighbours, up to ties.
NeighbourLists neighbours_after_removal(const NeighbourLists& lists, const std::vector<char>& keep,
                                        const PointKdTree& tree, const std::vector<Eigen::Vector3d>& kept_points);

}  // namespace frogger
