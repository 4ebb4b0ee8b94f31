#include "object/point_denoise.hpp"

#include "object/point_normals.hpp"

namespace frogger {

using Eigen::Vector3d;

std::vector<Vector3d> project_to_local_planes(const std::vector<Vector3d>& points, const NeighbourLists& neighbours) {
  std::vector<Vector3d> out = points;
  Vector3d mean, normal;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!fit_local_plane(points, neighbours, i, 3, mean, normal)) continue;
    out[i] = points[i] - normal.dot(points[i] - mean) * normal;
  }
  return out;
}

}  // namespace frogger
