#include "object/point_visibility.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace frogger {

using Eigen::Vector3d;

std::vector<double> depth_behind_nearest(const std::vector<Vector3d>& points, std::span<const std::int32_t> subset,
                                         const Vector3d& viewpoint, double bin) {
  require(bin > 0.0 && std::isfinite(bin), "depth_behind_nearest: bin must be positive and finite");
  const std::size_t n = subset.empty() ? points.size() : subset.size();
  auto point = [&](std::size_t m) -> const Vector3d& {
    return subset.empty() ? points[m] : points[static_cast<std::size_t>(subset[m])];
  };
  std::vector<double> out(n, std::numeric_limits<double>::infinity());
  if (n == 0) return out;
  Vector3d centroid = Vector3d::Zero();
  for (std::size_t m = 0; m < n; ++m) centroid += point(m);
  centroid /= static_cast<double>(n);
  const Vector3d to_centroid = centroid - viewpoint;
  if (!(to_centroid.norm() > 0.0)) return out;  // the viewpoint at the centroid: nothing is placed
  const Vector3d axis = to_centroid.normalized();
  const Vector3d e1 = axis.unitOrthogonal();
  const Vector3d e2 = axis.cross(e1);
  constexpr double kMinCosine = 0.1;  // ~84 degrees off the axis
  constexpr std::int64_t kEdgeBins = 2;
  double nearest_depth = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < n; ++m) {
    const Vector3d w = point(m) - viewpoint;
    const double z = w.dot(axis);
    if (z > kMinCosine * w.norm()) nearest_depth = std::min(nearest_depth, z);
  }
  if (!std::isfinite(nearest_depth)) return out;
  const double angular_bin = bin / nearest_depth;  // tangent-plane units per bin
  struct Binned {
    std::int64_t u, v;
    double distance;
    std::size_t m;
  };
  std::vector<Binned> binned;
  binned.reserve(n);
  constexpr double kMaxBin = 1.0e9;  // |u| / angular_bin stays below this (z > 0.1 |w| bounds u by ~10)
  for (std::size_t m = 0; m < n; ++m) {
    const Vector3d w = point(m) - viewpoint;
    const double z = w.dot(axis);
    if (!(z > kMinCosine * w.norm())) continue;
    const double u = std::clamp(std::floor(w.dot(e1) / z / angular_bin), -kMaxBin, kMaxBin);
    const double v = std::clamp(std::floor(w.dot(e2) / z / angular_bin), -kMaxBin, kMaxBin);
    binned.push_back({static_cast<std::int64_t>(u), static_cast<std::int64_t>(v), w.norm(), m});
  }
  std::sort(binned.begin(), binned.end(), [](const Binned& a, const Binned& b) {
    if (a.u != b.u) return a.u < b.u;
    if (a.v != b.v) return a.v < b.v;
    return a.m < b.m;
  });
  // The nearest distance of each occupied bin, then each point against the nearest of its bin
  // and the eight around it: a bin the near surface happens to leave empty (random sampling
  // leaves a few) does not expose the far side behind it.
  struct Nearest {
    std::int64_t u, v;
    double distance;
  };
  std::vector<Nearest> bins;
  for (std::size_t begin = 0; begin < binned.size();) {
    std::size_t end = begin;
    double nearest = std::numeric_limits<double>::infinity();
    while (end < binned.size() && binned[end].u == binned[begin].u && binned[end].v == binned[begin].v) {
      nearest = std::min(nearest, binned[end].distance);
      ++end;
    }
    bins.push_back({binned[begin].u, binned[begin].v, nearest});
    begin = end;
  }
  auto nearest_in = [&](std::int64_t u, std::int64_t v) {
    const auto at = std::lower_bound(bins.begin(), bins.end(), Nearest{u, v, 0.0}, [](const Nearest& a, const Nearest& b) {
      return a.u != b.u ? a.u < b.u : a.v < b.v;
    });
    return at != bins.end() && at->u == u && at->v == v ? at->distance : std::numeric_limits<double>::infinity();
  };
  // Near the silhouette (an empty bin within kEdgeBins) the far side lies just behind the near
  // one: a point on the hidden face of a box within a few millimetres of the edge it shares
  // with a seen face is nearer than the slope tolerance to that face. Such points are not
  // placed.
  std::size_t b = 0;
  for (std::size_t begin = 0; begin < binned.size(); ++b) {
    double nearest = std::numeric_limits<double>::infinity();
    bool inside = true;
    for (std::int64_t du = -kEdgeBins; du <= kEdgeBins && inside; ++du) {
      for (std::int64_t dv = -kEdgeBins; dv <= kEdgeBins; ++dv) {
        const double d = nearest_in(bins[b].u + du, bins[b].v + dv);
        if (!std::isfinite(d)) {
          inside = false;
          break;
        }
        if (std::abs(du) <= 1 && std::abs(dv) <= 1) nearest = std::min(nearest, d);
      }
    }
    if (!inside) {
      while (begin < binned.size() && binned[begin].u == bins[b].u && binned[begin].v == bins[b].v) ++begin;
      continue;
    }
    for (; begin < binned.size() && binned[begin].u == bins[b].u && binned[begin].v == bins[b].v; ++begin) {
      out[binned[begin].m] = std::max(0.0, binned[begin].distance - nearest);
    }
  }
  return out;
}

}  // namespace frogger
