#pragma once
// ParseErrorInterceptor: a request message that is not valid protobuf is bad input, so it gets
// INVALID_ARGUMENT naming the request, not gRPC's default INTERNAL with an empty message.
//
// gRPC's synchronous server deserializes a unary (or server-streaming) request before any
// handler runs and, when that fails, answers INTERNAL itself; the handler never sees the call.
// This server interceptor notices the failure (the received message is null at
// POST_RECV_MESSAGE, which for these call types happens only when parsing failed) and rewrites
// the status at PRE_SEND_STATUS, with a google.rpc.BadRequest for the field "request"
// (error_details.hpp). Bidirectional streams (RefineStream) are not covered: there a null
// message also means the client finished writing, and the handler sees the failed Read.

#include <atomic>
#include <cstdint>
#include <memory>

#include <grpcpp/support/server_interceptor.h>

namespace frogger::server {

class ParseErrorInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

  /// Requests answered INVALID_ARGUMENT because they did not parse (shared with every
  /// interceptor this factory made; outlives the factory, which gRPC owns).
  std::shared_ptr<const std::atomic<std::uint64_t>> counter() const { return unparseable_; }

 private:
  std::shared_ptr<std::atomic<std::uint64_t>> unparseable_ =
      std::make_shared<std::atomic<std::uint64_t>>(0);
};

}  // namespace frogger::server
