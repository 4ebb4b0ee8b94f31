#pragma once
// Names of gRPC status codes ("INVALID_ARGUMENT", "NOT_FOUND", ...) for logs and messages,
// shared by the server and the client library (part of frogger_proto). The names are abseil's
// (absl::StatusCodeToString), whose canonical codes gRPC's share number for number.

#include <string>

#include <grpcpp/support/status.h>

namespace frogger {

/// The canonical name; "UNKNOWN" for a number outside the canonical codes.
std::string status_code_name(grpc::StatusCode code);

}  // namespace frogger
