#include "frogger/v1/status_code_name.h"

#include <absl/status/status.h>

namespace frogger {

std::string status_code_name(grpc::StatusCode code) {
  std::string name = absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
  return name.empty() ? "UNKNOWN" : name;
}

}  // namespace frogger
