#pragma once
// `frogger remote-refine --server HOST:PORT`: samples n initial guesses in-process with the
// heuristic sampler (candidate i drawn with std::mt19937_64(candidate_seed(seed, i))), sends them
// as one Refine batch to a frogger server and prints a summary: feasible count, median m·l*
// (feasible grasps), median time per candidate (server-side solve + check) and throughput
// (candidates per second of wall-clock time, round trip included).
//
//   frogger remote-refine --server 127.0.0.1:50051 --robot allegro_rh --object box --n 64
//
// The robot and object are the server's built-ins of the same names, or registered from files
// (--urdf/--hand, a mesh path or a primitive spec for --object). Exit 0 when the batch ran,
// 1 for a server error, 2 for bad input.

#include <CLI/CLI.hpp>

namespace frogger::cli {

void add_remote_refine_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
