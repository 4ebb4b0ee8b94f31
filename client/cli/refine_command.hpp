#pragma once
// `frogger refine` (alias `frogger generate`): n trials of the paper's sample → refine loop
// (generate_trials) in-process, a readable table, a summary line and an optional JSON report.
//
//   frogger refine --robot allegro_rh --object sphere:0.04 --n 10 --seed 0 --json out.json
//
// Exit status 0 when it ran (whether or not grasps were found), 2 for bad input.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Registers the `refine` subcommand on `app`. It runs from CLI11's parse callback and stores
/// its exit status in `exit_status`, which must outlive the parse.
void add_refine_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
