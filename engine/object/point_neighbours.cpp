#include "object/point_neighbours.hpp"

namespace frogger {

NeighbourLists find_neighbours(const PointKdTree& tree, const std::vector<Eigen::Vector3d>& points, int k) {
  NeighbourLists lists;
  lists.k = k;
  const std::size_t row = static_cast<std::size_t>(k);
  lists.index.assign(points.size() * row, -1);
  lists.squared_distance.assign(points.size() * row, 0.0);
  std::vector<PointKdTree::Neighbour> found(row);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int count = tree.k_nearest(points[i], k, static_cast<std::int32_t>(i), found);
    for (int m = 0; m < count; ++m) {
      lists.index[i * row + static_cast<std::size_t>(m)] = found[m].index;
      lists.squared_distance[i * row + static_cast<std::size_t>(m)] = found[m].squared_distance;
    }
  }
  return lists;
}

}  // namespace frogger
