#include "register_command.hpp"

#include <iostream>
#include <memory>
#include <string>

#include "common/error.hpp"
#include "object_spec.hpp"
#include "remote_connection.hpp"
#include "remote_models.hpp"

namespace frogger::cli {
namespace {

struct RegisterOptions {
  RemoteConnection connection;
  std::string urdf;
  std::string hand;
  std::string object;
  CloudSpec cloud;
  double scale = 1.0;
  std::string json_path;
};

int run_register(const RegisterOptions& o) {
  return remote_exit_status("register", [&] {
    const int given = int(!o.urdf.empty()) + int(!o.object.empty()) + int(!o.cloud.path.empty());
    require(given == 1, "--urdf/--hand, --object, --cloud: give exactly one model to register");
    Client client(client_options(o.connection));
    nlohmann::json document;
    if (!o.urdf.empty()) {
      require(!o.hand.empty(), "--hand: required with --urdf");
      const std::string id = client.register_robot_files(o.urdf, o.hand);
      const v1::RobotInfo info = client.get_robot(id);
      std::cout << "robot " << id << " (" << info.name() << ", nq " << info.coordinate_names_size() << ", "
                << info.fingertips_size() << " fingertips)\n";
      for (const std::string& warning : info.warnings()) std::cout << "  warning: " << warning << "\n";
      document = {{"robot_id", id}, {"robot", message_json(info)}};
    } else {
      v1::ObjectInfo info;
      const std::string id = o.cloud.path.empty() ? remote_object_id(client, o.object, o.scale, &info)
                                                  : remote_cloud_id(client, o.cloud, o.scale, &info);
      std::cout << "object " << id << " (" << info.name() << (info.builtin() ? ", built-in" : "") << ")\n";
      const v1::ObjectReport& report = info.report();
      for (const std::string& warning : report.warnings()) std::cout << "  warning: " << warning << "\n";
      document = {{"object_id", id}, {"object", message_json(info)}};
    }
    write_json_if_asked(document, o.json_path);
    return 0;
  });
}

}  // namespace

void add_register_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RegisterOptions>();
  CLI::App* command = app.add_subcommand(
      "register", "Register a robot (--urdf --hand), an object (--object) or a point cloud (--cloud) on a "
                  "frogger server and print its id");
  add_remote_options(*command, o->connection);
  command->add_option("--urdf", o->urdf, "A URDF file (with --hand; meshes it references are sent too)")
      ->check(CLI::ExistingFile);
  command->add_option("--hand", o->hand, "Its hand spec (.hand.json)")->check(CLI::ExistingFile);
  command->add_option("--object", o->object, "A mesh file (its collisions/ pieces are sent too) or a primitive spec");
  command->add_option("--cloud", o->cloud.path, "A point cloud (.ply or .xyz) the server reconstructs")
      ->check(CLI::ExistingFile);
  command->add_option("--viewpoint", o->cloud.viewpoints, "Camera position X,Y,Z (m) that saw the cloud; repeatable");
  command->add_option("--grid-resolution", o->cloud.grid_resolution,
                      "Reconstruction grid cells along the cloud's longest side (16 to 256; default 64)");
  command->add_option("--scale", o->scale, "Mesh or cloud units to metres (e.g. 0.001 for mm)")->capture_default_str();
  command->add_option("--json", o->json_path, "Also write the id and the server's report to this JSON file");
  command->callback([o, &exit_status] { exit_status = run_register(*o); });
}

}  // namespace frogger::cli
