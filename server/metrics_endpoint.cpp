#include "metrics_endpoint.hpp"

#include <chrono>
#include <stdexcept>

#include <httplib.h>

#include "bearer_auth.hpp"
#include "server_metrics.hpp"

namespace frogger::server {

MetricsEndpoint::MetricsEndpoint(const std::string& host, int port, const ServerMetrics& metrics,
                                 const std::string& token)
    : http_(std::make_unique<httplib::Server>()) {
  http_->Get("/metrics", [&metrics, auth = BearerAuth(token)](const httplib::Request& request,
                                                              httplib::Response& response) {
    if (auth.enabled()) {
      // httplib compares header names case-insensitively.
      const grpc::Status status =
          request.has_header("Authorization")
              ? auth.check(request.get_header_value("Authorization"))
              : auth.check(std::nullopt);
      if (!status.ok()) {
        response.status = 401;
        response.set_header("WWW-Authenticate", "Bearer realm=\"frogger-metrics\"");
        response.set_content(status.error_message() + "\n", "text/plain; charset=utf-8");
        return;
      }
    }
    response.set_content(metrics.render_prometheus(), "text/plain; version=0.0.4; charset=utf-8");
  });
  port_ = port == 0 ? http_->bind_to_any_port(host) : (http_->bind_to_port(host, port) ? port : -1);
  if (port_ <= 0) {
    throw std::runtime_error("metrics endpoint: cannot bind " + host + ":" + std::to_string(port));
  }
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  // stop() is a no-op until the listener runs, so wait for it: otherwise an early stop() would
  // leave the thread listening forever.
  for (int i = 0; i < 5000 && !http_->is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

MetricsEndpoint::~MetricsEndpoint() { stop(); }

void MetricsEndpoint::stop() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace frogger::server
