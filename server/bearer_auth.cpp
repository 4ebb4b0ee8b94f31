#include "bearer_auth.hpp"

#include <string_view>

#include <openssl/crypto.h>

namespace frogger::server {

grpc::Status BearerAuth::check(const grpc::ServerContext& context) const {
  if (token_.empty()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "missing 'authorization: Bearer <token>' metadata (this server requires a token)"};
  }
  const std::string_view value(it->second.data(), it->second.size());
  constexpr std::string_view kScheme = "Bearer ";
  if (!value.starts_with(kScheme)) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "the 'authorization' metadata must be 'Bearer <token>'"};
  }
  const std::string_view presented = value.substr(kScheme.size());
  const bool same = presented.size() == token_.size() &&
                    CRYPTO_memcmp(presented.data(), token_.data(), token_.size()) == 0;
  if (!same) return {grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token"};
  return grpc::Status::OK;
}

}  // namespace frogger::server
