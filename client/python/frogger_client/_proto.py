"""The generated frogger.v1 messages and stubs (frogger_client._generated).

They are generated from proto/frogger/v1/frogger.proto when the package is built (setup.py's
build_py), never checked in, so they always match the proto and the local protoc.
"""

try:
    from ._generated import frogger_pb2 as pb
    from ._generated import frogger_pb2_grpc as pb_grpc
except ImportError as error:  # pragma: no cover - a source checkout, not an installed package
    raise ImportError(
        "frogger_client: the generated modules (frogger_client._generated) are missing: this "
        "is the source tree, not an installed package. Install it with `pip install "
        "--no-build-isolation --no-deps ./client/python` (" + str(error) + ")") from error

__all__ = ["pb", "pb_grpc"]
