#pragma once
// Shared-secret bearer authentication: every frogger.v1 call must carry the metadata
// "authorization: Bearer <token>" when the server has a token. The comparison takes constant
// time, so the token cannot be guessed byte by byte from response times.
// The standard health service is deliberately left open (load-balancer and Kubernetes probes
// carry no credentials), and so is reflection (it reveals only the public .proto).

#include <string>

#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

namespace frogger::server {

class BearerAuth {
 public:
  /// An empty `token` accepts every call.
  explicit BearerAuth(std::string token) : token_(std::move(token)) {}

  bool enabled() const { return !token_.empty(); }

  /// OK, or UNAUTHENTICATED saying what is missing or wrong (never echoing the token).
  grpc::Status check(const grpc::ServerContext& context) const;

 private:
  std::string token_;
};

}  // namespace frogger::server
