"""frogger_client: Python client of the frogger grasp refinement server (gRPC API frogger.v1).

    import numpy as np
    import frogger_client as fc

    with fc.Client("127.0.0.1:50051") as client:
        robot = client.robot("allegro_rh")                    # or client.register_robot(urdf, hand)
        cup = client.register_object("cup.obj")               # or a built-in name / primitive
        results = client.refine(robot, cup, np.tile(robot.nominal_q, (8, 1)))
        good = results.q[results.feasible]

Errors are FroggerError(code, details) carrying the gRPC status, and the server's structured
details: field_violations (google.rpc.BadRequest) and retry_delay (google.rpc.RetryInfo).
"""

from ._proto import pb
from .channel import make_channel, service_config, target_string
from .client import Client
from .errors import FieldViolation, FroggerError
from .models import GraspObject, Robot
from .results import VIOLATION_NAMES, RefineResults, StreamedGrasp
from .streaming import RefineStream

__all__ = ["Client", "FieldViolation", "FroggerError", "GraspObject", "RefineResults", "RefineStream", "Robot",
           "StreamedGrasp", "VIOLATION_NAMES", "make_channel", "pb", "service_config",
           "target_string"]
