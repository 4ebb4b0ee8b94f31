#pragma once
// `frogger robots`: a readable kinematic summary of robot models.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Registers the `robots` subcommand on `app`. It runs from CLI11's parse callback and
/// stores its exit status (0 ok, 2 bad input) in `exit_status`, which must outlive the parse.
void add_robots_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
