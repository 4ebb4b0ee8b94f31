#pragma once
// The standard health check (grpc.health.v1.Health/Check) over a generic stub, its messages
// from health_wire.proto: the upstream field numbers in a private package, so that a program
// that compiles grpc.health.v1 itself can link this client too.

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
