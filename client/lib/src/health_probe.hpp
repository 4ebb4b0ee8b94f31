#pragma once
// The standard health check (grpc.health.v1.Health/Check) over a generic stub. Its two messages
// are tiny (a string field 1; an enum field 1), so they are encoded here by hand: linking a
// second copy of health.proto's descriptors into programs that have one already would abort
// at start-up.

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

namespace frogger::client_detail {

/// The ServingStatus the server reported (1 = SERVING), or throws ClientError.
int check_health(const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& context,
                 const std::string& service);

}  // namespace frogger::client_detail
