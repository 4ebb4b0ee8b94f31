#include "render_command.hpp"

#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "grasp_file.hpp"
#ifdef FROGGER_WITH_RENDER
#include "sim/grasp_gltf_export.hpp"
#include "sim/grasp_renderer.hpp"
#include "sim_support.hpp"
#endif
#ifdef FROGGER_REMOTE_MODE
#include "grasp_setting.hpp"
#include "object_spec.hpp"
#include "remote_connection.hpp"
#include "remote_models.hpp"
#include "robot_spec.hpp"
#endif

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
#ifdef FROGGER_REMOTE_MODE
  RemoteConnection connection;  ///< --server given: drawn by the server's Render RPC
#endif
};

// `--trial`, or by default the first feasible trial, else the first one.
const SavedGrasp& chosen_grasp(const std::vector<SavedGrasp>& grasps, int trial, const std::string& path) {
  require(!grasps.empty(), path + ": no trial");
  for (const SavedGrasp& g : grasps) {
    if (trial >= 0 ? g.index == trial : g.feasible) return g;
  }
  require(trial < 0, "--trial: no trial " + std::to_string(trial) + " in " + path);
  return grasps.front();
}

#ifdef FROGGER_WITH_RENDER
int render_locally(const RenderCommandOptions& o) {
  const SavedResults saved = load_saved_results(o.results_path, o.robot);
  const SavedGrasp& grasp = chosen_grasp(saved.grasps, o.trial, o.results_path);
  SimSceneSpec spec = grasp_scene_spec(saved.robot, saved.object,
                                       sim_object_geometry(saved.object_spec, *saved.object, saved.scale),
                                       saved.X_WO, grasp.q, grasp.R_ref, SimOptions{});
  spec.offscreen_width = o.width;
  spec.offscreen_height = o.height;
  const SimScene scene(spec);
  MjDataPtr data = scene.make_data();
  if (o.squeezed) squeeze_and_settle(scene, *data);
  const Eigen::Isometry3d X_WO = o.squeezed ? scene.object_pose(*data) : saved.X_WO;
  const Eigen::Matrix3Xd points_W = X_WO * grasp.contact_points_O;
  const Eigen::Matrix3Xd normals_W = X_WO.linear() * grasp.contact_normals_O;
  RenderOptions options;
  options.view_width = o.width;
  options.view_height = o.height;
  options.columns = o.columns;
  require(!o.png_path.empty() || !o.glb_path.empty(), "--png / --glb: give at least one output");
  if (!o.png_path.empty()) write_png(render_grasp(scene, *data, points_W, normals_W, options), o.png_path);
  if (!o.glb_path.empty()) {
    export_grasp_gltf(*saved.robot, grasp.q, grasp.R_ref, *saved.object, saved.X_WO, points_W, o.glb_path);
    std::cout << "wrote " << o.glb_path << "\n";
  }
  std::cout << "frogger render: trial " << grasp.index << " (" << (grasp.feasible ? "feasible" : "infeasible")
            << ") of " << saved.robot->name() << " on " << saved.object->name() << ", " << options.views.size()
            << " views" << (o.png_path.empty() ? "" : "; wrote " + o.png_path) << "\n";
  return 0;
}
#endif

#ifdef FROGGER_REMOTE_MODE
// The server draws it (Render RPC): the same picture without MuJoCo or OpenGL here.
int render_remotely(const RenderCommandOptions& o) {
  require(!o.png_path.empty(), "--png: required with --server (the server sends a PNG)");
  require(o.glb_path.empty(), "--glb: not available with --server (the glTF export runs in-process)");
  const GraspFile file = read_grasp_file(o.results_path);
  const std::string robot_spec = o.robot.empty() ? file.robot : o.robot;
  require(!robot_spec.empty(), "--robot: the grasp file names no robot; give one");
  require(!file.object_spec.empty(), o.results_path + ": names no object (object_spec)");
  const SavedGrasp& grasp = chosen_grasp(file.grasps, o.trial, o.results_path);
  const RobotModelPtr robot = load_robot_spec(robot_spec, "--robot");
  require(grasp.q.size() == robot->nq(), o.results_path + ": grasp " + std::to_string(grasp.index) + " has " +
                                             std::to_string(grasp.q.size()) + " coordinates, robot '" +
                                             robot->name() + "' has " + std::to_string(robot->nq()));
  // The object pose and the table of the setting the grasps were refined in, as evaluate uses.
  const GraspSetting setting = make_grasp_setting(robot, load_object_spec(file.object_spec, file.scale, "--object"),
                                                  saved_refine_options(file, file.method));
  Client client(client_options(o.connection));
  v1::RenderRequest request;
  request.set_robot_id(remote_robot_id(client, robot_spec));
  request.set_object_id(remote_object_id(client, file.object_spec, file.scale));
  fill_pose(setting.scene->X_WO(), request.mutable_object_pose());
  fill_refine_options(setting.scene->options(), setting.on_table, request.mutable_options());
  const std::vector<double> q = canonical_q(*robot, grasp.q, grasp.R_ref);
  request.mutable_grasp()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
  request.set_view_width(static_cast<std::uint32_t>(o.width));
  request.set_view_height(static_cast<std::uint32_t>(o.height));
  request.set_columns(static_cast<std::uint32_t>(o.columns));
  request.set_squeezed(o.squeezed);
  const v1::RenderResponse picture = client.render(request);
  std::ofstream out(o.png_path, std::ios::binary);
  require(static_cast<bool>(out), "--png: cannot write '" + o.png_path + "'");
  out.write(picture.png().data(), static_cast<std::streamsize>(picture.png().size()));
  require(static_cast<bool>(out.flush()), "--png: cannot write '" + o.png_path + "'");
  std::cout << "frogger render: trial " << grasp.index << " (" << (picture.grasp().feasible() ? "feasible" : "infeasible")
            << " on the server) of " << robot_spec << " on " << file.object_spec << ", drawn by "
            << o.connection.server << " (" << picture.width() << " x " << picture.height() << " px); wrote "
            << o.png_path << "\n";
  return 0;
}
#endif

int run_render(const RenderCommandOptions& o) {
  try {
#ifdef FROGGER_REMOTE_MODE
    if (!o.connection.server.empty()) return render_remotely(o);
#endif
#ifdef FROGGER_WITH_RENDER
    return render_locally(o);
#else
    throw InputError("--server: this frogger was built without MuJoCo and OSMesa, so only a server can draw "
                     "(give --server HOST:PORT)");
#endif
#ifdef FROGGER_REMOTE_MODE
  } catch (const ClientError& e) {
    std::cerr << "frogger render: server error: " << e.what() << "\n";
    return 1;
#endif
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
  CLI::App* command = app.add_subcommand(
      "render", "Picture of a saved grasp (offscreen, several viewpoints); --server: drawn by a frogger server");
  command->add_option("results", o->results_path, "JSON written by `frogger refine --json`")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--png", o->png_path, "Write the picture here (PNG)");
  command->add_option("--glb", o->glb_path, "Also export the grasp as a glTF scene (.glb binary or .gltf; in-process only)");
  command->add_option("--robot", o->robot, "Robot to use instead of the one recorded");
  command->add_option("--trial", o->trial, "Trial to draw (default: the first feasible)")->check(CLI::NonNegativeNumber);
  command->add_option("--width", o->width, "Pixels per view")->check(CLI::Range(16, 4096))->capture_default_str();
  command->add_option("--height", o->height, "Pixels per view")->check(CLI::Range(16, 4096))->capture_default_str();
  command->add_option("--columns", o->columns, "Views per row")->check(CLI::Range(1, 4))->capture_default_str();
  command->add_flag("--squeezed", o->squeezed, "Draw the grasp after the simulated squeeze and settle");
#ifdef FROGGER_REMOTE_MODE
  add_remote_options(*command, o->connection, /*server_optional=*/true);
#endif
  command->callback([o, &exit_status] { exit_status = run_render(*o); });
}

}  // namespace frogger::cli
