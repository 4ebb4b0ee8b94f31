#include "object/point_voxel_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace frogger {

using Eigen::Vector3d;

DownsampledCloud voxel_downsample(const PointCloud& cloud, const Vector3d& lower, double voxel) {
  // Key: the voxel's three indices in 20 bits each (the caller's voxels are at least the cloud's
  // extent / 256, so indices stay far below 2^20), then the view, then the input index.
  struct Keyed {
    std::uint64_t cell;
    std::uint32_t view;
    std::uint32_t index;
  };
  std::vector<Keyed> keyed(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Vector3d u = ((cloud.points[i] - lower) / voxel).array().floor().max(0.0).min(1048575.0);
    keyed[i].cell = static_cast<std::uint64_t>(u.x()) | (static_cast<std::uint64_t>(u.y()) << 20) |
                    (static_cast<std::uint64_t>(u.z()) << 40);
    keyed[i].view = cloud.view_of_point.empty() ? 0u : static_cast<std::uint32_t>(cloud.view_of_point[i]);
    keyed[i].index = static_cast<std::uint32_t>(i);
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return std::tie(a.cell, a.view, a.index) < std::tie(b.cell, b.view, b.index);
  });
  DownsampledCloud out;
  out.cloud.viewpoints = cloud.viewpoints;
  const bool normals = !cloud.normals.empty();
  for (std::size_t begin = 0; begin < keyed.size();) {
    std::size_t end = begin;
    Vector3d sum = Vector3d::Zero();
    Vector3d normal_sum = Vector3d::Zero();
    while (end < keyed.size() && keyed[end].cell == keyed[begin].cell && keyed[end].view == keyed[begin].view) {
      sum += cloud.points[keyed[end].index];
      if (normals) normal_sum += cloud.normals[keyed[end].index].normalized();
      ++end;
    }
    const auto count = static_cast<double>(end - begin);
    out.cloud.points.push_back(sum / count);
    if (normals) {
      // Opposite normals in one voxel (a thin wall) cancel: keep the first one then.
      out.cloud.normals.push_back(normal_sum.norm() > 1e-9 ? Vector3d(normal_sum.normalized())
                                                           : Vector3d(cloud.normals[keyed[begin].index].normalized()));
    }
    if (!cloud.view_of_point.empty()) out.cloud.view_of_point.push_back(static_cast<std::int32_t>(keyed[begin].view));
    out.weight.push_back(static_cast<std::uint32_t>(end - begin));
    begin = end;
  }
  return out;
}

}  // namespace frogger
