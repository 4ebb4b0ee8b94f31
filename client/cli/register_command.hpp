#pragma once
// `frogger register --server HOST:PORT` with --urdf U --hand H (RegisterRobot), --object SPEC
// (a mesh file with its collisions/ pieces, or a primitive spec: RegisterObject) or --cloud FILE
// (a point cloud reconstructed on the server): registers the model and prints its id and the
// server's report, so that other tools (Python, grpcurl, a C++ stack) can refer to it by id.
// Content-addressed: registering the same thing again is free and gives the same id.
// Exit status 0, 1 for a server error (the server refused the model), 2 for bad usage.

#include <CLI/CLI.hpp>

namespace frogger::cli {

void add_register_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
