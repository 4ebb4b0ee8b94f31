#include "error_details.hpp"

#include <cctype>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace frogger::server {

namespace {

bool is_identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Length of the field path ident('[' digits ']')*('.' ident('[' digits ']')*)* at the start
// of `text`, 0 when there is none.
std::size_t field_path_length(std::string_view text) {
  std::size_t i = 0;
  for (;;) {
    if (i >= text.size() || !is_identifier_start(text[i])) return 0;
    while (i < text.size() && is_identifier_char(text[i])) ++i;
    while (i < text.size() && text[i] == '[') {
      std::size_t j = i + 1;
      while (j < text.size() && is_digit(text[j])) ++j;
      if (j == i + 1 || j >= text.size() || text[j] != ']') return 0;
      i = j + 1;
    }
    if (i < text.size() && text[i] == '.') {
      ++i;
      continue;
    }
    return i;
  }
}

}  // namespace

std::optional<FieldViolation> field_violation_of(std::string_view message) {
  const std::size_t length = field_path_length(message);
  if (length == 0) return std::nullopt;
  std::size_t rest = length;
  // FIELD 'value': reason, FIELD (note): reason
  for (const auto& [open, close] : {std::pair{'\'', '\''}, std::pair{'(', ')'}}) {
    if (rest + 1 < message.size() && message[rest] == ' ' && message[rest + 1] == open) {
      const std::size_t end = message.find(close, rest + 2);
      if (end == std::string_view::npos) return std::nullopt;
      rest = end + 1;
      break;
    }
  }
  if (!message.substr(rest).starts_with(": ")) return std::nullopt;
  return FieldViolation{std::string(message.substr(0, length)),
                        std::string(message.substr(rest + 2))};
}

grpc::Status resource_exhausted(const std::string& message, bool retryable) {
  const grpc::Status status(grpc::StatusCode::RESOURCE_EXHAUSTED, message);
  if (retryable) return with_error_details(status);
  // Details without RetryInfo: with_error_details leaves a status that has details alone.
  google::rpc::Status details;
  details.set_code(static_cast<int>(status.error_code()));
  details.set_message(message);
  return grpc::Status(status.error_code(), message, details.SerializeAsString());
}

grpc::Status with_error_details(const grpc::Status& status,
                                std::chrono::milliseconds retry_delay) {
  if (!status.error_details().empty()) return status;  // already decided (resource_exhausted)
  google::rpc::Status details;
  if (status.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
    const std::optional<FieldViolation> violation = field_violation_of(status.error_message());
    if (!violation) return status;
    google::rpc::BadRequest bad_request;
    google::rpc::BadRequest::FieldViolation* field = bad_request.add_field_violations();
    field->set_field(violation->field);
    field->set_description(violation->description);
    details.add_details()->PackFrom(bad_request);
  } else if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
    google::rpc::RetryInfo retry;
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(retry_delay);
    retry.mutable_retry_delay()->set_seconds(seconds.count());
    retry.mutable_retry_delay()->set_nanos(static_cast<int>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(retry_delay - seconds).count()));
    details.add_details()->PackFrom(retry);
  } else {
    return status;
  }
  details.set_code(static_cast<int>(status.error_code()));
  details.set_message(status.error_message());
  return grpc::Status(status.error_code(), status.error_message(), details.SerializeAsString());
}

}  // namespace frogger::server
