// The offscreen renderer: a tiled PNG of the expected size, not blank, with the object and
// the contact markers visible (their colours appear), written and read back.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "robot/builtin_robots.hpp"
#include "sim/grasp_renderer.hpp"

namespace frogger {
namespace {

TEST(GraspRenderer, TiledViewsWithMarkersAsPng) {
  SimSceneSpec spec;
  spec.robot = load_builtin_robot("allegro_rh");
  spec.object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  spec.object_geometry = object_collision_geometry(*spec.object);
  spec.q = spec.robot->nominal_q();
  spec.q.head<3>() = Eigen::Vector3d(-0.12, 0.0, -0.05);
  spec.offscreen_width = 160;
  spec.offscreen_height = 120;
  const SimScene scene(spec);
  MjDataPtr data = scene.make_data();
  RenderOptions options;
  options.view_width = 160;
  options.view_height = 120;
  options.columns = 2;  // four views → 2 × 2
  // The marker on the side of the sphere away from the palm (the palm hides (-0.04, 0, 0) in
  // every view), larger than the default so that it covers more than a few pixels at 160 × 120.
  options.contact_radius_m = 0.008;
  Eigen::Matrix3Xd points(3, 1), normals(3, 1);
  points.col(0) = Eigen::Vector3d(0.04, 0.0, 0.0);
  normals.col(0) = Eigen::Vector3d(-1.0, 0.0, 0.0);
  const RgbImage image = render_grasp(scene, *data, points, normals, options);
  // The same scene without markers: the fingertip sites are red too, so the marker's own pixels
  // are the difference.
  const RgbImage bare = render_grasp(scene, *data, Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0), options);
  int bare_red = 0;
  for (size_t i = 0; i + 2 < bare.rgb.size(); i += 3) {
    if (bare.rgb[i] > 150 && bare.rgb[i + 1] < 60 && bare.rgb[i + 2] < 60) ++bare_red;
  }
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  int orange = 0, red = 0;
  std::set<int> colours;
  for (size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    const int r = image.rgb[i], g = image.rgb[i + 1], b = image.rgb[i + 2];
    if (r > 150 && g > 60 && g < 170 && b < 90) ++orange;  // the object
    if (r > 150 && g < 60 && b < 60) ++red;                 // contact marker
    colours.insert((r << 16) | (g << 8) | b);
  }
  EXPECT_GT(orange, 500);
  EXPECT_GT(red - bare_red, 10);  // the contact marker itself
  EXPECT_GT(colours.size(), 200u);  // shaded geometry, not a flat fill

  const std::filesystem::path path = std::filesystem::temp_directory_path() / "frogger_test_render.png";
  write_png(image, path);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  ASSERT_NE(file, nullptr);
  unsigned char header[24];
  ASSERT_EQ(std::fread(header, 1, sizeof header, file), sizeof header);
  std::fclose(file);
  const unsigned char signature[8] = {0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A};
  EXPECT_TRUE(std::equal(signature, signature + 8, header));
  // IHDR: width and height, big-endian, at bytes 16 and 20.
  EXPECT_EQ((header[16] << 24) | (header[17] << 16) | (header[18] << 8) | header[19], 320);
  EXPECT_EQ((header[20] << 24) | (header[21] << 16) | (header[22] << 8) | header[23], 240);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace frogger
