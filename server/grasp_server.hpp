#pragma once
// GraspServer: one running frogger server — the gRPC listener (frogger.v1 service, the standard
// health service, reflection), the model registry with the built-ins preloaded, the worker
// pool and the Prometheus endpoint. frogger-server's main() is a thin wrapper around it, and
// tests run it in-process with their own CandidateSolver.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/logger.h>

#include "candidate_solver.hpp"
#include "concurrency_limit.hpp"
#include "model_registry.hpp"
#include "server_config.hpp"
#include "server_metrics.hpp"
#include "worker_pool.hpp"

namespace grpc {
class Server;
class AuthMetadataProcessor;
}

namespace frogger::server {

class GraspService;
class MetricsEndpoint;
class BearerAuthProcessor;

/// The service name of frogger.v1 in the standard health service (grpc.health.v1).
inline constexpr const char* kGraspServiceName = "frogger.v1.GraspService";

/// Health conventions (grpc.health.v1.Health/Check):
///   service ""                        SERVING while the process serves; NOT_SERVING from the
///                                     first stop signal on (drain). Use it for liveness.
///   service "frogger.v1.GraspService" as "", and also NOT_SERVING while the server is
///                                     overloaded: the work queue holds ≥ 90 % of
///                                     --queue-limit; SERVING again below 50 %. Use it for
///                                     readiness, so load balancers send new work elsewhere
///                                     without the pod being restarted.
/// The same states are the gauges frogger_overloaded and frogger_draining.
inline constexpr double kOverloadHighWater = 0.9;
inline constexpr double kOverloadLowWater = 0.5;

class GraspServer {
 public:
  /// `solver`: the per-candidate work (nullptr: UnavailableSolver until the refiner lands);
  /// `logger`: nullptr logs to stderr with the config's level.
  explicit GraspServer(ServerConfig config, std::shared_ptr<CandidateSolver> solver = nullptr,
                       std::shared_ptr<spdlog::logger> logger = nullptr);
  ~GraspServer();
  GraspServer(const GraspServer&) = delete;
  GraspServer& operator=(const GraspServer&) = delete;

  /// Preloads the built-ins (unless disabled), binds and starts serving. Throws
  /// std::runtime_error when the address cannot be bound or the TLS files cannot be read.
  void start();

  /// The bound gRPC port (the real one when the config asked for port 0).
  int port() const { return port_; }
  /// HOST:PORT clients should dial.
  std::string target() const;
  /// The bound metrics port, 0 when disabled.
  int metrics_port() const;

  /// The first step of a graceful stop: health NOT_SERVING for every service (for good: later
  /// overload changes are ignored), while calls are still served as before. Idempotent.
  void begin_drain();

  /// Stops accepting calls, lets in-flight calls finish for up to `drain` (then cancels them),
  /// finishes the queued jobs and stops the workers. Idempotent; the destructor calls it with
  /// a zero drain.
  void shutdown(std::chrono::milliseconds drain);

  /// Whether the queue is saturated now (see kOverloadHighWater).
  bool overloaded() const { return overloaded_.load(); }

  ModelRegistry& registry() { return *registry_; }
  const ServerMetrics& metrics() const { return *metrics_; }
  const std::shared_ptr<spdlog::logger>& logger() const { return logger_; }

 private:
  void preload_builtins();
  void watch_overload();

  ServerConfig config_;
  std::shared_ptr<spdlog::logger> logger_;
  std::shared_ptr<ModelRegistry> registry_;
  std::shared_ptr<WorkerPool> pool_;
  std::shared_ptr<ConcurrencyLimit> renders_;  // Render calls in flight (--max-renders)
  std::shared_ptr<CandidateSolver> solver_;
  std::shared_ptr<ServerMetrics> metrics_;
  std::unique_ptr<GraspService> service_;
  std::unique_ptr<grpc::Server> grpc_server_;
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  std::shared_ptr<BearerAuthProcessor> auth_processor_;  ///< outlives the listener; null: no token
  std::shared_ptr<const std::atomic<std::uint64_t>> unparseable_;  ///< ParseErrorInterceptor's count
  int port_ = 0;
  bool shut_down_ = false;

  // Health: the overload watcher and begin_drain() both set serving states.
  std::mutex health_mutex_;
  bool draining_ = false;
  std::atomic<bool> overloaded_{false};
  std::atomic<bool> draining_flag_{false};  ///< draining_, readable without the mutex
  std::mutex watcher_mutex_;
  std::condition_variable watcher_wake_;
  bool watcher_stop_ = false;
  std::thread watcher_;
};

/// What start() logs as warnings about `config`: listening on every interface (0.0.0.0, ::)
/// without a bearer token, and the same for the metrics endpoint without its token.
std::vector<std::string> exposure_warnings(const ServerConfig& config);

/// A stderr logger named "frogger-server" at `level` (not registered globally with spdlog).
std::shared_ptr<spdlog::logger> make_stderr_logger(const std::string& level);

}  // namespace frogger::server
