#pragma once
// `frogger evaluate GRASPS.json`: the independent check (GraspValidator: limits, |s| at the
// contacts, exact signed distances, m·l*, ε) of saved grasps without refining them — in-process,
// or on a frogger server's Evaluate RPC with --server HOST:PORT. Reads what `frogger refine
// --json` writes (local or remote); the robot and object default to the file's.
//
//   frogger evaluate out.json
//   frogger evaluate out.json --server 127.0.0.1:50051 --json checked.json
//
// Exit status 0 when it ran (whether or not the grasps are feasible), 1 for a server error,
// 2 for bad input.

#include <CLI/CLI.hpp>

namespace frogger::cli {

void add_evaluate_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
