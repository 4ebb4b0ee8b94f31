"""The standard gRPC health service (grpc.health.v1.Health/Check) that frogger-server runs.

Its two messages are declared here from the upstream health.proto's definitions (field numbers
and the ServingStatus enum) in a private descriptor pool, so the client needs neither the
grpcio-health-checking package (not in Debian) nor generated code, and cannot collide with a
copy of the same messages that another library registers in the default pool.
"""

from google.protobuf import descriptor_pb2, descriptor_pool

try:  # protobuf >= 4.21 (Debian bookworm's python3-protobuf)
    from google.protobuf.message_factory import GetMessageClass as _message_class
except ImportError:  # pragma: no cover - older protobuf
    from google.protobuf.message_factory import MessageFactory as _MessageFactory

    def _message_class(descriptor):
        return _MessageFactory(descriptor.file.pool).GetPrototype(descriptor)

CHECK_METHOD = "/grpc.health.v1.Health/Check"


def _build():
    proto = descriptor_pb2.FileDescriptorProto(name="frogger_client/health.proto",
                                               package="grpc.health.v1", syntax="proto3")
    request = proto.message_type.add(name="HealthCheckRequest")
    request.field.add(name="service", number=1, type=descriptor_pb2.FieldDescriptorProto.TYPE_STRING,
                      label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
    response = proto.message_type.add(name="HealthCheckResponse")
    status = response.enum_type.add(name="ServingStatus")
    for number, name in enumerate(("UNKNOWN", "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN")):
        status.value.add(name=name, number=number)
    response.field.add(name="status", number=1, type=descriptor_pb2.FieldDescriptorProto.TYPE_ENUM,
                       type_name=".grpc.health.v1.HealthCheckResponse.ServingStatus",
                       label=descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
    pool = descriptor_pool.DescriptorPool()
    pool.Add(proto)
    return (_message_class(pool.FindMessageTypeByName("grpc.health.v1.HealthCheckRequest")),
            _message_class(pool.FindMessageTypeByName("grpc.health.v1.HealthCheckResponse")))


HealthCheckRequest, HealthCheckResponse = _build()


def status_name(response) -> str:
    """"SERVING", "NOT_SERVING", "SERVICE_UNKNOWN" or "UNKNOWN"."""
    return HealthCheckResponse.ServingStatus.Name(response.status)
