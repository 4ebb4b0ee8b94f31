#pragma once
// `frogger simulate <result.json>`: the MuJoCo physics check (shaky pickup + six-gravity
// test) of the grasps a `frogger refine --json` run saved.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Registers the subcommand; exit status 0 ok, 2 bad input (in `exit_status`).
void add_simulate_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
