#include "grasp_server.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>
#include <grpcpp/server_builder.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "grasp_service.hpp"
#include "metrics_endpoint.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger::server {

namespace {

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(what + " '" + path + "': cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::shared_ptr<grpc::ServerCredentials> make_credentials(const ServerConfig& config) {
  if (config.tls_cert.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back(
      {read_file(config.tls_key, "tls-key"), read_file(config.tls_cert, "tls-cert")});
  return grpc::SslServerCredentials(options);
}

}  // namespace

std::shared_ptr<spdlog::logger> make_stderr_logger(const std::string& level) {
  auto logger = std::make_shared<spdlog::logger>(
      "frogger-server", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  return logger;
}

GraspServer::GraspServer(ServerConfig config, std::shared_ptr<CandidateSolver> solver,
                         std::shared_ptr<spdlog::logger> logger)
    : config_(std::move(config)),
      logger_(logger ? std::move(logger) : make_stderr_logger(config_.log_level)),
      solver_(solver ? std::move(solver) : std::make_shared<UnavailableSolver>()) {
  validate_server_config(config_);
  registry_ = std::make_shared<ModelRegistry>(config_.cache_mb * 1024 * 1024);
  pool_ = std::make_shared<WorkerPool>(config_.threads, config_.queue_limit);
  metrics_ = std::make_shared<ServerMetrics>();
  metrics_->set_runtime_sampler([registry = registry_, pool = pool_] {
    RuntimeSnapshot snapshot;
    snapshot.queue_depth = pool->queued();
    snapshot.queue_limit = pool->queue_limit();
    snapshot.workers = pool->num_threads();
    snapshot.workers_busy = pool->busy();
    const ModelRegistry::Stats stats = registry->stats();
    snapshot.robots_cached = registry->robots().size();
    snapshot.objects_cached = registry->objects().size();
    snapshot.cache_bytes = stats.evictable_bytes;
    snapshot.pinned_cache_bytes = stats.pinned_bytes;
    snapshot.cache_budget_bytes = registry->budget_bytes();
    snapshot.cache_hits = stats.hits;
    snapshot.cache_misses = stats.misses;
    snapshot.cache_evictions = stats.evictions;
    return snapshot;
  });
}

GraspServer::~GraspServer() { shutdown(std::chrono::milliseconds(0)); }

void GraspServer::preload_builtins() {
  for (const std::string& name : builtin_robot_names()) {
    try {
      registry_->add_builtin_robot(name, load_builtin_robot(name));
      logger_->info("preloaded built-in robot '{}'", name);
    } catch (const std::exception& error) {
      // A broken asset must not take the whole server down: it is reported and left out.
      logger_->error("built-in robot '{}' not available: {}", name, error.what());
    }
  }
  for (const std::string& name : builtin_object_names()) {
    try {
      registry_->add_builtin_object(name, load_builtin_object(name), builtin_object_convex_pieces(name));
      logger_->debug("preloaded built-in object '{}'", name);
    } catch (const std::exception& error) {
      logger_->error("built-in object '{}' not available: {}", name, error.what());
    }
  }
  logger_->info("built-in models: {} robots, {} objects", registry_->robots().size(),
                registry_->objects().size());
}

void GraspServer::start() {
  if (config_.preload_builtins) preload_builtins();

  ServiceContext context;
  context.registry = registry_;
  context.pool = pool_;
  context.solver = solver_;
  context.metrics = metrics_;
  context.logger = logger_;
  context.auth_token = config_.auth_token;
  service_ = std::make_unique<GraspService>(std::move(context));

  // Both are process-wide switches of gRPC that only affect servers built afterwards.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  builder.AddListeningPort(config_.address, make_credentials(config_), &port_);
  const int max_bytes = static_cast<int>(config_.max_message_mb * 1024 * 1024);
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  builder.RegisterService(service_.get());
  grpc_server_ = builder.BuildAndStart();
  if (!grpc_server_ || port_ == 0) {
    grpc_server_.reset();
    throw std::runtime_error("cannot listen on '" + config_.address +
                             "' (address in use or not local?)");
  }
  grpc_server_->GetHealthCheckService()->SetServingStatus(true);

  if (config_.metrics_address != "off") {
    const HostPort metrics = split_host_port(config_.metrics_address, "metrics-address");
    metrics_endpoint_ = std::make_unique<MetricsEndpoint>(metrics.host, metrics.port, *metrics_);
    logger_->info("metrics on http://{}:{}/metrics", metrics.host, metrics_endpoint_->port());
  }
  logger_->info("listening on {} ({}, {} worker threads, queue limit {}, cache {} MiB{})",
                target(), config_.tls_cert.empty() ? "plaintext" : "TLS", config_.threads,
                config_.queue_limit, config_.cache_mb,
                config_.auth_token.empty() ? "" : ", bearer token required");
}

std::string GraspServer::target() const {
  const HostPort address = split_host_port(config_.address, "address");
  const bool ipv6 = address.host.find(':') != std::string::npos;
  return (ipv6 ? "[" + address.host + "]" : address.host) + ":" + std::to_string(port_);
}

int GraspServer::metrics_port() const {
  return metrics_endpoint_ ? metrics_endpoint_->port() : 0;
}

void GraspServer::shutdown(std::chrono::milliseconds drain) {
  if (shut_down_) return;
  shut_down_ = true;
  if (grpc_server_) {
    logger_->info("shutting down: draining in-flight calls (up to {} ms)", drain.count());
    grpc_server_->GetHealthCheckService()->SetServingStatus(false);
    grpc_server_->Shutdown(std::chrono::system_clock::now() + drain);
    grpc_server_->Wait();
  }
  pool_->stop();
  if (metrics_endpoint_) metrics_endpoint_->stop();
  logger_->info("stopped");
}

}  // namespace frogger::server
