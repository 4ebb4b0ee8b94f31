#pragma once
// Depth images to a point cloud: every valid pixel of every view back-projected through the
// pinhole model into the world frame W (which becomes the object frame O of the model built
// from it), with the camera position as the point's viewpoint.
//
// Camera frame C (OpenCV): x right, y down, z forward along the optical axis. Pixel (u, v) is
// column u, row v, its centre at integer coordinates; depth is the z of the point in C (not the
// ray length), in metres: p_CP = ((u - cx) z / fx, (v - cy) z / fy, z).

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "object/oriented_bounding_box.hpp"
#include "object/point_cloud.hpp"

namespace frogger {

struct CameraIntrinsics {
  double fx = 0.0;  ///< focal lengths [px], > 0
  double fy = 0.0;
  double cx = 0.0;  ///< principal point [px]
  double cy = 0.0;
};

struct DepthView {
  int width = 0;   ///< columns, in [1, 8192]
  int height = 0;  ///< rows, in [1, 8192]; width * height <= 2^24
  /// Row-major, height * width values [m]. 0, NaN and +inf mean "no return" (skipped);
  /// negative values and depths beyond 100 m are errors.
  std::vector<float> depth;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< camera pose in W
  /// Empty, or height * width flags: only pixels with a nonzero flag are used.
  std::vector<std::uint8_t> mask;
};

/// Back-projects `views` (at most 16) into one cloud in W, keeping only points inside `crop`
/// (a box in W) when given. viewpoints[v] = p_WC of view v; view_of_point says which view saw
/// each point. Throws InputError naming the view and field (views[1].depth[i], .intrinsics.fx,
/// .X_WC, .mask, crop) and the reason. The cloud may be empty (everything masked or cropped):
/// building a model from it then fails with "points is empty". More than `max_points` valid
/// pixels in all is an InputError as soon as the count passes it (before the points are kept),
/// so a large image never becomes a cloud the reconstruction would refuse anyway.
PointCloud back_project_depth(const std::vector<DepthView>& views, const std::optional<AxisAlignedBox>& crop,
                              const std::string& name = "depth",
                              std::size_t max_points = PointCloudOptions{}.max_points);

}  // namespace frogger
