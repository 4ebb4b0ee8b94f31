#include "health_probe.hpp"

#include <future>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>

#include "frogger/client/client_error.hpp"

namespace frogger::client_detail {

namespace {

void append_varint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>((value & 0x7F) | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<char>(value));
}

// HealthCheckResponse { ServingStatus status = 1; }: the varint of field 1 (0 when absent).
int parse_status(const std::string& bytes) {
  std::size_t at = 0;
  auto varint = [&](std::uint64_t& value) {
    value = 0;
    for (int shift = 0; at < bytes.size() && shift < 64; shift += 7) {
      const auto byte = static_cast<unsigned char>(bytes[at++]);
      value |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
      if ((byte & 0x80) == 0) return true;
    }
    return false;
  };
  while (at < bytes.size()) {
    std::uint64_t tag = 0;
    if (!varint(tag)) break;
    const auto wire_type = tag & 7;
    if (tag >> 3 == 1 && wire_type == 0) {
      std::uint64_t value = 0;
      return varint(value) ? static_cast<int>(value) : 0;
    }
    // Skip unknown fields (varint or length-delimited are all a Health response may hold).
    std::uint64_t skip = 0;
    if (!varint(skip)) break;
    if (wire_type == 2) at += skip;
  }
  return 0;
}

}  // namespace

int check_health(const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext& context,
                 const std::string& service) {
  std::string request_bytes;
  if (!service.empty()) {  // HealthCheckRequest { string service = 1; }
    request_bytes.push_back(0x0A);
    append_varint(request_bytes, service.size());
    request_bytes += service;
  }
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  grpc::GenericStub stub(channel);
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request,
                 &response, [&done](grpc::Status status) { done.set_value(std::move(status)); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) throw ClientError("Health.Check", status);
  std::vector<grpc::Slice> slices;
  std::string bytes;
  if (response.Dump(&slices).ok()) {
    for (const grpc::Slice& part : slices) {
      bytes.append(reinterpret_cast<const char*>(part.begin()), part.size());
    }
  }
  return parse_status(bytes);
}

}  // namespace frogger::client_detail
