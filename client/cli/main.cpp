// frogger: command line front end of the grasp refinement engine.

#include <CLI/CLI.hpp>

#include "evaluate_command.hpp"
#include "refine_command.hpp"
#ifdef FROGGER_REMOTE_MODE
#include "health_command.hpp"
#include "models_command.hpp"
#include "register_command.hpp"
#include "remote_refine_command.hpp"
#endif
#include "robots_command.hpp"
#ifdef FROGGER_WITH_SIM
#include "simulate_command.hpp"
#endif
#if defined(FROGGER_WITH_RENDER) || defined(FROGGER_REMOTE_MODE)
#include "render_command.hpp"
#endif
#include "usage_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"frogger: fast robust grasp refinement (FRoGGeR, min-weight metric)"};
  app.require_subcommand(1);
  int exit_status = 0;  // set by whichever subcommand runs
  frogger::cli::add_robots_command(app, exit_status);
  frogger::cli::add_refine_command(app, exit_status);
  frogger::cli::add_evaluate_command(app, exit_status);
#ifdef FROGGER_WITH_SIM
  frogger::cli::add_simulate_command(app, exit_status);
#endif
#if defined(FROGGER_WITH_RENDER) || defined(FROGGER_REMOTE_MODE)
  frogger::cli::add_render_command(app, exit_status);
#endif
#ifdef FROGGER_REMOTE_MODE
  frogger::cli::add_health_command(app, exit_status);
  frogger::cli::add_models_command(app, exit_status);
  frogger::cli::add_register_command(app, exit_status);
  frogger::cli::add_remote_refine_command(app, exit_status);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return frogger::cli::report_usage_error(app, e);
  }
  return exit_status;
}
