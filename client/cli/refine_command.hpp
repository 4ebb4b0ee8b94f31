#pragma once
// `frogger refine` and `frogger generate`: n trials of the paper's sample → refine loop
// (generate_trials) in-process, a readable table, a summary line and an optional JSON report.
// With --server HOST:PORT they run remotely (remote_refine_command.hpp): refine sends n locally
// sampled candidates as one Refine batch, generate asks the Generate RPC for n feasible grasps.
//
//   frogger refine --robot allegro_rh --object sphere:0.04 --n 10 --seed 0 --json out.json
//   frogger refine --server 127.0.0.1:50051 --robot allegro_rh --object box --n 64
//
// Exit status 0 when it ran (whether or not grasps were found), 2 for bad input.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Registers the `refine` and `generate` subcommands on `app`. It runs from CLI11's parse callback and stores
/// its exit status in `exit_status`, which must outlive the parse.
void add_refine_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
