#include "object/depth_image.hpp"

#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {
constexpr int kMaxSide = 8192;
constexpr long long kMaxPixels = 1LL << 24;
constexpr std::size_t kMaxViews = 16;
constexpr double kMaxDepth = 100.0;  // m
}  // namespace

PointCloud back_project_depth(const std::vector<DepthView>& views, const std::optional<AxisAlignedBox>& crop,
                              const std::string& name, std::size_t max_points) {
  require(!views.empty(), name + ": views is empty");
  require(views.size() <= kMaxViews, name + ": " + std::to_string(views.size()) + " views, more than " +
                                         std::to_string(kMaxViews));
  if (crop) {
    require(crop->lower.allFinite() && crop->upper.allFinite() && (crop->lower.array() < crop->upper.array()).all(),
            name + ": crop box must be finite with lower < upper on every axis");
  }
  PointCloud cloud;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const DepthView& view = views[v];
    const std::string field = name + ": views[" + std::to_string(v) + "]";
    require(view.width >= 1 && view.width <= kMaxSide && view.height >= 1 && view.height <= kMaxSide &&
                static_cast<long long>(view.width) * view.height <= kMaxPixels,
            field + ": image size " + std::to_string(view.width) + " x " + std::to_string(view.height) +
                " outside [1, 8192] per side and 2^24 pixels");
    const std::size_t pixels = static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height);
    require(view.depth.size() == pixels, field + ".depth has " + std::to_string(view.depth.size()) +
                                             " values, expected width * height = " + std::to_string(pixels));
    require(view.mask.empty() || view.mask.size() == pixels,
            field + ".mask has " + std::to_string(view.mask.size()) + " values, expected 0 or width * height = " +
                std::to_string(pixels));
    const CameraIntrinsics& K = view.intrinsics;
    require(std::isfinite(K.fx) && K.fx > 0.0 && std::isfinite(K.fy) && K.fy > 0.0,
            field + ".intrinsics: fx and fy must be positive and finite (pixels)");
    require(std::isfinite(K.cx) && std::isfinite(K.cy) && std::abs(K.cx) <= 10.0 * kMaxSide &&
                std::abs(K.cy) <= 10.0 * kMaxSide,
            field + ".intrinsics: cx and cy must be finite pixel coordinates");
    const Eigen::Matrix3d R = view.X_WC.linear();
    const Vector3d p_WC = view.X_WC.translation();
    require(R.allFinite() && p_WC.allFinite() && p_WC.cwiseAbs().maxCoeff() <= 1.0e4,
            field + ".X_WC: not finite or more than 10 km from the origin");
    require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
            field + ".X_WC: the rotation is not orthonormal with determinant +1");
    const auto view_index = static_cast<std::int32_t>(v);
    for (int row = 0; row < view.height; ++row) {
      for (int column = 0; column < view.width; ++column) {
        const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(view.width) +
                              static_cast<std::size_t>(column);
        const double z = view.depth[i];
        if (z == 0.0 || std::isnan(z) || z == std::numeric_limits<double>::infinity()) continue;
        if (!(z > 0.0 && z <= kMaxDepth)) {  // the message only on failure: millions of pixels
          throw InputError(field + ".depth[" + std::to_string(i) + "] (row " + std::to_string(row) + ", column " +
                           std::to_string(column) + ") = " + std::to_string(z) +
                           " m: negative or beyond 100 m (depth is in metres)");
        }
        if (!view.mask.empty() && view.mask[i] == 0) continue;
        const Vector3d p_CP((column - K.cx) * z / K.fx, (row - K.cy) * z / K.fy, z);
        const Vector3d p_WP = view.X_WC * p_CP;
        if (crop && !((p_WP.array() >= crop->lower.array()).all() && (p_WP.array() <= crop->upper.array()).all())) {
          continue;
        }
        if (cloud.points.size() >= max_points) {
          throw InputError(name + ": more than " + std::to_string(max_points) +
                           " valid pixels in all views (the point limit); crop, mask or subsample the images");
        }
        cloud.points.push_back(p_WP);
        cloud.view_of_point.push_back(view_index);
      }
    }
    cloud.viewpoints.push_back(p_WC);
  }
  return cloud;
}

}  // namespace frogger
