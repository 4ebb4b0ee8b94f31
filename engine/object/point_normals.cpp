#include "object/point_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace frogger {

using Eigen::Vector3d;

bool fit_local_plane(const std::vector<Vector3d>& points, const NeighbourLists& neighbours, std::size_t i,
                     int min_neighbours, Vector3d& mean, Vector3d& normal) {
  const int found = neighbours.count(i);
  if (found < min_neighbours) return false;
  mean = points[i];
  for (int m = 0; m < found; ++m) mean += points[neighbours.at(i, m)];
  mean /= found + 1;
  Eigen::Matrix3d covariance = (points[i] - mean) * (points[i] - mean).transpose();
  for (int m = 0; m < found; ++m) {
    const Vector3d d = points[neighbours.at(i, m)] - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  normal = solver.eigenvectors().col(0);  // eigenvalues ascending
  if (!(normal.allFinite() && normal.norm() > 0.5)) return false;
  normal.normalize();
  return true;
}

std::vector<Vector3d> estimate_pca_normals(const std::vector<Vector3d>& points, const NeighbourLists& neighbours) {
  std::vector<Vector3d> normals(points.size(), Vector3d::UnitZ());
  Vector3d mean, normal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (fit_local_plane(points, neighbours, i, 2, mean, normal)) normals[i] = normal;
  }
  return normals;
}

void orient_toward_viewpoints(const std::vector<Vector3d>& points, const std::vector<Vector3d>& viewpoints,
                              const std::vector<std::int32_t>& view_of_point, std::vector<Vector3d>& normals) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vector3d to_view = Vector3d::Zero();
    if (!view_of_point.empty()) {
      to_view = viewpoints[static_cast<std::size_t>(view_of_point[i])] - points[i];
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (const Vector3d& v : viewpoints) {
        const Vector3d d = v - points[i];
        if (d.squaredNorm() < best) {
          best = d.squaredNorm();
          to_view = d;
        }
      }
    }
    if (normals[i].dot(to_view) < 0.0) normals[i] = -normals[i];
  }
}

void orient_by_propagation(const std::vector<Vector3d>& points, const NeighbourLists& neighbours,
                           std::vector<Vector3d>& normals) {
  const std::size_t n = points.size();
  // The symmetric neighbour graph in compressed rows.
  std::vector<std::int32_t> offsets(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int found = neighbours.count(i);
    offsets[i + 1] += found;
    for (int m = 0; m < found; ++m) offsets[static_cast<std::size_t>(neighbours.at(i, m)) + 1] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  std::vector<std::int32_t> adjacent(static_cast<std::size_t>(offsets[n]));
  std::vector<std::int32_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const int found = neighbours.count(i);
    for (int m = 0; m < found; ++m) {
      const std::int32_t j = neighbours.at(i, m);
      adjacent[static_cast<std::size_t>(fill[i]++)] = j;
      adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(j)]++)] = static_cast<std::int32_t>(i);
    }
  }
  // Parts are seeded from the top down; Prim's algorithm grows each one.
  std::vector<std::int32_t> by_height(n);
  for (std::size_t i = 0; i < n; ++i) by_height[i] = static_cast<std::int32_t>(i);
  std::sort(by_height.begin(), by_height.end(),
            [&](std::int32_t a, std::int32_t b) { return points[a].z() > points[b].z(); });
  std::vector<char> done(n, 0);
  struct Edge {
    double cost;
    std::int32_t from, to;
    bool operator>(const Edge& other) const { return cost > other.cost; }
  };
  std::priority_queue<Edge, std::vector<Edge>, std::greater<Edge>> frontier;
  std::vector<std::int32_t> part;
  for (const std::int32_t seed : by_height) {
    if (done[seed]) continue;
    // Grow the part from its topmost point with an arbitrary sign, then choose the part's sign
    // by a vote of its highest 5 % of points: on a closed surface their outward normals point
    // up. (Fixing the sign at the single topmost point fails when it sits on an edge and its
    // normal is nearly horizontal.)
    part.clear();
    part.push_back(seed);
    done[seed] = 1;
    for (std::int32_t e = offsets[seed]; e < offsets[seed + 1]; ++e) {
      const std::int32_t j = adjacent[e];
      frontier.push({1.0 - std::abs(normals[seed].dot(normals[j])), seed, j});
    }
    while (!frontier.empty()) {
      const Edge edge = frontier.top();
      frontier.pop();
      if (done[edge.to]) continue;
      if (normals[edge.from].dot(normals[edge.to]) < 0.0) normals[edge.to] = -normals[edge.to];
      done[edge.to] = 1;
      part.push_back(edge.to);
      for (std::int32_t e = offsets[edge.to]; e < offsets[edge.to + 1]; ++e) {
        const std::int32_t j = adjacent[e];
        if (!done[j]) frontier.push({1.0 - std::abs(normals[edge.to].dot(normals[j])), edge.to, j});
      }
    }
    const std::size_t voters = std::max<std::size_t>(1, part.size() / 20);
    std::partial_sort(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(voters), part.end(),
                      [&](std::int32_t a, std::int32_t b) { return points[a].z() > points[b].z(); });
    double vote = 0.0;
    for (std::size_t m = 0; m < voters; ++m) vote += normals[part[m]].z();
    if (vote < 0.0) {
      for (const std::int32_t i : part) normals[i] = -normals[i];
    }
  }
}

}  // namespace frogger
