// Depth images: back-projection against analytic ray casts of a tilted plane and a sphere,
// masks, crop boxes, bad input, and two views of a sphere through the reconstruction.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "object/depth_image.hpp"
#include "object/object_model.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// A camera at p_WC looking at `target` (z toward it, y roughly down = -world z).
Eigen::Isometry3d look_at(const Vector3d& p_WC, const Vector3d& target) {
  const Vector3d z = (target - p_WC).normalized();
  Vector3d x = z.cross(Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Vector3d::UnitX();
  x.normalize();
  const Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, y, z;
  X_WC.translation() = p_WC;
  return X_WC;
}

CameraIntrinsics test_intrinsics() { return {500.0, 520.0, 63.5, 60.0}; }

// Depth of the first hit of each pixel's ray with the sphere, by solving |o + t d - c| = r in
// W (independent of back_project_depth's formula); 0 where it misses.
DepthView render_sphere(const Eigen::Isometry3d& X_WC, const Vector3d& centre, double radius) {
  DepthView view;
  view.width = 128;
  view.height = 120;
  view.intrinsics = test_intrinsics();
  view.X_WC = X_WC;
  const CameraIntrinsics& K = view.intrinsics;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const Vector3d ray_C((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const Vector3d d = (X_WC.linear() * ray_C).normalized();
      const Vector3d o = X_WC.translation() - centre;
      const double b = o.dot(d);
      const double disc = b * b - (o.squaredNorm() - radius * radius);
      if (disc < 0.0) {
        view.depth.push_back(0.0f);
        continue;
      }
      const double t = -b - std::sqrt(disc);                          // along the unit ray
      view.depth.push_back(static_cast<float>(t * ray_C.z() / ray_C.norm()));  // z in C
    }
  }
  return view;
}

TEST(DepthImage, TiltedPlaneBackProjectsOntoThePlane) {
  const Eigen::Isometry3d X_WC = look_at(Vector3d(0.3, -0.2, 0.5), Vector3d(0.0, 0.0, 0.0));
  // Plane n_C . p_C = d in C, tilted.
  const Vector3d n_C = Vector3d(0.2, -0.3, 1.0).normalized();
  const double d = 0.6;
  DepthView view;
  view.width = 40;
  view.height = 30;
  view.intrinsics = test_intrinsics();
  view.X_WC = X_WC;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const Vector3d ray((u - view.intrinsics.cx) / view.intrinsics.fx, (v - view.intrinsics.cy) / view.intrinsics.fy,
                         1.0);
      view.depth.push_back(static_cast<float>(d / n_C.dot(ray)));  // ray has z = 1: t = z
    }
  }
  const PointCloud cloud = back_project_depth({view}, std::nullopt);
  ASSERT_EQ(cloud.points.size(), 1200u);
  ASSERT_EQ(cloud.viewpoints.size(), 1u);
  EXPECT_TRUE(cloud.viewpoints[0].isApprox(X_WC.translation()));
  const Vector3d n_W = X_WC.linear() * n_C;
  const double d_W = d + n_W.dot(X_WC.translation());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    EXPECT_NEAR(n_W.dot(cloud.points[i]), d_W, 1e-6);  // float depth: ~1e-7 relative
    EXPECT_EQ(cloud.view_of_point[i], 0);
  }
  // Pixel (0, 0) sits on the ray through (-cx / fx, -cy / fy, 1) from the camera.
  const Vector3d ray0 = X_WC.linear() * Vector3d(-view.intrinsics.cx / view.intrinsics.fx,
                                                 -view.intrinsics.cy / view.intrinsics.fy, 1.0);
  const Vector3d p0 = cloud.points[0] - X_WC.translation();
  EXPECT_LT(p0.normalized().cross(ray0.normalized()).norm(), 1e-6);
}

TEST(DepthImage, SphereBackProjectsOntoTheSphereWithMaskAndCrop) {
  const Vector3d centre(0.05, 0.02, 0.1);
  const double radius = 0.04;
  const Eigen::Isometry3d X_WC = look_at(centre + Vector3d(0.35, 0.1, 0.2), centre);
  DepthView view = render_sphere(X_WC, centre, radius);
  view.depth[5] = std::numeric_limits<float>::quiet_NaN();  // no return
  view.depth[6] = std::numeric_limits<float>::infinity();   // no return
  const PointCloud cloud = back_project_depth({view}, std::nullopt);
  ASSERT_GT(cloud.points.size(), 2000u);
  for (const Vector3d& p : cloud.points) EXPECT_NEAR((p - centre).norm(), radius, 2e-6);
  // Mask out the left half of the image.
  view.mask.assign(view.depth.size(), 1);
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width / 2; ++u) view.mask[static_cast<std::size_t>(v * view.width + u)] = 0;
  }
  const PointCloud masked = back_project_depth({view}, std::nullopt);
  EXPECT_LT(masked.points.size(), 0.6 * cloud.points.size());
  EXPECT_GT(masked.points.size(), 0.4 * cloud.points.size());
  view.mask.clear();
  // Crop: only the points above the centre.
  const AxisAlignedBox crop{centre - Vector3d(1, 1, 0), centre + Vector3d::Constant(1)};
  const PointCloud cropped = back_project_depth({view}, crop);
  ASSERT_GT(cropped.points.size(), 0u);
  EXPECT_LT(cropped.points.size(), cloud.points.size());
  for (const Vector3d& p : cropped.points) EXPECT_GE(p.z(), centre.z());
}

TEST(DepthImage, TwoViewsOfASphereReconstructTheSphere) {
  const Vector3d centre(0.0, 0.0, 0.05);
  const double radius = 0.04;
  const DepthView front = render_sphere(look_at(centre + Vector3d(0.4, 0.0, 0.15), centre), centre, radius);
  const DepthView back = render_sphere(look_at(centre + Vector3d(-0.4, 0.05, 0.15), centre), centre, radius);
  const PointCloud cloud = back_project_depth({front, back}, std::nullopt);
  ASSERT_EQ(cloud.viewpoints.size(), 2u);
  PointCloudOptions options;
  options.grid_resolution = 48;
  const auto model = ObjectModel::from_point_cloud(cloud, options);
  EXPECT_TRUE(model->report().watertight);
  ASSERT_TRUE(model->point_cloud_report() != nullptr);
  const double cell = model->point_cloud_report()->grid_cell;
  EXPECT_LT(model->point_cloud_report()->distance_p95, 0.4 * cell);
  // Points on the sphere that a camera saw (facing it by more than 30 degrees).
  int checked = 0;
  for (const DepthView* view : {&front, &back}) {
    const Vector3d to_camera = (view->X_WC.translation() - centre).normalized();
    for (int a = 0; a < 40; ++a) {
      const double angle = 0.15 * a;
      Vector3d u = (to_camera + 0.6 * Vector3d(std::cos(angle), std::sin(angle), 0.3 * std::cos(3 * angle))).normalized();
      if (u.dot(to_camera) < 0.5) continue;
      ++checked;
      EXPECT_LT(std::abs(model->signed_distance(centre + radius * u)), 0.5 * cell);
    }
  }
  EXPECT_GT(checked, 40);
  // Both cameras look down ~20 degrees: the underside is unseen and closed by a flatter
  // membrane (13 mm inside the true sphere at its lowest point), so the centre is nearer the
  // surface than the radius.
  EXPECT_LT(model->signed_distance(centre), -0.5 * radius);
}

TEST(DepthImage, BadInputNamesTheViewAndTheField) {
  const Vector3d centre(0.0, 0.0, 0.0);
  const DepthView good = render_sphere(look_at(Vector3d(0.4, 0.0, 0.0), centre), centre, 0.04);
  auto expect_error = [](const std::vector<DepthView>& views, const std::optional<AxisAlignedBox>& crop,
                         const std::string& needle) {
    try {
      back_project_depth(views, crop);
      ADD_FAILURE() << "no error; expected one containing '" << needle << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  expect_error({}, std::nullopt, "views is empty");
  DepthView negative = good;
  negative.depth[100] = -0.5f;
  expect_error({good, negative}, std::nullopt, "views[1].depth[100]");
  DepthView far = good;
  far.depth[7] = 1000.0f;
  expect_error({far}, std::nullopt, "beyond 100 m");
  DepthView short_depth = good;
  short_depth.depth.pop_back();
  expect_error({short_depth}, std::nullopt, "views[0].depth has");
  DepthView bad_mask = good;
  bad_mask.mask.assign(3, 1);
  expect_error({bad_mask}, std::nullopt, "views[0].mask has 3");
  DepthView bad_fx = good;
  bad_fx.intrinsics.fx = 0.0;
  expect_error({bad_fx}, std::nullopt, "views[0].intrinsics");
  DepthView bad_size = good;
  bad_size.width = 100000;
  expect_error({bad_size}, std::nullopt, "image size");
  DepthView sheared = good;
  sheared.X_WC.linear()(0, 1) += 0.1;
  expect_error({sheared}, std::nullopt, "views[0].X_WC");
  expect_error(std::vector<DepthView>(17, good), std::nullopt, "more than 16");
  expect_error({good}, AxisAlignedBox{Vector3d::Ones(), Vector3d::Zero()}, "crop box");
  // Everything cropped away: an empty cloud, which the model build names.
  const PointCloud empty = back_project_depth({good}, AxisAlignedBox{Vector3d::Constant(5), Vector3d::Constant(6)});
  EXPECT_TRUE(empty.points.empty());
  EXPECT_THROW(ObjectModel::from_point_cloud(empty), InputError);
  // More valid pixels than the point limit: refused while projecting, naming the limit.
  const std::size_t valid = back_project_depth({good}, std::nullopt).points.size();
  ASSERT_GT(valid, 10u);
  EXPECT_EQ(back_project_depth({good}, std::nullopt, "depth", valid).points.size(), valid);
  try {
    back_project_depth({good}, std::nullopt, "depth", valid - 1);
    ADD_FAILURE() << "no error past the point limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than " + std::to_string(valid - 1) + " valid pixels"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace frogger
