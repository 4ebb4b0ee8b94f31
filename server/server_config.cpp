#include "server_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace frogger::server {

namespace {

using nlohmann::json;

const std::vector<std::string> kLogLevels = {"trace", "debug", "info", "warn",
                                             "error", "critical", "off"};

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  require(static_cast<bool>(file), what + " '" + path + "': cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::size_t json_size(const json& value, const std::string& where) {
  require(value.is_number_integer() && value.get<long long>() >= 0,
          where + ": expected a non-negative integer, got " + value.dump());
  return value.get<std::size_t>();
}

std::string json_string(const json& value, const std::string& where) {
  require(value.is_string(), where + ": expected a string, got " + value.dump());
  return value.get<std::string>();
}

}  // namespace

ServerConfig default_server_config() {
  ServerConfig config;
  config.threads = std::max(1u, std::thread::hardware_concurrency());
  return config;
}

void apply_config_json(const std::string& json_text, const std::string& source,
                       ServerConfig& config) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& error) {
    throw InputError(source + ": malformed JSON: " + error.what());
  }
  require(root.is_object(), source + ": expected a JSON object of settings");
  for (const auto& [key, value] : root.items()) {
    const std::string where = source + ": \"" + key + "\"";
    if (key == "address") {
      config.address = json_string(value, where);
    } else if (key == "threads") {
      config.threads = json_size(value, where);
    } else if (key == "cache-mb") {
      config.cache_mb = json_size(value, where);
    } else if (key == "max-message-mb") {
      config.max_message_mb = json_size(value, where);
    } else if (key == "queue-limit") {
      config.queue_limit = json_size(value, where);
    } else if (key == "max-renders") {
      config.max_renders = json_size(value, where);
    } else if (key == "log-level") {
      config.log_level = json_string(value, where);
    } else if (key == "tls-cert") {
      config.tls_cert = json_string(value, where);
    } else if (key == "tls-key") {
      config.tls_key = json_string(value, where);
    } else if (key == "auth-token") {
      config.auth_token = json_string(value, where);
    } else if (key == "metrics-token") {
      config.metrics_token = json_string(value, where);
    } else if (key == "drain-seconds") {
      require(value.is_number(), where + ": expected a number of seconds, got " + value.dump());
      config.drain_seconds = value.get<double>();
    } else if (key == "max-rpc-threads") {
      config.max_rpc_threads = json_size(value, where);
    } else if (key == "max-concurrent-streams") {
      config.max_concurrent_streams = json_size(value, where);
    } else if (key == "metrics-address") {
      config.metrics_address = json_string(value, where);
    } else if (key == "preload-builtins") {
      require(value.is_boolean(), where + ": expected true or false, got " + value.dump());
      config.preload_builtins = value.get<bool>();
    } else if (key == "drain-timeout") {
      require(value.is_number(), where + ": expected a number of seconds, got " + value.dump());
      config.drain_timeout_s = value.get<double>();
    } else {
      throw InputError(where + ": unknown setting (known: address, threads, cache-mb, "
                       "max-message-mb, queue-limit, max-renders, log-level, tls-cert, tls-key, auth-token, "
                       "metrics-token, metrics-address, preload-builtins, drain-seconds, "
                       "drain-timeout, max-rpc-threads, max-concurrent-streams)");
    }
  }
}

HostPort split_host_port(const std::string& address, const std::string& field) {
  const std::string expected = field + " '" + address + "': expected HOST:PORT with PORT in [0, 65535]";
  const std::size_t colon = address.rfind(':');
  require(colon != std::string::npos && colon > 0 && colon + 1 < address.size(), expected);
  HostPort result;
  result.host = address.substr(0, colon);
  if (result.host.size() >= 2 && result.host.front() == '[' && result.host.back() == ']') {
    result.host = result.host.substr(1, result.host.size() - 2);
  }
  const std::string port_text = address.substr(colon + 1);
  require(port_text.size() <= 5 && std::all_of(port_text.begin(), port_text.end(),
                                               [](char c) { return c >= '0' && c <= '9'; }),
          expected);
  result.port = std::stoi(port_text);
  require(!result.host.empty() && result.port <= 65535, expected);
  return result;
}

void validate_server_config(const ServerConfig& config) {
  split_host_port(config.address, "address");
  if (config.metrics_address != "off") split_host_port(config.metrics_address, "metrics-address");
  require(config.threads >= 1, "threads: must be at least 1");
  require(config.queue_limit >= 1, "queue-limit: must be at least 1");
  require(config.max_renders >= 1 && config.max_renders <= config.threads,
          "max-renders: must be in [1, threads] (got " + std::to_string(config.max_renders) + " with threads " +
              std::to_string(config.threads) + ")");
  require(config.max_message_mb >= 1 && config.max_message_mb <= 2047,
          "max-message-mb: must be in [1, 2047] (gRPC limits messages to 2 GiB)");
  require(std::find(kLogLevels.begin(), kLogLevels.end(), config.log_level) != kLogLevels.end(),
          "log-level '" + config.log_level +
              "': expected one of trace, debug, info, warn, error, critical, off");
  require(config.tls_cert.empty() == config.tls_key.empty(),
          "tls-cert/tls-key: give both files for TLS, or neither for plaintext");
  require(std::isfinite(config.drain_timeout_s) && config.drain_timeout_s >= 0.0 &&
              config.drain_timeout_s <= 3600.0,
          "drain-timeout: must be a number of seconds in [0, 3600]");
  require(std::isfinite(config.drain_seconds) && config.drain_seconds >= 0.0 &&
              config.drain_seconds <= 3600.0,
          "drain-seconds: must be a number of seconds in [0, 3600]");
  require(config.max_rpc_threads >= 8 && config.max_rpc_threads <= 100000,
          "max-rpc-threads: must be in [8, 100000] (gRPC's pollers take some of them)");
  require(config.max_concurrent_streams >= 1 && config.max_concurrent_streams <= 100000,
          "max-concurrent-streams: must be in [1, 100000]");
}

CommandLineResult parse_command_line(int argc, const char* const* argv,
                                     const std::optional<std::string>& env_auth_token,
                                     const std::optional<std::string>& env_metrics_token) {
  const ServerConfig defaults = default_server_config();
  ServerConfig cli = defaults;
  std::string config_path;

  CLI::App app{
      "frogger-server: the FRoGGeR grasp refinement server (gRPC API frogger.v1).\n"
      "Keeps robot and object models cached in memory and refines candidate grasps in parallel.\n"
      "Settings come from the defaults, then --config FILE (JSON, keys = long option names\n"
      "without dashes), then FROGGER_AUTH_TOKEN / FROGGER_METRICS_TOKEN, then the command line.",
      "frogger-server"};
  app.set_version_flag("--version", "frogger-server 0.1.0");

  // Each option remembers how to copy its value onto the final configuration, so that only the
  // options actually given on the command line override the config file.
  std::vector<std::pair<CLI::Option*, std::function<void(ServerConfig&)>>> overrides;
  auto add = [&](CLI::Option* option, std::function<void(ServerConfig&)> copy) {
    option->capture_default_str();
    overrides.emplace_back(option, std::move(copy));
  };
  app.add_option("--config", config_path, "JSON file with any of the settings below")
      ->check(CLI::ExistingFile);
  add(app.add_option("--address", cli.address,
                     "gRPC address HOST:PORT (loopback by default; 0.0.0.0:PORT to listen on all "
                     "interfaces; port 0 picks a free port)"),
      [&](ServerConfig& c) { c.address = cli.address; });
  add(app.add_option("--threads", cli.threads, "worker threads refining candidates"),
      [&](ServerConfig& c) { c.threads = cli.threads; });
  add(app.add_option("--cache-mb", cli.cache_mb,
                     "memory budget (MiB) of registered models, registrations in flight and the "
                     "scenes and workspaces derived from any model; what no request uses is "
                     "evicted least recently used first, what cannot fit is RESOURCE_EXHAUSTED; "
                     "built-in models are never evicted and not counted"),
      [&](ServerConfig& c) { c.cache_mb = cli.cache_mb; });
  add(app.add_option("--max-message-mb", cli.max_message_mb, "largest gRPC message (MiB)"),
      [&](ServerConfig& c) { c.max_message_mb = cli.max_message_mb; });
  add(app.add_option("--queue-limit", cli.queue_limit,
                     "most candidates waiting for a worker; more gives RESOURCE_EXHAUSTED"),
      [&](ServerConfig& c) { c.queue_limit = cli.queue_limit; });
  add(app.add_option("--max-renders", cli.max_renders,
                     "most Render calls in flight (pictures are drawn one at a time); more get "
                     "RESOURCE_EXHAUSTED with a retry delay"),
      [&](ServerConfig& c) { c.max_renders = cli.max_renders; });
  add(app.add_option("--log-level", cli.log_level,
                     "trace, debug, info, warn, error, critical or off"),
      [&](ServerConfig& c) { c.log_level = cli.log_level; });
  add(app.add_option("--tls-cert", cli.tls_cert, "PEM certificate chain file (enables TLS)"),
      [&](ServerConfig& c) { c.tls_cert = cli.tls_cert; });
  add(app.add_option("--tls-key", cli.tls_key, "PEM private key file (with --tls-cert)"),
      [&](ServerConfig& c) { c.tls_key = cli.tls_key; });
  add(app.add_option("--auth-token", cli.auth_token,
                     "bearer token every call must carry as 'authorization: Bearer TOKEN' "
                     "(default: $FROGGER_AUTH_TOKEN; empty: no authentication)"),
      [&](ServerConfig& c) { c.auth_token = cli.auth_token; });
  add(app.add_option("--metrics-token", cli.metrics_token,
                     "bearer token GET /metrics must carry as 'Authorization: Bearer TOKEN' "
                     "(default: $FROGGER_METRICS_TOKEN; empty: the endpoint is open)"),
      [&](ServerConfig& c) { c.metrics_token = cli.metrics_token; });
  add(app.add_option("--metrics-address", cli.metrics_address,
                     "Prometheus metrics endpoint HOST:PORT (GET /metrics), or 'off'"),
      [&](ServerConfig& c) { c.metrics_address = cli.metrics_address; });
  add(app.add_option("--preload-builtins", cli.preload_builtins,
                     "load the robots and objects shipped in assets/ (true/false)"),
      [&](ServerConfig& c) { c.preload_builtins = cli.preload_builtins; });
  add(app.add_option("--drain-seconds", cli.drain_seconds,
                     "after SIGTERM/SIGINT, seconds the server goes on serving with health "
                     "NOT_SERVING (so load balancers stop sending) before it shuts down; a "
                     "second signal exits at once"),
      [&](ServerConfig& c) { c.drain_seconds = cli.drain_seconds; });
  add(app.add_option("--drain-timeout", cli.drain_timeout_s,
                     "then, seconds the shutdown waits for in-flight calls before cancelling them"),
      [&](ServerConfig& c) { c.drain_timeout_s = cli.drain_timeout_s; });
  add(app.add_option("--max-rpc-threads", cli.max_rpc_threads,
                     "most threads gRPC runs calls on (ResourceQuota); calls beyond it get "
                     "RESOURCE_EXHAUSTED"),
      [&](ServerConfig& c) { c.max_rpc_threads = cli.max_rpc_threads; });
  add(app.add_option("--max-concurrent-streams", cli.max_concurrent_streams,
                     "most concurrent calls per client connection (HTTP/2 streams)"),
      [&](ServerConfig& c) { c.max_concurrent_streams = cli.max_concurrent_streams; });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    std::ostringstream out, err;
    const int code = app.exit(error, out, err);
    return CommandLineExit{code, out.str() + err.str()};
  }

  try {
    ServerConfig config = defaults;
    if (!config_path.empty()) {
      apply_config_json(read_text_file(config_path, "--config"), config_path, config);
    }
    if (env_auth_token && !env_auth_token->empty()) config.auth_token = *env_auth_token;
    if (env_metrics_token && !env_metrics_token->empty()) {
      config.metrics_token = *env_metrics_token;
    }
    for (const auto& [option, copy] : overrides) {
      if (option->count() > 0) copy(config);
    }
    validate_server_config(config);
    return config;
  } catch (const InputError& error) {
    return CommandLineExit{2, std::string("frogger-server: ") + error.what() + "\n"};
  }
}

}  // namespace frogger::server
