#include "object/point_outliers.hpp"

#include <algorithm>
#include <cmath>

namespace frogger {

std::vector<char> statistical_inliers(const NeighbourLists& neighbours, double std_ratio) {
  const std::size_t n = neighbours.k > 0 ? neighbours.index.size() / static_cast<std::size_t>(neighbours.k) : 0;
  std::vector<char> keep(n, 1);
  if (!(std_ratio > 0.0) || n < 2) return keep;
  std::vector<double> mean_distance(n, 0.0);
  double sum = 0.0;
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const int found = neighbours.count(i);
    double total = 0.0;
    for (int m = 0; m < found; ++m) total += std::sqrt(neighbours.squared_distance_at(i, m));
    mean_distance[i] = found > 0 ? total / found : 0.0;
    sum += mean_distance[i];
    sum_squares += mean_distance[i] * mean_distance[i];
  }
  const double count = static_cast<double>(n);
  const double mean = sum / count;
  const double deviation = std::sqrt(std::max(0.0, sum_squares / count - mean * mean));
  const double threshold = mean + std_ratio * deviation;
  for (std::size_t i = 0; i < n; ++i) keep[i] = mean_distance[i] <= threshold ? 1 : 0;
  return keep;
}

}  // namespace frogger
