#include "frogger/client/client_error.hpp"

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace frogger {

ClientError::ClientError(const std::string& rpc, const grpc::Status& status)
    : std::runtime_error(rpc + ": " + status_code_name(status.error_code()) + ": " +
                         status.error_message()),
      code_(status.error_code()),
      server_message_(status.error_message()) {
  if (status.error_details().empty()) return;
  google::rpc::Status details;
  if (!details.ParseFromString(status.error_details())) return;  // not ours to judge: ignore
  for (const google::protobuf::Any& detail : details.details()) {
    google::rpc::BadRequest bad_request;
    google::rpc::RetryInfo retry;
    if (detail.Is<google::rpc::BadRequest>() && detail.UnpackTo(&bad_request)) {
      for (const auto& violation : bad_request.field_violations()) {
        field_violations_.push_back({violation.field(), violation.description()});
      }
    } else if (detail.Is<google::rpc::RetryInfo>() && detail.UnpackTo(&retry)) {
      retry_delay_ = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::seconds(retry.retry_delay().seconds()) +
          std::chrono::nanoseconds(retry.retry_delay().nanos()));
    }
  }
}

}  // namespace frogger
