#pragma once
// Shared-secret bearer authentication (RFC 6750): every frogger.v1 call must carry the metadata
// "authorization: Bearer <token>" when the server has a token. The scheme is case-insensitive
// ("Bearer", "bearer", "BEARER"), the comparison of the token takes constant time, so it
// cannot be guessed byte by byte from response times.
//
// The check runs in gRPC's transport, not in the handlers: BearerAuthProcessor is a
// grpc::AuthMetadataProcessor that sees a call's initial metadata (headers, including :path)
// before the request message is read into a protobuf, so an unauthenticated 64 MiB request
// is refused without being parsed and never reaches a handler, its log line or its metrics.
//
// Open without a token: the standard health service (load-balancer and Kubernetes probes carry
// no credentials) and reflection (it reveals only the public .proto).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <grpcpp/security/auth_metadata_processor.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/support/status.h>

namespace frogger::server {

class BearerAuth {
 public:
  /// An empty `token` accepts every call.
  explicit BearerAuth(std::string token) : token_(std::move(token)) {}

  bool enabled() const { return !token_.empty(); }

  /// `authorization`: the header's value, nullopt when the call has none. OK, or
  /// UNAUTHENTICATED saying what is missing or wrong (never echoing the token).
  grpc::Status check(std::optional<std::string_view> authorization) const;

  /// True for the gRPC methods (":path") served without a token: grpc.health.v1.Health/* and
  /// grpc.reflection.*/*.
  static bool is_open_method(std::string_view path);

 private:
  std::string token_;
};

/// BearerAuth in the transport. Non-blocking: the check is a string compare, done inline on
/// the thread that read the headers.
class BearerAuthProcessor final : public grpc::AuthMetadataProcessor {
 public:
  explicit BearerAuthProcessor(std::string token) : auth_(std::move(token)) {}

  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata,
                       OutputMetadata* response_metadata) override;

  /// Calls refused so far (they never reach a handler, so they are counted here).
  std::uint64_t rejected() const { return rejected_.load(std::memory_order_relaxed); }

 private:
  BearerAuth auth_;
  std::atomic<std::uint64_t> rejected_{0};
};

/// Server credentials with `processor` installed (nullptr: none): TLS from `tls` when it is not
/// null, plaintext otherwise.
///
/// Plaintext needs its own class: gRPC 1.51's grpc::InsecureServerCredentials() aborts in
/// SetAuthMetadataProcessor (GPR_ASSERT(0), "should not be called on insecure credentials").
/// gRPC core's own insecure credentials (grpc_insecure_server_credentials_create) do run an
/// auth metadata processor (grpc_server_credentials_set_auth_metadata_processor), through the
/// same server auth filter as TLS, with :path among the metadata; the class below adds the
/// port with those. The alternatives are worse: a C++ server interceptor of the sync API runs
/// after the request message was deserialized, and a check in the handlers (what this server
/// did before) after that.
std::shared_ptr<grpc::ServerCredentials> make_server_credentials(
    std::shared_ptr<grpc::ServerCredentials> tls,
    std::shared_ptr<grpc::AuthMetadataProcessor> processor);

}  // namespace frogger::server
