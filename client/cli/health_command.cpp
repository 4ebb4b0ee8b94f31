#include "health_command.hpp"

#include <iostream>
#include <memory>

#include "remote_connection.hpp"

namespace frogger::cli {

void add_health_command(CLI::App& app, int& exit_status) {
  CLI::App* command = app.add_subcommand("health", "check that a frogger server is SERVING (gRPC health)");
  auto connection = std::make_shared<RemoteConnection>();
  auto service = std::make_shared<std::string>();
  add_remote_options(*command, *connection);
  command->add_option("--service", *service, "service name to check (default: the whole server)");
  command->callback([connection, service, &exit_status] {
    try {
      Client client(client_options(*connection));
      const bool serving = client.healthy(*service);
      std::cout << connection->server << ": " << (serving ? "SERVING" : "NOT_SERVING") << "\n";
      exit_status = serving ? 0 : 1;
    } catch (const ClientError& error) {
      std::cerr << "frogger health: " << error.what() << "\n";
      exit_status = 1;
    }
  });
}

}  // namespace frogger::cli
