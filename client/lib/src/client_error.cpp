#include "frogger/client/client_error.hpp"

namespace frogger {

ClientError::ClientError(const std::string& rpc, const grpc::Status& status)
    : std::runtime_error(rpc + ": " + status_code_name(status.error_code()) + ": " +
                         status.error_message()),
      code_(status.error_code()),
      server_message_(status.error_message()) {}

}  // namespace frogger
