#pragma once
// Machine-readable error details on failed calls: a google.rpc.Status in gRPC's binary error
// details (the "grpc-status-details-bin" trailer), the convention of Google APIs, Envoy and
// model servers, decodable by any gRPC client (grpcio-status in Python, grpc::Status's
// error_details() in C++). The status code and message stay exactly as before.
//
//   INVALID_ARGUMENT with a field at fault  → google.rpc.BadRequest, one FieldViolation
//                                              {field, description}
//   RESOURCE_EXHAUSTED (the work queue full) → google.rpc.RetryInfo {retry_delay}
//
// The field comes from the message convention every InputError of the engine and the server
// follows, "FIELD: reason" (see engine/common/error.hpp), e.g. "candidates[3].q: expected 22
// values, got 21" → field "candidates[3].q", description "expected 22 values, got 21". A
// quoted value or a parenthesized note after the field is allowed ("robot_id 'x': ...",
// "candidates[0].q[7] (joint_3): ..."). Messages without such a prefix get no BadRequest.

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include <grpcpp/support/status.h>

namespace frogger::server {

struct FieldViolation {
  std::string field;
  std::string description;
};

/// The field path at the start of `message` ("a.b[2].c: reason"), or nullopt.
std::optional<FieldViolation> field_violation_of(std::string_view message);

/// How long a client told RESOURCE_EXHAUSTED should wait before it retries.
inline constexpr std::chrono::milliseconds kRetryDelay{1000};

/// `status` with the details above attached (unchanged when none apply, it is OK, or it already
/// carries details).
grpc::Status with_error_details(const grpc::Status& status,
                                std::chrono::milliseconds retry_delay = kRetryDelay);

/// RESOURCE_EXHAUSTED with `message`; with RetryInfo only when `retryable` (something that
/// could fit later), without it for what can never fit (larger than the whole budget).
grpc::Status resource_exhausted(const std::string& message, bool retryable);

}  // namespace frogger::server
