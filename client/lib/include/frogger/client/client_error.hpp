#pragma once
// ClientError: what frogger::Client throws when a call fails — the gRPC status code and the
// server's message (for INVALID_ARGUMENT it names the offending field).

#include <stdexcept>
#include <string>

#include <grpcpp/support/status.h>

#include "frogger/v1/status_code_name.h"

namespace frogger {

class ClientError : public std::runtime_error {
 public:
  /// `what` is "<rpc>: <CODE>: <message>".
  ClientError(const std::string& rpc, const grpc::Status& status);

  grpc::StatusCode code() const { return code_; }
  /// The server's (or gRPC's) message, verbatim.
  const std::string& server_message() const { return server_message_; }

 private:
  grpc::StatusCode code_;
  std::string server_message_;
};

}  // namespace frogger
