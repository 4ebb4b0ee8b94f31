#pragma once
// ClientError: what frogger::Client throws when a call fails — the gRPC status code, the
// server's message (for INVALID_ARGUMENT it names the offending field) and the structured
// details the server sends in grpc-status-details-bin (a google.rpc.Status): the field
// violations of a google.rpc.BadRequest, the retry delay of a google.rpc.RetryInfo.

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "frogger/v1/status_code_name.h"

namespace frogger {

class ClientError : public std::runtime_error {
 public:
  /// One request field at fault (google.rpc.BadRequest.FieldViolation).
  struct FieldViolation {
    std::string field;        ///< e.g. "candidates[3].q"
    std::string description;  ///< e.g. "expected 22 values, got 21"
  };

  /// `what` is "<rpc>: <CODE>: <message>".
  ClientError(const std::string& rpc, const grpc::Status& status);

  grpc::StatusCode code() const { return code_; }
  /// The server's (or gRPC's) message, verbatim.
  const std::string& server_message() const { return server_message_; }
  /// The fields the server named as invalid (INVALID_ARGUMENT), empty when it sent none.
  const std::vector<FieldViolation>& field_violations() const { return field_violations_; }
  /// How long the server asked the client to wait before retrying (RESOURCE_EXHAUSTED).
  const std::optional<std::chrono::milliseconds>& retry_delay() const { return retry_delay_; }

 private:
  grpc::StatusCode code_;
  std::string server_message_;
  std::vector<FieldViolation> field_violations_;
  std::optional<std::chrono::milliseconds> retry_delay_;
};

}  // namespace frogger
