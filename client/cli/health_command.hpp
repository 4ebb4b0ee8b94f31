#pragma once
// `frogger health --server HOST:PORT`: the standard gRPC health check of a frogger server.
// Exit status 0 when it answers SERVING, 1 otherwise (not serving, unreachable, refused).

#include <CLI/CLI.hpp>

namespace frogger::cli {

void add_health_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
