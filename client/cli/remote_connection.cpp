#include "remote_connection.hpp"

#include <cstdlib>
#include <iostream>

#include "common/error.hpp"
#include "trial_json.hpp"

namespace frogger::cli {

void add_remote_options(CLI::App& command, RemoteConnection& connection, bool server_optional) {
  CLI::Option* server = command.add_option(
      "--server", connection.server,
      server_optional ? "run remotely on the frogger-server at HOST:PORT (default: in-process)"
                      : "frogger-server address HOST:PORT");
  if (!server_optional) server->required();
  command.add_option("--token", connection.token,
                     "bearer token (default: $FROGGER_AUTH_TOKEN when set)");
  command.add_option("--connect-timeout", connection.connect_timeout_s,
                     "seconds to wait for the connection")
      ->capture_default_str();
  command.add_option("--timeout", connection.call_timeout_s, "deadline of each call in seconds (0: none)")
      ->capture_default_str();
}

ClientOptions client_options(const RemoteConnection& connection) {
  ClientOptions options;
  options.target = connection.server;
  options.auth_token = connection.token;
  if (options.auth_token.empty()) {
    if (const char* token = std::getenv("FROGGER_AUTH_TOKEN")) options.auth_token = token;
  }
  options.connect_timeout = std::chrono::milliseconds(static_cast<long long>(connection.connect_timeout_s * 1000));
  options.call_timeout = std::chrono::milliseconds(static_cast<long long>(connection.call_timeout_s * 1000));
  return options;
}

int remote_exit_status(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ClientError& e) {
    std::cerr << "frogger " << command << ": server error: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "frogger " << command << ": error: " << e.what() << "\n";
    return 2;
  }
}

void write_json_if_asked(const nlohmann::json& document, const std::string& path) {
  if (path.empty()) return;
  write_json_file(document, path, "--json");
  std::cout << "wrote " << path << "\n";
}

}  // namespace frogger::cli
