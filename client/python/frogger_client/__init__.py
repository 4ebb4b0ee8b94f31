"""frogger_client: Python client of the frogger grasp refinement server (gRPC API frogger.v1).

    import numpy as np
    import frogger_client as fc

    with fc.Client("127.0.0.1:50051") as client:
        robot = client.robot("allegro_rh")                    # or client.register_robot(urdf, hand)
        cup = client.register_object("cup.obj")               # or a built-in name / primitive
        results = client.refine(robot, cup, np.tile(robot.nominal_q, (8, 1)))
        good = results.q[results.feasible]

AsyncClient has the same methods as coroutines (grpc.aio). Errors are FroggerError(code, details)
carrying the gRPC status and the server's structured details: field_violations
(google.rpc.BadRequest) and retry_delay (google.rpc.RetryInfo); a batch that stops early raises
BatchError, whose ``partial`` keeps the candidates that were answered.
"""

from ._batching import AUTO
from ._proto import pb
from ._version import __version__
from .aio import AsyncClient
from .channel import make_aio_channel, make_channel, service_config, target_string
from .client import DEFAULT_CHUNK_SIZE, Client
from .errors import BatchError, FieldViolation, FroggerError
from .models import GraspObject, Robot
from .results import VIOLATION_NAMES, Picture, RefineResults, StreamedGrasp
from .streaming import RefineStream

__all__ = ["AUTO", "AsyncClient", "BatchError", "Client", "DEFAULT_CHUNK_SIZE", "FieldViolation",
           "FroggerError", "GraspObject", "Picture", "RefineResults", "RefineStream", "Robot",
           "StreamedGrasp", "VIOLATION_NAMES", "__version__", "make_aio_channel", "make_channel",
           "pb", "service_config", "target_string"]
