#pragma once
// `frogger models --server HOST:PORT [--robot ID | --object ID] [--json FILE]`: what a frogger
// server has cached (ListModels), or one model in full (GetRobot / GetObject).
// Exit status 0, 1 for a server error (e.g. NOT_FOUND for an unknown id), 2 for bad usage.

#include <CLI/CLI.hpp>

namespace frogger::cli {

void add_models_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
