#pragma once
// GraspServer: one running frogger server — the gRPC listener (frogger.v1 service, the standard
// health service, reflection), the model registry with the built-ins preloaded, the worker
// pool and the Prometheus endpoint. frogger-server's main() is a thin wrapper around it, and
// tests run it in-process with their own CandidateSolver.

#include <chrono>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "candidate_solver.hpp"
#include "model_registry.hpp"
#include "server_config.hpp"
#include "server_metrics.hpp"
#include "worker_pool.hpp"

namespace grpc {
class Server;
}

namespace frogger::server {

class GraspService;
class MetricsEndpoint;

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

  /// Stops accepting calls, lets in-flight calls finish for up to `drain` (then cancels them),
  /// finishes the queued jobs and stops the workers. Idempotent; the destructor calls it with
  /// a zero drain.
  void shutdown(std::chrono::milliseconds drain);

  ModelRegistry& registry() { return *registry_; }
  const ServerMetrics& metrics() const { return *metrics_; }
  const std::shared_ptr<spdlog::logger>& logger() const { return logger_; }

 private:
  void preload_builtins();

  ServerConfig config_;
  std::shared_ptr<spdlog::logger> logger_;
  std::shared_ptr<ModelRegistry> registry_;
  std::shared_ptr<WorkerPool> pool_;
  std::shared_ptr<CandidateSolver> solver_;
  std::shared_ptr<ServerMetrics> metrics_;
  std::unique_ptr<GraspService> service_;
  std::unique_ptr<grpc::Server> grpc_server_;
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  int port_ = 0;
  bool shut_down_ = false;
};

/// A stderr logger named "frogger-server" at `level` (not registered globally with spdlog).
std::shared_ptr<spdlog::logger> make_stderr_logger(const std::string& level);

}  // namespace frogger::server
