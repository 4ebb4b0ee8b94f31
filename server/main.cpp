// frogger-server: the grasp server's executable. Parses the configuration, starts the server,
// prints "frogger-server listening on HOST:PORT" on stdout (scripts and tests read the real port
// from it when --address asks for port 0), then waits for SIGTERM or SIGINT, drains in-flight
// work and exits 0.

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include <pthread.h>

#include "engine_candidate_solver.hpp"
#include "grasp_server.hpp"
#include "server_config.hpp"

int main(int argc, char** argv) {
  using namespace frogger::server;

  std::optional<std::string> env_token;
  if (const char* token = std::getenv("FROGGER_AUTH_TOKEN")) env_token = token;
  CommandLineResult parsed = parse_command_line(argc, argv, env_token);
  if (auto* exit_request = std::get_if<CommandLineExit>(&parsed)) {
    (exit_request->exit_code == 0 ? std::cout : std::cerr) << exit_request->text;
    return exit_request->exit_code;
  }
  const ServerConfig& config = std::get<ServerConfig>(parsed);

  // Block the stop signals in every thread (threads inherit the mask), so that only the sigwait
  // below receives them, at a point where shutting down is safe.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  GraspServer server(config, std::make_shared<EngineCandidateSolver>());
  try {
    server.start();
  } catch (const std::exception& error) {
    server.logger()->critical("cannot start: {}", error.what());
    return 1;
  }
  std::cout << "frogger-server listening on " << server.target() << std::endl;

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server.logger()->info("received {}, stopping", signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
  server.shutdown(std::chrono::milliseconds(static_cast<long long>(config.drain_timeout_s * 1000)));
  return 0;
}
