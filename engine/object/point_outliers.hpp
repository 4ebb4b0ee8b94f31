#pragma once
// Statistical outlier removal of a point cloud: a point whose mean distance to its k nearest
// neighbours lies more than `std_ratio` standard deviations above the cloud's mean of that
// quantity is isolated (a stray return, a flying pixel at a depth edge) and dropped.

#include <vector>

#include "object/point_neighbours.hpp"

namespace frogger {

/// One flag per point of `neighbours`: true to keep. std_ratio <= 0 keeps all.
std::vector<char> statistical_inliers(const NeighbourLists& neighbours, double std_ratio);

}  // namespace frogger
