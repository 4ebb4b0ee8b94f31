#include "grasp_server.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <grpc/impl/codegen/grpc_types.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>
#include <grpcpp/server_builder.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "bearer_auth.hpp"
#include "grasp_service.hpp"
#include "metrics_endpoint.hpp"
#include "parse_error_interceptor.hpp"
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

// TLS credentials when configured, nullptr for plaintext.
std::shared_ptr<grpc::ServerCredentials> make_tls_credentials(const ServerConfig& config) {
  if (config.tls_cert.empty()) return nullptr;
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back(
      {read_file(config.tls_key, "tls-key"), read_file(config.tls_cert, "tls-cert")});
  return grpc::SslServerCredentials(options);
}

bool binds_every_interface(const std::string& host) {
  return host == "0.0.0.0" || host == "::" || host == "*" || host == "[::]";
}

}  // namespace

std::vector<std::string> exposure_warnings(const ServerConfig& config) {
  std::vector<std::string> warnings;
  if (config.auth_token.empty() &&
      binds_every_interface(split_host_port(config.address, "address").host)) {
    warnings.push_back("listening on every interface (" + config.address +
                       ") without a bearer token: anyone who can reach the port can register "
                       "models and use the workers (set --auth-token / FROGGER_AUTH_TOKEN" +
                       (config.tls_cert.empty() ? ", and --tls-cert/--tls-key" : "") + ")");
  }
  if (config.metrics_address != "off" && config.metrics_token.empty() &&
      binds_every_interface(split_host_port(config.metrics_address, "metrics-address").host)) {
    warnings.push_back("the metrics endpoint listens on every interface (" +
                       config.metrics_address +
                       ") without a token: anyone who can reach it reads the server's metrics "
                       "(set --metrics-token / FROGGER_METRICS_TOKEN, or bind it to loopback)");
  }
  return warnings;
}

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
  // One budget: the solver's scenes and workspaces are charged to it, and a registration that
  // does not fit first frees scenes nobody uses.
  solver_->use_memory_budget(registry_);
  registry_->set_reclaimer([solver = std::weak_ptr<CandidateSolver>(solver_)] {
    const auto alive = solver.lock();
    return alive && alive->reclaim_memory();
  });
  pool_ = std::make_shared<WorkerPool>(config_.threads, config_.queue_limit);
  renders_ = std::make_shared<ConcurrencyLimit>(config_.max_renders);
  metrics_ = std::make_shared<ServerMetrics>();
  metrics_->set_runtime_sampler([this, registry = registry_, pool = pool_, renders = renders_] {
    RuntimeSnapshot snapshot;
    snapshot.queue_depth = pool->queued();
    snapshot.queue_limit = pool->queue_limit();
    snapshot.workers = pool->num_threads();
    snapshot.workers_busy = pool->busy();
    snapshot.renders_in_flight = renders->in_flight();
    snapshot.render_limit = renders->limit();
    const ModelRegistry::Stats stats = registry->stats();
    snapshot.robots_cached = registry->robots().size();
    snapshot.objects_cached = registry->objects().size();
    // Everything charged to --cache-mb: models, builds in flight, scenes and workspaces.
    snapshot.cache_bytes = stats.evictable_bytes + stats.reserved_bytes + stats.charged_bytes;
    snapshot.pinned_cache_bytes = stats.pinned_bytes;
    snapshot.cache_budget_bytes = registry->budget_bytes();
    snapshot.cache_hits = stats.hits;
    snapshot.cache_misses = stats.misses;
    snapshot.cache_evictions = stats.evictions;
    snapshot.auth_rejections = auth_processor_ ? auth_processor_->rejected() : 0;
    snapshot.unparseable_requests = unparseable_ ? unparseable_->load() : 0;
    snapshot.overloaded = overloaded_.load();
    snapshot.draining = draining_flag_.load();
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
  context.renders = renders_;
  service_ = std::make_unique<GraspService>(std::move(context));

  // Both are process-wide switches of gRPC that only affect servers built afterwards.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  // The token is checked in the transport, before a request message is parsed (bearer_auth.hpp).
  if (!config_.auth_token.empty()) {
    auth_processor_ = std::make_shared<BearerAuthProcessor>(config_.auth_token);
  }
  builder.AddListeningPort(config_.address,
                           make_server_credentials(make_tls_credentials(config_), auth_processor_),
                           &port_);
  const int max_bytes = static_cast<int>(config_.max_message_mb * 1024 * 1024);
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  // Bounded threads and streams, so that a flood of calls or streams cannot exhaust the
  // process: gRPC answers a call it has no thread for RESOURCE_EXHAUSTED without running a
  // handler, and a connection opening more streams than the limit is made to wait (HTTP/2
  // SETTINGS_MAX_CONCURRENT_STREAMS). A RefineStream holds two threads (reader and writer, the
  // writer is not counted by the quota); the worker pool is separate.
  grpc::ResourceQuota quota("frogger-server");
  quota.SetMaxThreads(static_cast<int>(config_.max_rpc_threads));
  builder.SetResourceQuota(quota);
  // A fixed, small number of polling threads (gRPC's default is a completion queue per core,
  // each with its pollers, taken from the same quota).
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::NUM_CQS, 2);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, 2);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS,
                             static_cast<int>(config_.max_concurrent_streams));
  // Unparseable requests: INVALID_ARGUMENT instead of gRPC's bare INTERNAL.
  auto parse_errors = std::make_unique<ParseErrorInterceptorFactory>();
  unparseable_ = parse_errors->counter();
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::move(parse_errors));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  builder.RegisterService(service_.get());
  grpc_server_ = builder.BuildAndStart();
  if (!grpc_server_ || port_ == 0) {
    grpc_server_.reset();
    throw std::runtime_error("cannot listen on '" + config_.address +
                             "' (address in use or not local?)");
  }
  grpc_server_->GetHealthCheckService()->SetServingStatus(true);
  grpc_server_->GetHealthCheckService()->SetServingStatus(kGraspServiceName, true);
  watcher_ = std::thread([this] { watch_overload(); });

  if (config_.metrics_address != "off") {
    const HostPort metrics = split_host_port(config_.metrics_address, "metrics-address");
    metrics_endpoint_ = std::make_unique<MetricsEndpoint>(metrics.host, metrics.port, *metrics_,
                                                          config_.metrics_token);
    logger_->info("metrics on http://{}:{}/metrics{}", metrics.host, metrics_endpoint_->port(),
                  config_.metrics_token.empty() ? "" : " (bearer token required)");
  }
  for (const std::string& warning : exposure_warnings(config_)) logger_->warn("{}", warning);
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

void GraspServer::watch_overload() {
  const auto limit = static_cast<double>(pool_->queue_limit());
  const auto high = static_cast<std::size_t>(std::max(1.0, std::ceil(kOverloadHighWater * limit)));
  const auto low = static_cast<std::size_t>(std::floor(kOverloadLowWater * limit));
  std::unique_lock lock(watcher_mutex_);
  while (!watcher_wake_.wait_for(lock, std::chrono::milliseconds(50), [this] { return watcher_stop_; })) {
    const std::size_t queued = pool_->queued();
    const bool was = overloaded_.load();
    const bool now = was ? queued > low : queued >= high;
    if (now == was) continue;
    overloaded_ = now;
    std::lock_guard health(health_mutex_);
    if (draining_) continue;  // the health service was shut down: NOT_SERVING for good
    grpc_server_->GetHealthCheckService()->SetServingStatus(kGraspServiceName, !now);
    if (now) {
      logger_->warn("overloaded: {} of {} candidates queued; health of {} is NOT_SERVING until "
                    "the queue is below {}", queued, pool_->queue_limit(), kGraspServiceName, low);
    } else {
      logger_->info("no longer overloaded ({} queued): {} is SERVING again", queued,
                    kGraspServiceName);
    }
  }
}

void GraspServer::begin_drain() {
  std::lock_guard lock(health_mutex_);
  if (draining_ || !grpc_server_) return;
  draining_ = true;
  draining_flag_ = true;
  // Every service NOT_SERVING, and later SetServingStatus calls are ignored.
  grpc_server_->GetHealthCheckService()->Shutdown();
}

void GraspServer::shutdown(std::chrono::milliseconds drain) {
  if (shut_down_) return;
  shut_down_ = true;
  if (watcher_.joinable()) {
    {
      std::lock_guard lock(watcher_mutex_);
      watcher_stop_ = true;
    }
    watcher_wake_.notify_all();
    watcher_.join();
  }
  if (grpc_server_) {
    begin_drain();
    logger_->info("shutting down: draining in-flight calls (up to {} ms)", drain.count());
    // New calls are refused here and the running ones awaited by this server itself: gRPC's
    // own Shutdown(deadline) also waits for every client connection to close, and an idle
    // client that polls its channel only now and then (C++ clients: every 5 s) would keep an
    // idle server up until the deadline. Once no call is left, Shutdown(now) closes them.
    service_->refuse_new_calls();
    const auto deadline = std::chrono::steady_clock::now() + drain;
    while (service_->active_calls() > 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (const std::size_t left = service_->active_calls(); left > 0) {
      logger_->warn("{} call(s) still running at the drain deadline: cancelling them", left);
    }
    grpc_server_->Shutdown(std::chrono::system_clock::now());
    grpc_server_->Wait();
  }
  pool_->stop();
  if (metrics_endpoint_) metrics_endpoint_->stop();
  logger_->info("stopped");
}

}  // namespace frogger::server
