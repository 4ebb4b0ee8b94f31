#include "models_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "common/error.hpp"
#include "remote_connection.hpp"
#include "remote_models.hpp"

namespace frogger::cli {
namespace {

struct ModelsOptions {
  RemoteConnection connection;
  std::string robot_id;
  std::string object_id;
  std::string json_path;
};

std::string mebibytes(std::uint64_t bytes) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return out.str();
}

void print_list(const v1::ListModelsResponse& models, std::ostream& out) {
  out << models.robots_size() << " robot(s):\n";
  for (const v1::RobotInfo& robot : models.robots()) {
    out << "  " << std::left << std::setw(24) << robot.robot_id() << " " << std::setw(22) << robot.name() << " nq "
        << std::setw(3) << robot.coordinate_names_size() << " fingertips " << robot.fingertips_size()
        << (robot.floating_base() ? "  floating" : "  fixed base") << (robot.builtin() ? "  built-in" : "") << "  "
        << mebibytes(robot.memory_bytes()) << "\n";
  }
  out << models.objects_size() << " object(s):\n";
  for (const v1::ObjectInfo& object : models.objects()) {
    out << "  " << std::left << std::setw(24) << object.object_id() << " " << std::setw(22) << object.name()
        << (object.builtin() ? " built-in" : " registered") << "  " << mebibytes(object.memory_bytes());
    if (object.convex_pieces() > 0) out << "  " << object.convex_pieces() << " convex pieces";
    out << "\n";
  }
  out << "cache: " << mebibytes(models.cache_bytes()) << " of " << mebibytes(models.cache_budget_bytes())
      << " (registered models)\n";
}

int run_models(const ModelsOptions& o) {
  return remote_exit_status("models", [&] {
    require(o.robot_id.empty() || o.object_id.empty(), "--robot, --object: give at most one");
    Client client(client_options(o.connection));
    nlohmann::json document;
    if (!o.robot_id.empty()) {
      document = message_json(client.get_robot(o.robot_id));
      std::cout << document.dump(2) << "\n";
    } else if (!o.object_id.empty()) {
      document = message_json(client.get_object(o.object_id));
      std::cout << document.dump(2) << "\n";
    } else {
      const v1::ListModelsResponse models = client.list_models();
      print_list(models, std::cout);
      document = message_json(models);
    }
    write_json_if_asked(document, o.json_path);
    return 0;
  });
}

}  // namespace

void add_models_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<ModelsOptions>();
  CLI::App* command = app.add_subcommand(
      "models", "List the robots and objects a frogger server has cached, or show one (--robot / --object)");
  add_remote_options(*command, o->connection);
  command->add_option("--robot", o->robot_id, "Show this robot in full (a built-in name or an id)");
  command->add_option("--object", o->object_id, "Show this object in full (a built-in name or an id)");
  command->add_option("--json", o->json_path, "Also write the answer to this JSON file (proto field names)");
  command->callback([o, &exit_status] { exit_status = run_models(*o); });
}

}  // namespace frogger::cli
