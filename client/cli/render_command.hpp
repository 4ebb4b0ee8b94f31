#pragma once
// `frogger render <result.json> --png out.png`: a picture of a saved grasp (hand, object,
// contact points and normals) from several viewpoints, rendered offscreen.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Registers the subcommand; exit status 0 ok, 2 bad input, 1 no OpenGL (in `exit_status`).
void add_render_command(CLI::App& app, int& exit_status);

}  // namespace frogger::cli
