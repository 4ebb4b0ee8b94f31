#pragma once
// MetricsEndpoint: serves ServerMetrics as Prometheus text on GET /metrics (cpp-httplib), on its
// own thread, so a scrape never waits for a gRPC worker. With a token, a scrape must send
// "Authorization: Bearer <token>" (scheme case-insensitive; Prometheus: `authorization:
// {credentials_file: ...}` in the scrape config) and gets 401 otherwise.

#include <memory>
#include <string>
#include <thread>

namespace httplib {
class Server;
}

namespace frogger::server {

class ServerMetrics;

class MetricsEndpoint {
 public:
  /// Binds `host`:`port` (port 0: a free one) and starts serving. Throws std::runtime_error
  /// when the address cannot be bound. `metrics` must outlive the endpoint. `token`: the
  /// bearer token a scrape must carry, empty for none.
  MetricsEndpoint(const std::string& host, int port, const ServerMetrics& metrics,
                  const std::string& token = "");
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  int port() const { return port_; }
  void stop();

 private:
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace frogger::server
