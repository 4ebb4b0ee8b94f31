// frogger-server: the grasp server's executable. Parses the configuration, starts the server,
// prints "frogger-server listening on HOST:PORT" on stdout (scripts and tests read the real port
// from it when --address asks for port 0), then waits for SIGTERM or SIGINT and stops the way
// Kubernetes expects:
//   1. health NOT_SERVING at once (every service), calls still served as before, for
//      --drain-seconds (load balancers and endpoint controllers take the pod out meanwhile);
//   2. Shutdown: no new calls, in-flight ones get up to --drain-timeout, then are cancelled
//      (queued registrations are dropped, see GraspService);
//   3. exit 0.
// A second SIGTERM or SIGINT at any point exits at once (status 128 + signal). If handlers are
// still busy 5 s after the cancellation (a cancelled registration stops only at the end of its
// current build stage, see ModelRegistry), the process exits 1 without waiting for them.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <thread>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include <malloc.h>
#include <pthread.h>

#include "engine_candidate_solver.hpp"
#include "grasp_server.hpp"
#include "server_config.hpp"

int main(int argc, char** argv) {
  using namespace frogger::server;

  std::optional<std::string> env_token, env_metrics_token;
  if (const char* token = std::getenv("FROGGER_AUTH_TOKEN")) env_token = token;
  if (const char* token = std::getenv("FROGGER_METRICS_TOKEN")) env_metrics_token = token;
  CommandLineResult parsed = parse_command_line(argc, argv, env_token, env_metrics_token);
  if (auto* exit_request = std::get_if<CommandLineExit>(&parsed)) {
    (exit_request->exit_code == 0 ? std::cout : std::cerr) << exit_request->text;
    return exit_request->exit_code;
  }
  const ServerConfig& config = std::get<ServerConfig>(parsed);

  // glibc's allocator, set so that freed model and scene memory goes back to the system (unless
  // the MALLOC_* environment variables say otherwise): by default the mmap threshold grows to
  // the largest block freed, so after the first evicted scene the multi-MiB arrays of BVHs and
  // distance fields come from arenas that keep them, one arena per thread up to 8 per core.
  // A 180 s soak under --cache-mb 64 peaked at 494 MB RSS that way, at 162 MB with a fixed
  // 256 KiB threshold and 4 arenas (README, Soak).
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr) mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, 4);

  // Block the stop signals in every thread (threads inherit the mask), so that only the sigwait
  // below receives them, at a point where shutting down is safe.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  GraspServer server(config, std::make_shared<EngineCandidateSolver>());
  try {
    server.start();
  } catch (const std::exception& error) {
    server.logger()->critical("cannot start: {}", error.what());
    return 1;
  }
  std::cout << "frogger-server listening on " << server.target() << std::endl;

  auto signal_name = [](int number) { return number == SIGTERM ? "SIGTERM" : "SIGINT"; };
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server.begin_drain();
  server.logger()->info("received {}: health NOT_SERVING, serving on for {} s, then shutting down "
                        "(in-flight calls get {} s; a second signal exits at once)",
                        signal_name(signal_number), config.drain_seconds, config.drain_timeout_s);

  const auto drain_period = std::chrono::duration<double>(config.drain_seconds);
  const auto drain_timeout = std::chrono::milliseconds(
      static_cast<long long>(config.drain_timeout_s * 1000));
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(drain_period);
    server.shutdown(drain_timeout);
    stopped = true;
  });

  // The main thread keeps listening for a second signal; the stopper does the work.
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           drain_period + drain_timeout + std::chrono::seconds(5));
  const timespec tick{0, 20'000'000};
  while (!stopped) {
    const int second = sigtimedwait(&stop_signals, nullptr, &tick);
    if (second == SIGTERM || second == SIGINT) {
      server.logger()->warn("received {} again: exiting at once", signal_name(second));
      server.logger()->flush();
      std::_Exit(128 + second);
    }
    if (std::chrono::steady_clock::now() > give_up) {
      server.logger()->error("in-flight calls still running 5 s after they were cancelled: "
                             "exiting without them");
      server.logger()->flush();
      std::_Exit(1);
    }
  }
  stopper.join();
  return 0;
}
