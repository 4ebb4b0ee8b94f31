#pragma once
// ServerConfig: every setting of frogger-server, from (in increasing priority) the built-in
// defaults, a JSON config file (--config), the environment (FROGGER_AUTH_TOKEN) and the command
// line. The JSON keys are the long option names without the dashes, e.g. {"cache-mb": 512}.

#include <cstddef>
#include <optional>
#include <string>
#include <variant>

namespace frogger::server {

struct ServerConfig {
  /// gRPC listening address HOST:PORT; port 0 picks a free port (logged and printed).
  std::string address = "127.0.0.1:50051";
  /// Worker threads refining candidates (≥ 1); default: hardware concurrency.
  std::size_t threads = 0;
  /// Budget of the registered (evictable) models in the cache, MiB; built-ins are extra.
  std::size_t cache_mb = 2048;
  /// Largest request or response message, MiB.
  std::size_t max_message_mb = 64;
  /// Most candidates waiting for a worker; beyond it a request gets RESOURCE_EXHAUSTED.
  std::size_t queue_limit = 4096;
  /// Most Render calls in flight at once (≥ 1); more are answered RESOURCE_EXHAUSTED with a
  /// retry delay. Pictures are drawn one at a time (one offscreen GL context), so renders beyond
  /// the one being drawn would only hold workers that refine requests need.
  std::size_t max_renders = 1;
  /// spdlog level: trace, debug, info, warn, error, critical, off.
  std::string log_level = "info";
  /// PEM certificate chain and private key files; both set: TLS, both empty: plaintext.
  std::string tls_cert;
  std::string tls_key;
  /// Shared bearer token required on every frogger.v1 call; empty: no authentication.
  std::string auth_token;
  /// Bearer token GET /metrics requires (FROGGER_METRICS_TOKEN); empty: the endpoint is open.
  std::string metrics_token;
  /// Prometheus text endpoint HOST:PORT (GET /metrics); "off" disables it.
  std::string metrics_address = "127.0.0.1:9464";
  /// Load the robots and objects shipped in assets/ at start-up.
  bool preload_builtins = true;
  /// After SIGTERM/SIGINT: how long the server goes on serving with health NOT_SERVING, so that
  /// load balancers and Kubernetes take it out of rotation first, s.
  double drain_seconds = 5.0;
  /// Then: how long Shutdown waits for in-flight calls before cancelling them, s. The two
  /// together (25 s) fit Kubernetes' default terminationGracePeriodSeconds of 30.
  double drain_timeout_s = 20.0;
  /// Most threads gRPC may use for calls (grpc::ResourceQuota::SetMaxThreads); a call beyond
  /// it is answered RESOURCE_EXHAUSTED by gRPC without running a handler.
  std::size_t max_rpc_threads = 64;
  /// Most concurrent calls (HTTP/2 streams) per client connection (grpc.max_concurrent_streams).
  std::size_t max_concurrent_streams = 64;
};

/// The default configuration with `threads` set to the machine's concurrency.
ServerConfig default_server_config();

/// Applies the keys of a JSON object to `config`. `source` names the file in messages. Throws
/// InputError for malformed JSON, unknown keys and values of the wrong type or range.
void apply_config_json(const std::string& json_text, const std::string& source,
                       ServerConfig& config);

/// Throws InputError naming the first invalid setting (e.g. threads 0, TLS key without a
/// certificate, an address without a port).
void validate_server_config(const ServerConfig& config);

/// What the command line asks for: a configuration to run with, or an immediate exit (--help,
/// --version, or a usage error) with the text to print and the exit code.
struct CommandLineExit {
  int exit_code = 0;
  std::string text;
};
using CommandLineResult = std::variant<ServerConfig, CommandLineExit>;

/// Parses argv (argv[0] is the program name). `env_auth_token` is the value of
/// FROGGER_AUTH_TOKEN, `env_metrics_token` that of FROGGER_METRICS_TOKEN, if set. Config-file and validation errors come back as CommandLineExit
/// with exit code 2 and a message naming the setting.
CommandLineResult parse_command_line(int argc, const char* const* argv,
                                     const std::optional<std::string>& env_auth_token,
                                     const std::optional<std::string>& env_metrics_token = std::nullopt);

/// Splits "HOST:PORT" (IPv6 as "[::1]:PORT"). Throws InputError naming `field` otherwise.
struct HostPort {
  std::string host;
  int port = 0;
};
HostPort split_host_port(const std::string& address, const std::string& field);

}  // namespace frogger::server
