#pragma once
// Pictures of a grasp: the MuJoCo scene (hand, object, table) from several viewpoints tiled
// into one image, with the contact points (red spheres) and inward contact normals (arrows
// pointing into the object). Offscreen (OSMesa): no display needed.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/sim_scene.hpp"

namespace frogger {

struct ViewAngles {
  double azimuth_deg = 0.0;
  double elevation_deg = -20.0;
};

struct RenderOptions {
  int view_width = 480;  ///< pixels per view
  int view_height = 360;
  int columns = 2;  ///< views per row of the tiled image
  /// Around the object; default: four views 90° apart plus elevation variety.
  std::vector<ViewAngles> views = {{45.0, -25.0}, {135.0, -25.0}, {225.0, -25.0}, {-45.0, -70.0}};
  double normal_length_m = 0.03;
  double contact_radius_m = 0.004;
};

/// 8-bit RGB, rows top to bottom.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

/// Renders `data`'s state of `scene` (whose spec must have offscreen size ≥ the view size).
/// `contact_points_W` / `contact_normals_W` (3 × n, may be empty) are drawn on top.
/// InputError for bad options; std::runtime_error when no OpenGL context can be made.
RgbImage render_grasp(const SimScene& scene, const mjData& data, const Eigen::Matrix3Xd& contact_points_W,
                      const Eigen::Matrix3Xd& contact_normals_W, const RenderOptions& options = {});

/// The image as the bytes of an 8-bit RGB PNG file (in memory). InputError for an empty image.
std::string encode_png(const RgbImage& image);

/// Writes the image as an 8-bit RGB PNG; InputError naming the path when it cannot.
void write_png(const RgbImage& image, const std::filesystem::path& path);

}  // namespace frogger
