#pragma once
// Names of gRPC status codes ("INVALID_ARGUMENT", "NOT_FOUND", ...) for logs and messages,
// shared by the server and the client library (part of frogger_proto).

#include <grpcpp/support/status.h>

namespace frogger {

const char* status_code_name(grpc::StatusCode code);

}  // namespace frogger
