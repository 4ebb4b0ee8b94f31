#include "sim/grasp_renderer.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "sim/offscreen_gl_context.hpp"

namespace frogger {
namespace {

// MuJoCo's visualization state for one scene; freed in reverse order of creation.
class MjRenderState {
 public:
  explicit MjRenderState(const mjModel& model) {
    mjv_defaultScene(&scene);
    mjv_makeScene(&model, &scene, 4000);
    mjv_defaultOption(&option);
    mjv_defaultCamera(&camera);
    mjr_defaultContext(&context);
    mjr_makeContext(&model, &context, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    if (context.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&context);
      mjv_freeScene(&scene);
      throw std::runtime_error("render: MuJoCo has no offscreen framebuffer in this OpenGL context");
    }
  }
  ~MjRenderState() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }
  MjRenderState(const MjRenderState&) = delete;
  MjRenderState& operator=(const MjRenderState&) = delete;

  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
};

void add_marker(mjvScene& scene, int type, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double size,
                const float rgba[4]) {
  if (scene.ngeom >= scene.maxgeom) return;
  mjvGeom* geom = scene.geoms + scene.ngeom++;
  const mjtNum zero[3] = {0, 0, 0};
  const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (type == mjGEOM_SPHERE) {
    const mjtNum radius[3] = {size, size, size};
    const mjtNum pos[3] = {a.x(), a.y(), a.z()};
    mjv_initGeom(geom, mjGEOM_SPHERE, radius, pos, identity, rgba);
  } else {
    mjv_initGeom(geom, type, zero, zero, identity, rgba);
    mjv_makeConnector(geom, type, size, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  }
  geom->category = mjCAT_DECOR;
}

}  // namespace

RgbImage render_grasp(const SimScene& scene, const mjData& data, const Eigen::Matrix3Xd& contact_points_W,
                      const Eigen::Matrix3Xd& contact_normals_W, const RenderOptions& options) {
  require(!options.views.empty(), "RenderOptions.views: give at least one view");
  require(options.columns >= 1, "RenderOptions.columns: must be >= 1");
  require(options.view_width >= 16 && options.view_height >= 16, "RenderOptions.view_width/height: must be >= 16");
  const mjModel& model = scene.model();
  require(options.view_width <= model.vis.global.offwidth && options.view_height <= model.vis.global.offheight,
          "RenderOptions.view_width/height: larger than the scene's offscreen buffer (SimSceneSpec.offscreen_*)");
  require(contact_points_W.cols() == contact_normals_W.cols(), "render_grasp: as many contact normals as points");

  const OffscreenGlContext gl(options.view_width, options.view_height);
  MjRenderState state(model);
  MjDataPtr frame(mj_makeData(&model));
  mj_copyData(frame.get(), &model, &data);
  mj_forward(&model, frame.get());

  // Look at the object; stand back far enough to see the whole hand around it.
  const SimSceneSpec& spec = scene.spec();
  const AxisAlignedBox& box = spec.object->bounding_box();
  const Eigen::Vector3d center_O = 0.5 * (box.lower + box.upper);
  const Eigen::Vector3d object_W = scene.object_pose(*frame) * center_O;
  const Eigen::Vector3d palm_W = scene.palm_pose(*frame) * spec.robot->palm().p_LO;
  // Between the object and the palm, so that both are in the picture.
  const Eigen::Vector3d center_W = 0.5 * (object_W + palm_W);
  const double extent = std::max(0.5 * (box.upper - box.lower).norm(), 0.06) + 0.5 * (object_W - palm_W).norm();
  for (int i = 0; i < 3; ++i) state.camera.lookat[i] = center_W[i];
  state.camera.type = mjCAMERA_FREE;
  state.camera.distance = 2.4 * extent + 0.08;

  const int n_views = static_cast<int>(options.views.size());
  const int columns = std::min(options.columns, n_views);
  const int rows = (n_views + columns - 1) / columns;
  RgbImage image;
  image.width = columns * options.view_width;
  image.height = rows * options.view_height;
  image.rgb.assign(static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3, 255);
  std::vector<unsigned char> view(static_cast<size_t>(options.view_width) * static_cast<size_t>(options.view_height) * 3);
  const mjrRect viewport = {0, 0, options.view_width, options.view_height};
  const float red[4] = {0.9f, 0.1f, 0.1f, 1.0f};
  const float green[4] = {0.1f, 0.8f, 0.2f, 1.0f};
  for (int v = 0; v < n_views; ++v) {
    state.camera.azimuth = options.views[static_cast<size_t>(v)].azimuth_deg;
    state.camera.elevation = options.views[static_cast<size_t>(v)].elevation_deg;
    mjv_updateScene(&model, frame.get(), &state.option, nullptr, &state.camera, mjCAT_ALL, &state.scene);
    for (Eigen::Index k = 0; k < contact_points_W.cols(); ++k) {
      const Eigen::Vector3d p = contact_points_W.col(k);
      const Eigen::Vector3d n = contact_normals_W.col(k).normalized();
      add_marker(state.scene, mjGEOM_SPHERE, p, p, options.contact_radius_m, red);
      // The arrow ends at the contact, pointing along the inward normal (the force direction).
      add_marker(state.scene, mjGEOM_ARROW, p - options.normal_length_m * n, p, 0.0025, green);
    }
    mjr_render(viewport, &state.scene, &state.context);
    mjr_readPixels(view.data(), nullptr, viewport, &state.context);
    // OpenGL rows run bottom to top; the image's top to bottom.
    const int x0 = (v % columns) * options.view_width;
    const int y0 = (v / columns) * options.view_height;
    for (int y = 0; y < options.view_height; ++y) {
      const unsigned char* src = view.data() + static_cast<size_t>(options.view_height - 1 - y) * static_cast<size_t>(options.view_width) * 3;
      unsigned char* dst = image.rgb.data() + (static_cast<size_t>(y0 + y) * static_cast<size_t>(image.width) + static_cast<size_t>(x0)) * 3;
      std::copy(src, src + static_cast<size_t>(options.view_width) * 3, dst);
    }
  }
  return image;
}

namespace {

// libpng's output callback: appends to the std::string behind png_get_io_ptr. An allocation
// failure must not unwind through libpng's C frames: it becomes a png_error (longjmp).
void append_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  try {
    out->append(reinterpret_cast<const char*>(data), length);
  } catch (...) {
    png_error(png, "out of memory");
  }
}

void flush_nothing(png_structp) {}

}  // namespace

std::string encode_png(const RgbImage& image) {
  require(image.width > 0 && image.height > 0 &&
              image.rgb.size() == static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3,
          "encode_png: the image is empty or inconsistent");
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("encode_png: libpng failed");
  }
  png_set_write_fn(png, &out, append_png_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + static_cast<size_t>(y) * static_cast<size_t>(image.width) * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  const std::string bytes = encode_png(image);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  require(file != nullptr, "--png: cannot open '" + path.string() + "' for writing");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const bool closed = std::fclose(file) == 0;
  require(written && closed, "--png: writing '" + path.string() + "' failed");
}

}  // namespace frogger
