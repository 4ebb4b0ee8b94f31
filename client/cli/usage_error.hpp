#pragma once
// One exit-status convention for every subcommand: command-line mistakes exit 2 with a
// one-line message naming the option, like bad input found later.

#include <CLI/CLI.hpp>

namespace frogger::cli {

/// Exit status of the usage problem `error` raised while parsing `app`: 0 for --help (which
/// it prints), otherwise it prints "frogger: error: <what CLI11 says>" on stderr and returns 2.
int report_usage_error(CLI::App& app, const CLI::ParseError& error);

}  // namespace frogger::cli
