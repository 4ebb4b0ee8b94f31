#pragma once
// Starts the real frogger-server executable (FROGGER_SERVER_BINARY) as a child process on an
// ephemeral loopback port, reading the bound port from its "listening on" line. Unless the
// arguments set --drain-seconds, it is 0: SIGTERM at teardown then stops the server at once
// instead of serving on for the 5 s default drain (test_server_serving checks a real drain).

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace frogger::testing {

class ServerProcess {
 public:
  explicit ServerProcess(const std::vector<std::string>& args) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv{const_cast<char*>(FROGGER_SERVER_BINARY)};
      for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
      static char drain_flag[] = "--drain-seconds";
      static char drain_zero[] = "0";
      if (std::find(args.begin(), args.end(), std::string(drain_flag)) == args.end()) {
        argv.push_back(drain_flag);
        argv.push_back(drain_zero);
      }
      argv.push_back(nullptr);
      execv(FROGGER_SERVER_BINARY, argv.data());
      _exit(127);
    }
    close(out[1]);
    FILE* stream = fdopen(out[0], "r");
    char line[512];
    const std::string marker = "listening on ";
    while (std::fgets(line, sizeof line, stream) != nullptr) {
      const std::string text(line);
      if (const auto at = text.find(marker); at != std::string::npos) {
        target_ = text.substr(at + marker.size());
        while (!target_.empty() && (target_.back() == '\n' || target_.back() == '\r')) target_.pop_back();
        break;
      }
    }
    std::fclose(stream);
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& target() const { return target_; }
  pid_t pid() const { return pid_; }

  /// Sends SIGTERM and waits up to `timeout`: the exit code (128 + signal if killed by one),
  /// -1 on timeout (the process is then killed).
  int terminate(std::chrono::seconds timeout) {
    kill(pid_, SIGTERM);
    return wait_exit(timeout);
  }

  /// Sends `signal_number` without waiting.
  void send_signal(int signal_number) { kill(pid_, signal_number); }

  /// Waits up to `timeout` for the process to exit: its exit code (128 + signal if killed by
  /// one), -1 when it is still running (it is then left running; the destructor kills it).
  int wait_exit(std::chrono::milliseconds timeout) {
    if (exited_) return exit_code_;
    const auto end = std::chrono::steady_clock::now() + timeout;
    do {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < end);
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
  std::string target_;
};

}  // namespace frogger::testing
