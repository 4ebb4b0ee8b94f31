#include "render_command.hpp"

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "sim/grasp_gltf_export.hpp"
#include "sim/grasp_renderer.hpp"
#include "sim_support.hpp"

namespace frogger::cli {
namespace {

struct RenderCommandOptions {
  std::string results_path;
  std::string png_path;
  std::string glb_path;
  std::string robot;
  int trial = -1;
  int width = 480;
  int height = 360;
  int columns = 2;
  bool squeezed = false;
};

int run_render(const RenderCommandOptions& o) {
  try {
    const SavedResults saved = load_saved_results(o.results_path, o.robot);
    require(!saved.grasps.empty(), o.results_path + ": no trial");
    // Default: the first feasible trial, else trial 0.
    const SavedGrasp* grasp = nullptr;
    for (const SavedGrasp& g : saved.grasps) {
      if (o.trial >= 0 ? g.index == o.trial : g.feasible) {
        grasp = &g;
        break;
      }
    }
    if (grasp == nullptr && o.trial < 0) grasp = &saved.grasps.front();
    require(grasp != nullptr, "--trial: no trial " + std::to_string(o.trial) + " in " + o.results_path);
    SimSceneSpec spec = grasp_scene_spec(saved.robot, saved.object,
                                         sim_object_geometry(saved.object_spec, *saved.object, saved.scale),
                                         saved.X_WO, grasp->q, grasp->R_ref, SimOptions{});
    spec.offscreen_width = o.width;
    spec.offscreen_height = o.height;
    const SimScene scene(spec);
    MjDataPtr data = scene.make_data();
    if (o.squeezed) squeeze_and_settle(scene, *data);
    const Eigen::Isometry3d X_WO = o.squeezed ? scene.object_pose(*data) : saved.X_WO;
    const Eigen::Matrix3Xd points_W = X_WO * grasp->contact_points_O;
    const Eigen::Matrix3Xd normals_W = X_WO.linear() * grasp->contact_normals_O;
    RenderOptions options;
    options.view_width = o.width;
    options.view_height = o.height;
    options.columns = o.columns;
    require(!o.png_path.empty() || !o.glb_path.empty(), "--png / --glb: give at least one output");
    if (!o.png_path.empty()) write_png(render_grasp(scene, *data, points_W, normals_W, options), o.png_path);
    if (!o.glb_path.empty()) {
      export_grasp_gltf(*saved.robot, grasp->q, grasp->R_ref, *saved.object, saved.X_WO, points_W, o.glb_path);
      std::cout << "wrote " << o.glb_path << "\n";
    }
    std::cout << "frogger render: trial " << grasp->index << " (" << (grasp->feasible ? "feasible" : "infeasible")
              << ") of " << saved.robot->name() << " on " << saved.object->name() << ", " << options.views.size()
              << " views" << (o.png_path.empty() ? "" : "; wrote " + o.png_path) << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "frogger render: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "frogger render: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* command = app.add_subcommand("render", "Picture of a saved grasp (offscreen, several viewpoints)");
  command->add_option("results", o->results_path, "JSON written by `frogger refine --json`")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--png", o->png_path, "Write the picture here (PNG)");
  command->add_option("--glb", o->glb_path, "Also export the grasp as a glTF scene (.glb binary or .gltf)");
  command->add_option("--robot", o->robot, "Robot to use instead of the one recorded");
  command->add_option("--trial", o->trial, "Trial to draw (default: the first feasible)")->check(CLI::NonNegativeNumber);
  command->add_option("--width", o->width, "Pixels per view")->check(CLI::Range(16, 4096))->capture_default_str();
  command->add_option("--height", o->height, "Pixels per view")->check(CLI::Range(16, 4096))->capture_default_str();
  command->add_option("--columns", o->columns, "Views per row")->check(CLI::Range(1, 4))->capture_default_str();
  command->add_flag("--squeezed", o->squeezed, "Draw the grasp after the simulated squeeze and settle");
  command->callback([o, &exit_status] { exit_status = run_render(*o); });
}

}  // namespace frogger::cli
