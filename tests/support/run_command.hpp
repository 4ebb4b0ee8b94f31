#pragma once
// Runs a command line through the shell and collects its exit status and output (stdout and
// stderr together), for tests of the command line tools.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace frogger::test {

struct RunResult {
  int exit_status = -1;
  std::string output;  ///< stdout and stderr together
};

inline RunResult run_command(const std::string& command_line) {
  RunResult result;
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace frogger::test
