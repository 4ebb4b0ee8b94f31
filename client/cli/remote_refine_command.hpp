#pragma once
// Remote mode of `frogger refine` and `frogger generate` (--server HOST:PORT), also reachable as
// `frogger remote-refine`.
//
//   refine:   samples n initial guesses in-process with the heuristic sampler (candidate i drawn
//             with std::mt19937_64(candidate_seed(seed, i))) and sends them as one Refine batch;
//   generate: asks the server's Generate RPC for n feasible grasps (the server samples and
//             refines until it has them or the time limit passes).
//
//   frogger refine --server 127.0.0.1:50051 --robot allegro_rh --object box --n 64
//   frogger generate --server 127.0.0.1:50051 --robot allegro_rh --object box --n 8
//
// Both print one line per grasp and a summary: feasible count, median m·l* (feasible grasps),
// median time per candidate (server-side solve + check) and throughput (candidates per second
// of wall-clock time, round trip included); --json writes the server's GraspResult messages.
// The robot and object are the server's built-ins of the same names, or registered from files
// (--urdf/--hand, a mesh path or a primitive spec for --object). Exit 0 when the call ran,
// 1 for a server error, 2 for bad input.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "object_spec.hpp"
#include "remote_connection.hpp"

namespace frogger::cli {

enum class RemoteMode { kRefine, kGenerate };

struct RemoteRefineOptions {
  RemoteConnection connection;
  RemoteMode mode = RemoteMode::kRefine;
  std::string robot = "allegro_rh";
  std::string urdf;
  std::string hand;
  std::string object = "box";
  CloudSpec cloud;  ///< path set: the object is this point cloud (registered as one)
  double scale = 1.0;
  int num_candidates = 64;  ///< refine: candidates in the batch; generate: feasible grasps wanted
  std::uint64_t seed = 0;
  std::string method = "frogger";
  double friction_coefficient = 0.0;  ///< 0: the server's default
  double time_limit_s = 0.0;          ///< generate: total limit (0: the server's default)
  int max_evaluations = 0;            ///< 0: the server's default
  /// generate: RefineOptions.max_solves_per_trial (0: only the time limit stops a trial). A
  /// remote refine makes one solve per candidate: a nonzero value there is an error, not ignored.
  int max_solves_per_trial = 0;
  double edge_margin = 0.0;           ///< RefineOptions.edge_margin (m); 0: off
  bool torques_about_origin = false;  ///< RefineOptions.torque_reference = OBJECT_ORIGIN
  std::string json_path;
  /// refine: candidates from this JSON file ({"candidates": [[q...], ...]}, canonical order and
  /// form) instead of sampled ones.
  std::string candidates_path;
};

int run_remote_refine(const RemoteRefineOptions& options);

/// `frogger remote-refine`: the refine mode above under its own name (kept for scripts).
void add_remote_refine_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
