#include "object/point_orientation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>

#include "common/error.hpp"
#include "object/point_visibility.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

// A camera counts for a point whose normal is within this angle's cosine of its ray.
constexpr double kMinFacingCosine = 0.5;  // 60 degrees
// Virtual cameras stand this many bounding-box diagonals from the box's centre.
constexpr double kVirtualDistance = 10.0;
// A vote is confident when the cameras agree: |sum c_v| >= this fraction of sum |c_v|.
constexpr double kMinAgreement = 0.5;
// Neighbours with |n_i . n_j| above this are on the same sheet for the consistency check.
constexpr double kParallelCosine = 0.7;
// Confident clusters smaller than max(this many points, 1 / kMinClusterFraction of the cloud)
// are not trusted.
constexpr std::size_t kMinClusterPoints = 20;
constexpr std::size_t kMinClusterFraction = 100;

std::vector<Vector3d> virtual_cameras(const std::vector<Vector3d>& points) {
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = -lower;
  for (const Vector3d& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  const Vector3d centre = 0.5 * (lower + upper);
  const double distance = kVirtualDistance * std::max((upper - lower).norm(), 1e-6);
  std::vector<Vector3d> cameras;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double s : {-1.0, 1.0}) cameras.push_back(centre + s * distance * Vector3d::Unit(axis));
  }
  for (const double x : {-1.0, 1.0}) {
    for (const double y : {-1.0, 1.0}) {
      for (const double z : {-1.0, 1.0}) cameras.push_back(centre + distance * Vector3d(x, y, z).normalized());
    }
  }
  return cameras;
}

// The symmetric neighbour graph in compressed rows.
struct Graph {
  std::vector<std::int32_t> offsets;
  std::vector<std::int32_t> adjacent;
};

Graph symmetric_graph(const NeighbourLists& neighbours, std::size_t n) {
  Graph graph;
  graph.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int found = neighbours.count(i);
    graph.offsets[i + 1] += found;
    for (int m = 0; m < found; ++m) graph.offsets[static_cast<std::size_t>(neighbours.at(i, m)) + 1] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) graph.offsets[i + 1] += graph.offsets[i];
  graph.adjacent.resize(static_cast<std::size_t>(graph.offsets[n]));
  std::vector<std::int32_t> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const int found = neighbours.count(i);
    for (int m = 0; m < found; ++m) {
      const std::int32_t j = neighbours.at(i, m);
      graph.adjacent[static_cast<std::size_t>(fill[i]++)] = j;
      graph.adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(j)]++)] = static_cast<std::int32_t>(i);
    }
  }
  return graph;
}

}  // namespace

std::size_t propagate_signs(const std::vector<Vector3d>& points, const NeighbourLists& neighbours,
                            const std::vector<char>& fixed, std::vector<Vector3d>& normals,
                            const std::vector<Vector3d>& viewpoints) {
  const std::size_t n = points.size();
  require(fixed.size() == n && normals.size() == n, "propagate_signs: fixed and normals need one entry per point");
  const Graph graph = symmetric_graph(neighbours, n);
  struct Edge {
    double cost;
    std::int32_t from, to;
    bool operator>(const Edge& other) const {
      if (cost != other.cost) return cost > other.cost;
      if (to != other.to) return to > other.to;  // ties broken by index: the same input, the same signs
      return from > other.from;
    }
  };
  std::priority_queue<Edge, std::vector<Edge>, std::greater<Edge>> frontier;
  std::vector<char> done(n, 0);
  auto push_edges = [&](std::int32_t from) {
    for (std::int32_t e = graph.offsets[from]; e < graph.offsets[from + 1]; ++e) {
      const std::int32_t j = graph.adjacent[e];
      if (!done[j]) frontier.push({1.0 - std::abs(normals[from].dot(normals[j])), from, j});
    }
  };
  auto grow = [&](std::vector<std::int32_t>* part) {
    while (!frontier.empty()) {
      const Edge edge = frontier.top();
      frontier.pop();
      if (done[edge.to]) continue;
      if (normals[edge.from].dot(normals[edge.to]) < 0.0) normals[edge.to] = -normals[edge.to];
      done[edge.to] = 1;
      if (part != nullptr) part->push_back(edge.to);
      push_edges(edge.to);
    }
  };
  // From every fixed point at once: each free point takes the sign of the fixed point its
  // cheapest path reaches first.
  for (std::size_t i = 0; i < n; ++i) done[i] = fixed[i];
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i]) push_edges(static_cast<std::int32_t>(i));
  }
  grow(nullptr);
  // Parts no fixed point reaches: seeded from the top down. Each is grown from its topmost point
  // with an arbitrary sign, then signed by a vote of its highest 5 % of points: on a closed
  // surface their outward normals point up. (Fixing the sign at the single topmost point fails
  // when it sits on an edge and its normal is nearly horizontal.)
  std::vector<std::int32_t> by_height;
  for (std::size_t i = 0; i < n; ++i) {
    if (!done[i]) by_height.push_back(static_cast<std::int32_t>(i));
  }
  std::sort(by_height.begin(), by_height.end(), [&](std::int32_t a, std::int32_t b) {
    return points[a].z() != points[b].z() ? points[a].z() > points[b].z() : a < b;
  });
  std::size_t unanchored = 0;
  std::vector<std::int32_t> part;
  for (const std::int32_t seed : by_height) {
    if (done[seed]) continue;
    ++unanchored;
    part.assign(1, seed);
    done[seed] = 1;
    push_edges(seed);
    grow(&part);
    double vote = 0.0;
    if (!viewpoints.empty()) {
      // With cameras: every point's cosine toward its nearest camera (a part no camera saw
      // confidently is most often a small open patch, all of it facing its camera).
      for (const std::int32_t i : part) {
        double best = std::numeric_limits<double>::infinity();
        Vector3d to_view = Vector3d::Zero();
        for (const Vector3d& v : viewpoints) {
          if ((v - points[i]).squaredNorm() < best) {
            best = (v - points[i]).squaredNorm();
            to_view = v - points[i];
          }
        }
        if (best > 0.0) vote += normals[i].dot(to_view) / std::sqrt(best);
      }
    } else {
      const std::size_t voters = std::max<std::size_t>(1, part.size() / 20);
      std::partial_sort(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(voters), part.end(),
                        [&](std::int32_t a, std::int32_t b) {
                          return points[a].z() != points[b].z() ? points[a].z() > points[b].z() : a < b;
                        });
      for (std::size_t m = 0; m < voters; ++m) vote += normals[part[m]].z();
    }
    if (vote < 0.0) {
      for (const std::int32_t i : part) normals[i] = -normals[i];
    }
  }
  return unanchored;
}

OrientationSummary orient_normals(const std::vector<Vector3d>& points, const NeighbourLists& neighbours,
                                  const std::vector<Vector3d>& viewpoints,
                                  const std::vector<std::int32_t>& view_of_point, double bin, double noise,
                                  std::vector<Vector3d>& normals) {
  const std::size_t n = points.size();
  require(normals.size() == n, "orient_normals: normals need one entry per point");
  require(view_of_point.empty() || view_of_point.size() == n, "orient_normals: view_of_point needs one entry per point");
  require(bin > 0.0 && noise >= 0.0, "orient_normals: bin must be positive and noise not negative");
  OrientationSummary summary;
  summary.virtual_cameras = viewpoints.empty();
  const std::vector<Vector3d> cameras = viewpoints.empty() ? virtual_cameras(points) : viewpoints;
  std::vector<double> vote(n, 0.0);
  std::vector<double> weight(n, 0.0);
  std::vector<std::int32_t> subset;
  // A point with a view index was seen by that camera (a depth image's pixel is the first
  // surface its ray meets): only the others go through the z-buffer.
  const bool seen_by_index = !view_of_point.empty() && !viewpoints.empty();
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    subset.clear();
    if (seen_by_index) {
      for (std::size_t i = 0; i < n; ++i) {
        if (view_of_point[i] == static_cast<std::int32_t>(c)) subset.push_back(static_cast<std::int32_t>(i));
      }
    } else {
      subset.resize(n);
      for (std::size_t i = 0; i < n; ++i) subset[i] = static_cast<std::int32_t>(i);
    }
    const std::vector<double> behind =
        seen_by_index ? std::vector<double>(subset.size(), 0.0) : depth_behind_nearest(points, subset, cameras[c], bin);
    for (std::size_t m = 0; m < subset.size(); ++m) {
      const auto i = static_cast<std::size_t>(subset[m]);
      const Vector3d ray = (cameras[c] - points[i]).normalized();
      const double cosine = normals[i].dot(ray);
      const double facing = std::abs(cosine);
      if (!(facing >= kMinFacingCosine)) continue;
      // The camera's own surface rises across the 3 x 3 bins the point is compared with by up
      // to 2 bin * tan(angle); noise scatters it.
      const double slope = std::sqrt(std::max(0.0, 1.0 - facing * facing)) / facing;
      if (!(behind[m] <= bin * (1.0 + 2.0 * slope) + 2.0 * noise)) continue;
      vote[i] += cosine;
      weight[i] += facing;
    }
  }
  std::vector<char> confident(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (weight[i] > 0.0 && std::abs(vote[i]) >= kMinAgreement * weight[i]) {
      confident[i] = 1;
      if (vote[i] < 0.0) normals[i] = -normals[i];
    }
  }
  // Consistency: a confident sign that most of its confident, nearly parallel neighbours
  // contradict is dropped (decided on the signs before this pass, so the order does not matter).
  std::vector<char> kept = confident;
  for (std::size_t i = 0; i < n; ++i) {
    if (!confident[i]) continue;
    int agree = 0;
    int disagree = 0;
    const int found = neighbours.count(i);
    for (int m = 0; m < found; ++m) {
      const auto j = static_cast<std::size_t>(neighbours.at(i, m));
      if (!confident[j]) continue;
      const double d = normals[i].dot(normals[j]);
      if (d > kParallelCosine) ++agree;
      if (d < -kParallelCosine) ++disagree;
    }
    if (disagree > agree) kept[i] = 0;
  }
  // Then the confident points in small clusters (connected through agreeing, nearly parallel
  // confident neighbours) are dropped too: a few far-side points that passed the z-buffer test
  // (behind a gap, or at a grazing edge) would otherwise sign a whole hidden face, since
  // propagation within the face is cheaper than across the crease from the seen side.
  std::vector<std::int32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::int32_t>(i);
  auto root = [&](std::int32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    const int found = neighbours.count(i);
    for (int m = 0; m < found; ++m) {
      const std::int32_t j = neighbours.at(i, m);
      if (!kept[j] || normals[i].dot(normals[j]) <= kParallelCosine) continue;
      const std::int32_t a = root(static_cast<std::int32_t>(i));
      const std::int32_t b = root(j);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::size_t> cluster_size(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kept[i]) ++cluster_size[static_cast<std::size_t>(root(static_cast<std::int32_t>(i)))];
  }
  const std::size_t min_cluster = std::max<std::size_t>(kMinClusterPoints, n / kMinClusterFraction);
  for (std::size_t i = 0; i < n; ++i) {
    if (kept[i] && cluster_size[static_cast<std::size_t>(root(static_cast<std::int32_t>(i)))] < min_cluster) kept[i] = 0;
  }
  for (std::size_t i = 0; i < n; ++i) summary.dropped += confident[i] && !kept[i] ? 1 : 0;
  for (std::size_t i = 0; i < n; ++i) summary.confident += kept[i] ? 1 : 0;
  summary.unanchored_parts = propagate_signs(points, neighbours, kept, normals, viewpoints);
  summary.propagated = n - summary.confident;
  return summary;
}

}  // namespace frogger
