#include "usage_error.hpp"

#include <iostream>

namespace frogger::cli {

int report_usage_error(CLI::App& app, const CLI::ParseError& error) {
  // Help and version requests travel as "errors" with exit code 0: let CLI11 print them.
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);
  std::cerr << "frogger: error: " << error.what() << "\n";
  return 2;
}

}  // namespace frogger::cli
