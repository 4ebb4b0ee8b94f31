#include "health_probe.hpp"

#include <future>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>

#include "frogger/client/client_error.hpp"
#include "frogger/client/health_wire.pb.h"

namespace frogger::client_detail {

namespace health_wire = frogger::client::health_wire;

int check_health(const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& context,
                 const std::string& service) {
  health_wire::HealthCheckRequest request;
  request.set_service(service);
  grpc::Slice slice(request.SerializeAsString());
  grpc::ByteBuffer request_bytes(&slice, 1);
  grpc::ByteBuffer response_bytes;
  grpc::GenericStub stub(channel);
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request_bytes, &response_bytes,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) throw ClientError("Health.Check", status);
  std::vector<grpc::Slice> slices;
  std::string bytes;
  if (response_bytes.Dump(&slices).ok()) {
    for (const grpc::Slice& part : slices) bytes.append(reinterpret_cast<const char*>(part.begin()), part.size());
  }
  health_wire::HealthCheckResponse response;
  if (!response.ParseFromString(bytes)) {
    throw ClientError("Health.Check",
                      grpc::Status(grpc::StatusCode::INTERNAL, "the health response is not a HealthCheckResponse"));
  }
  return static_cast<int>(response.status());
}

}  // namespace frogger::client_detail
