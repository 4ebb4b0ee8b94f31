"""The generated frogger.v1 messages and stubs.

They are generated from proto/ at build time (CMake target ``frogger_python_stubs``, output in
``<build>/client/python/generated``) rather than checked in, so they always match the proto and
the local protoc. That directory must be on ``sys.path`` (``PYTHONPATH``).
"""

try:
    from frogger.v1 import frogger_pb2 as pb
    from frogger.v1 import frogger_pb2_grpc as pb_grpc
except ImportError as error:  # pragma: no cover - depends on the environment
    raise ImportError(
        "frogger_client needs the Python stubs generated from proto/frogger/v1/frogger.proto: "
        "build them with `cmake --build <build> --target frogger_python_stubs` and put "
        "<build>/client/python/generated on PYTHONPATH (" + str(error) + ")"
    ) from error

__all__ = ["pb", "pb_grpc"]
