#include "bearer_auth.hpp"

#include <cctype>
#include <string_view>
#include <vector>

#include <grpc/grpc_security.h>
#include <grpc/slice.h>
#include <openssl/crypto.h>

namespace frogger::server {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string_view slice_view(const grpc_slice& slice) {
  return {reinterpret_cast<const char*>(GRPC_SLICE_START_PTR(slice)), GRPC_SLICE_LENGTH(slice)};
}

// gRPC core's callback for the plaintext port: runs the C++ processor and answers at once.
void process_plaintext(void* state, grpc_auth_context* /*context*/, const grpc_metadata* md,
                       std::size_t num_md, grpc_process_auth_metadata_done_cb done,
                       void* user_data) {
  auto* processor = static_cast<grpc::AuthMetadataProcessor*>(state);
  grpc::AuthMetadataProcessor::InputMetadata input;
  for (std::size_t i = 0; i < num_md; ++i) {
    const std::string_view key = slice_view(md[i].key);
    const std::string_view value = slice_view(md[i].value);
    input.emplace(grpc::string_ref(key.data(), key.size()),
                  grpc::string_ref(value.data(), value.size()));
  }
  grpc::AuthMetadataProcessor::OutputMetadata consumed, response;
  const grpc::Status status = processor->Process(input, nullptr, &consumed, &response);
  // Called synchronously: the message only has to live until `done` returns.
  const std::string message = status.error_message();
  done(user_data, nullptr, 0, nullptr, 0, static_cast<grpc_status_code>(status.error_code()),
       status.ok() ? nullptr : message.c_str());
}

class PlaintextCredentialsWithAuth final : public grpc::ServerCredentials {
 public:
  explicit PlaintextCredentialsWithAuth(std::shared_ptr<grpc::AuthMetadataProcessor> processor)
      : processor_(std::move(processor)) {}

  void SetAuthMetadataProcessor(
      const std::shared_ptr<grpc::AuthMetadataProcessor>& processor) override {
    processor_ = processor;
  }

 private:
  int AddPortToServer(const std::string& address, grpc_server* server) override {
    grpc_server_credentials* credentials = grpc_insecure_server_credentials_create();
    if (processor_) {
      // `processor_` outlives the server: the credentials object holds it, and grpc::Server
      // keeps the credentials of its ports (ServerBuilder's port list) until it is destroyed.
      grpc_server_credentials_set_auth_metadata_processor(
          credentials, {process_plaintext, nullptr, processor_.get()});
    }
    const int port = grpc_server_add_http2_port(server, address.c_str(), credentials);
    grpc_server_credentials_release(credentials);
    return port;
  }

  std::shared_ptr<grpc::AuthMetadataProcessor> processor_;
};

}  // namespace

grpc::Status BearerAuth::check(std::optional<std::string_view> authorization) const {
  if (token_.empty()) return grpc::Status::OK;
  if (!authorization) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "missing 'authorization: Bearer <token>' metadata (this server requires a token)"};
  }
  std::string_view value = *authorization;
  constexpr std::string_view kScheme = "bearer";
  // RFC 6750 §2.1: credentials = "Bearer" 1*SP b64token; the scheme is case-insensitive.
  if (value.size() <= kScheme.size() || !equals_ignoring_case(value.substr(0, kScheme.size()), kScheme) ||
      !is_space(value[kScheme.size()])) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "the 'authorization' metadata must be 'Bearer <token>'"};
  }
  value.remove_prefix(kScheme.size());
  while (!value.empty() && is_space(value.front())) value.remove_prefix(1);
  while (!value.empty() && is_space(value.back())) value.remove_suffix(1);
  const bool same = value.size() == token_.size() &&
                    CRYPTO_memcmp(value.data(), token_.data(), token_.size()) == 0;
  if (!same) return {grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token"};
  return grpc::Status::OK;
}

bool BearerAuth::is_open_method(std::string_view path) {
  return path.starts_with("/grpc.health.v1.Health/") ||
         path.starts_with("/grpc.reflection.v1alpha.ServerReflection/") ||
         path.starts_with("/grpc.reflection.v1.ServerReflection/");
}

grpc::Status BearerAuthProcessor::Process(const InputMetadata& auth_metadata,
                                          grpc::AuthContext* /*context*/,
                                          OutputMetadata* /*consumed_auth_metadata*/,
                                          OutputMetadata* /*response_metadata*/) {
  if (!auth_.enabled()) return grpc::Status::OK;
  const auto path = auth_metadata.find(":path");
  if (path != auth_metadata.end() &&
      BearerAuth::is_open_method(std::string_view(path->second.data(), path->second.size()))) {
    return grpc::Status::OK;
  }
  const auto header = auth_metadata.find("authorization");
  grpc::Status status =
      header == auth_metadata.end()
          ? auth_.check(std::nullopt)
          : auth_.check(std::string_view(header->second.data(), header->second.size()));
  if (!status.ok()) rejected_.fetch_add(1, std::memory_order_relaxed);
  return status;
}

std::shared_ptr<grpc::ServerCredentials> make_server_credentials(
    std::shared_ptr<grpc::ServerCredentials> tls,
    std::shared_ptr<grpc::AuthMetadataProcessor> processor) {
  if (!tls) return std::make_shared<PlaintextCredentialsWithAuth>(std::move(processor));
  if (processor) tls->SetAuthMetadataProcessor(processor);
  return tls;
}

}  // namespace frogger::server
