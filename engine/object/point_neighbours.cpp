#include "object/point_neighbours.hpp"

#include "common/error.hpp"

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

NeighbourLists neighbours_after_removal(const NeighbourLists& lists, const std::vector<char>& keep,
                                        const PointKdTree& tree, const std::vector<Eigen::Vector3d>& kept_points) {
  const int k = lists.k;
  const std::size_t row = static_cast<std::size_t>(k);
  std::vector<std::int32_t> renumbered(keep.size(), -1);
  std::int32_t next = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) renumbered[i] = next++;
  }
  require(static_cast<std::size_t>(next) == kept_points.size() && lists.index.size() == keep.size() * row,
          "neighbours_after_removal: keep, lists and kept_points disagree");
  NeighbourLists out;
  out.k = k;
  out.index.assign(kept_points.size() * row, -1);
  out.squared_distance.assign(kept_points.size() * row, 0.0);
  std::vector<PointKdTree::Neighbour> found(row);
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    const auto j = static_cast<std::size_t>(renumbered[i]);
    bool intact = lists.count(i) == k;
    for (int m = 0; intact && m < k; ++m) intact = keep[static_cast<std::size_t>(lists.at(i, m))] != 0;
    if (intact) {
      for (int m = 0; m < k; ++m) {
        out.index[j * row + static_cast<std::size_t>(m)] = renumbered[static_cast<std::size_t>(lists.at(i, m))];
        out.squared_distance[j * row + static_cast<std::size_t>(m)] = lists.squared_distance_at(i, m);
      }
      continue;
    }
    const int count = tree.k_nearest(kept_points[j], k, static_cast<std::int32_t>(j), found);
    for (int m = 0; m < count; ++m) {
      out.index[j * row + static_cast<std::size_t>(m)] = found[m].index;
      out.squared_distance[j * row + static_cast<std::size_t>(m)] = found[m].squared_distance;
    }
  }
  return out;
}

}  // namespace frogger
