"""The frogger gRPC client: register models, refine batches (numpy in, numpy out), stream."""

import queue
import threading
import time
from collections import deque
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import grpc
import numpy as np

from ._proto import pb, pb_grpc
from .channel import Target, make_channel
from .errors import FroggerError
from .models import (GraspObject, Robot, object_request_from_mesh, object_request_from_primitive,
                     robot_request_from_files)
from .results import RefineResults, results_from_messages
from .streaming import RefineStream

ModelRef = Union[str, Robot, GraspObject]
OptionsLike = Union[None, "pb.RefineOptions", Mapping]
PoseLike = Union[None, "pb.Pose", Tuple[Sequence[float], Sequence[float]]]
SimulationLike = Union[None, bool, "pb.SimulationOptions", Mapping]

# Codes after which a batch chunk is sent again: the call did not run (UNAVAILABLE), the queue
# was full (RESOURCE_EXHAUSTED), or the replica had not cached a model (NOT_FOUND, after
# registering it again).
_RETRYABLE = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.RESOURCE_EXHAUSTED,
              grpc.StatusCode.NOT_FOUND)


def _model_id(model: ModelRef) -> str:
    return model if isinstance(model, str) else model.id


def _refine_options(options: OptionsLike) -> "pb.RefineOptions":
    if options is None:
        return pb.RefineOptions()
    if isinstance(options, pb.RefineOptions):
        return options
    # Field names as in the proto, e.g. {"friction_coefficient": 0.5, "method": "METHOD_WU",
    # "tolerances": {"surface": 1e-3}}; protobuf rejects unknown names with a ValueError.
    return pb.RefineOptions(**dict(options))


def _simulation_options(simulation: SimulationLike) -> Optional["pb.SimulationOptions"]:
    if simulation is None or simulation is False:
        return None
    if simulation is True:
        return pb.SimulationOptions()
    if isinstance(simulation, pb.SimulationOptions):
        return simulation
    return pb.SimulationOptions(**dict(simulation))


def _pose(pose: PoseLike) -> Optional["pb.Pose"]:
    if pose is None or isinstance(pose, pb.Pose):
        return pose
    position, quaternion = pose
    x, y, z = (float(v) for v in position)
    w, qx, qy, qz = (float(v) for v in quaternion)
    return pb.Pose(position=pb.Vector3(x=x, y=y, z=z),
                   orientation=pb.Quaternion(w=w, x=qx, y=qy, z=qz))


def _candidate_matrix(candidates) -> np.ndarray:
    array = np.asarray(candidates, dtype=np.float64)
    if array.ndim == 1:
        array = array[np.newaxis, :]
    if array.ndim != 2 or array.shape[0] == 0:
        raise ValueError(f"candidates: expected an array of shape (N, nq) with N >= 1, got "
                         f"shape {array.shape}")
    return array


def _candidates(rows: np.ndarray) -> List["pb.Candidate"]:
    return [pb.Candidate(q=pb.JointVector(values=row.tolist())) for row in rows]


class Client:
    """A connection to a frogger server or to a set of interchangeable replicas.

    Args:
        target: "host:port", a list of "ip:port" replicas, or a resolver target such as
            "dns:///frogger-headless:50051" (calls are balanced round-robin, see channel.py).
        token: bearer token, sent as "authorization: Bearer <token>".
        root_certificates: PEM bytes of the CA for TLS; None for plaintext.
        timeout: default deadline of each RPC (s); None for none.
        max_attempts: attempts per batch chunk for retryable failures (UNAVAILABLE,
            RESOURCE_EXHAUSTED, NOT_FOUND after re-registering).

    The client remembers how it registered each model, so that a replica answering NOT_FOUND
    (it has never seen the model, or evicted it) gets it again without the caller noticing.
    Thread-safe: one client may serve several threads.
    """

    def __init__(self, target: Target = "127.0.0.1:50051", *, token: Optional[str] = None,
                 root_certificates: Optional[bytes] = None, timeout: Optional[float] = 120.0,
                 max_message_mb: int = 64, max_attempts: int = 8):
        if max_attempts < 1:
            raise ValueError(f"max_attempts {max_attempts}: must be at least 1")
        self._channel = make_channel(target, root_certificates=root_certificates,
                                     max_message_mb=max_message_mb)
        self._stub = pb_grpc.GraspServiceStub(self._channel)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self._timeout = timeout
        self._max_attempts = max_attempts
        self._lock = threading.Lock()
        self._robot_requests: Dict[str, "pb.RegisterRobotRequest"] = {}
        self._object_requests: Dict[str, "pb.RegisterObjectRequest"] = {}

    # -- connection ------------------------------------------------------------------------

    def wait_for_ready(self, timeout: float = 10.0) -> None:
        """Blocks until the channel is connected; FroggerError UNAVAILABLE after ``timeout`` s."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise FroggerError(grpc.StatusCode.UNAVAILABLE,
                               f"no server reachable within {timeout} s") from None

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def _unary(self, method, request, timeout: Optional[float]):
        try:
            return method(request, timeout=self._deadline(timeout), metadata=self._metadata)
        except grpc.RpcError as error:
            raise FroggerError.from_rpc_error(error) from None

    def _deadline(self, timeout: Optional[float]) -> Optional[float]:
        return self._timeout if timeout is None else timeout

    # -- models ----------------------------------------------------------------------------

    def register_robot(self, urdf_path: str, hand_spec_path: str, *,
                       mesh_dirs: Sequence[str] = (), timeout: Optional[float] = None) -> Robot:
        """Registers a robot from a URDF, its hand spec and the meshes the URDF references
        (looked up beside the URDF, its parent and ``mesh_dirs``; package:// is stripped)."""
        return self.register_robot_request(
            robot_request_from_files(urdf_path, hand_spec_path, mesh_dirs), timeout=timeout)

    def register_robot_request(self, request: "pb.RegisterRobotRequest", *,
                               timeout: Optional[float] = None) -> Robot:
        response = self._unary(self._stub.RegisterRobot, request, timeout)
        with self._lock:
            self._robot_requests[response.robot_id] = request
        return Robot.from_message(response.robot, response.already_registered)

    def register_object(self, mesh_path: str, *, scale: Optional[float] = None,
                        mesh_format: Optional[str] = None, convex_pieces: Sequence[str] = (),
                        timeout: Optional[float] = None) -> GraspObject:
        """Registers a mesh file (any format assimp reads); ``scale`` converts it to metres.
        ``convex_pieces``: files of its convex decomposition, for the physics check."""
        return self.register_object_request(
            object_request_from_mesh(mesh_path, scale, mesh_format, convex_pieces),
            timeout=timeout)

    def register_primitive(self, shape: str, *, timeout: Optional[float] = None,
                           **dimensions) -> GraspObject:
        """Registers an analytic solid, e.g. register_primitive("sphere", radius=0.04)."""
        return self.register_object_request(
            object_request_from_primitive(shape, **dimensions), timeout=timeout)

    def register_object_request(self, request: "pb.RegisterObjectRequest", *,
                                timeout: Optional[float] = None) -> GraspObject:
        response = self._unary(self._stub.RegisterObject, request, timeout)
        with self._lock:
            self._object_requests[response.object_id] = request
        return GraspObject.from_message(response.object, response.already_registered)

    def robot(self, robot: ModelRef, *, timeout: Optional[float] = None) -> Robot:
        """Describes a cached robot (canonical coordinate order, limits, fingertips)."""
        return Robot.from_message(self._unary(
            self._stub.GetRobot, pb.GetRobotRequest(robot_id=_model_id(robot)), timeout))

    def object(self, obj: ModelRef, *, timeout: Optional[float] = None) -> GraspObject:
        """Describes a cached object (bounding boxes, volume, warnings)."""
        return GraspObject.from_message(self._unary(
            self._stub.GetObject, pb.GetObjectRequest(object_id=_model_id(obj)), timeout))

    def list_models(self, *, timeout: Optional[float] = None
                    ) -> Tuple[List[Robot], List[GraspObject]]:
        """The robots and objects the server (one replica) has cached, built-ins first."""
        response = self._unary(self._stub.ListModels, pb.ListModelsRequest(), timeout)
        return ([Robot.from_message(r) for r in response.robots],
                [GraspObject.from_message(o) for o in response.objects])

    def _reregister(self, robot_id: str, object_id: str) -> bool:
        """Sends the registrations this client made for the two ids again (to whichever replica
        the channel picks). False when it registered neither (e.g. built-ins): nothing to do."""
        with self._lock:
            robot_request = self._robot_requests.get(robot_id)
            object_request = self._object_requests.get(object_id)
        if robot_request is not None:
            self._unary(self._stub.RegisterRobot, robot_request, None)
        if object_request is not None:
            self._unary(self._stub.RegisterObject, object_request, None)
        return robot_request is not None or object_request is not None

    # -- refinement ------------------------------------------------------------------------

    def refine(self, robot: ModelRef, obj: ModelRef, candidates, *,
               object_pose: PoseLike = None, options: OptionsLike = None,
               timeout: Optional[float] = None, chunk_size: Optional[int] = None,
               max_concurrent_rpcs: int = 8) -> RefineResults:
        """Refines candidates (N, nq) into RefineResults, row i belonging to candidate i.

        Args:
            robot, obj: ids (or the Robot / GraspObject of a registration).
            candidates: (N, nq) initial guesses in the robot's canonical coordinate order.
            object_pose: X_WO as a pb.Pose or (p_WO (m), quaternion (w, x, y, z)); None: identity.
            options: a pb.RefineOptions or a dict of its fields (see the proto).
            timeout: deadline of each RPC (s); default the client's.
            chunk_size: split the batch into RPCs of at most this many candidates, sent
                ``max_concurrent_rpcs`` at a time, so that replicas share it and a failed chunk
                is sent again alone. None: one RPC. A candidate's seed derives from its position
                in its RPC, so with the paper's random Hessian (HESSIAN_METHOD_PAPER) results
                depend on chunk_size; the default smooth Hessian is deterministic.

        Every candidate gets exactly one result. Raises FroggerError with the server's status
        (INVALID_ARGUMENT naming the field, NOT_FOUND, ...) once retries cannot help.
        """
        rows = _candidate_matrix(candidates)
        n = rows.shape[0]
        chunk_size = n if chunk_size is None else chunk_size
        if chunk_size < 1 or max_concurrent_rpcs < 1:
            raise ValueError("chunk_size and max_concurrent_rpcs must be at least 1")
        robot_id, object_id = _model_id(robot), _model_id(obj)
        template = pb.RefineRequest(robot_id=robot_id, object_id=object_id,
                                    options=_refine_options(options))
        pose = _pose(object_pose)
        if pose is not None:
            template.object_pose.CopyFrom(pose)

        started = time.monotonic()
        pending = deque((start, min(start + chunk_size, n)) for start in range(0, n, chunk_size))
        failures = {span: 0 for span in pending}
        results: List[Optional["pb.GraspResult"]] = [None] * n
        finished: "queue.Queue" = queue.Queue()
        in_flight: Dict[object, Tuple[int, int]] = {}
        rpcs = 0
        try:
            while pending or in_flight:
                while pending and len(in_flight) < max_concurrent_rpcs:
                    span = pending.popleft()
                    request = pb.RefineRequest()
                    request.CopyFrom(template)
                    request.candidates.extend(_candidates(rows[span[0]:span[1]]))
                    future = self._stub.Refine.future(
                        request, timeout=self._deadline(timeout), metadata=self._metadata)
                    in_flight[future] = span
                    future.add_done_callback(finished.put)
                    rpcs += 1
                future = finished.get()
                span = in_flight.pop(future)
                try:
                    response = future.result()
                except grpc.RpcError as rpc_error:
                    error = FroggerError.from_rpc_error(rpc_error)
                    failures[span] += 1
                    if error.code not in _RETRYABLE or failures[span] >= self._max_attempts:
                        raise error from None
                    if error.code == grpc.StatusCode.NOT_FOUND:
                        # The channel picks the replica of each registration, so it may hit one
                        # that has the model while the refine goes on to hit the one that lacks
                        # it (in lock step, with two replicas). Registering once more after each
                        # NOT_FOUND breaks that rhythm and covers n replicas in n retries.
                        for _ in range(failures[span]):
                            if not self._reregister(robot_id, object_id):
                                raise error from None
                    else:  # back off before asking again, more each time
                        time.sleep(min(1.0, 0.05 * 2 ** (failures[span] - 1)))
                    pending.append(span)
                    continue
                self._store(response, span, results)
        finally:
            for future in in_flight:
                future.cancel()
        return results_from_messages(results, time.monotonic() - started, rpcs)

    @staticmethod
    def _store(response: "pb.RefineResponse", span: Tuple[int, int],
               results: List[Optional["pb.GraspResult"]]) -> None:
        start, stop = span
        if len(response.results) != stop - start:
            raise FroggerError(grpc.StatusCode.DATA_LOSS,
                               f"candidates [{start}, {stop}): {len(response.results)} results "
                               f"for {stop - start} candidates")
        for offset, result in enumerate(response.results):
            index = start + offset
            if results[index] is not None:  # cannot happen: each span is stored once
                raise FroggerError(grpc.StatusCode.INTERNAL, f"candidate {index}: two results")
            # The server numbers candidates within its RPC; renumber them within the batch.
            result.candidate_index = index
            results[index] = result

    def evaluate(self, robot: ModelRef, obj: ModelRef, grasps, *, object_pose: PoseLike = None,
                 options: OptionsLike = None, simulation: SimulationLike = None,
                 timeout: Optional[float] = None) -> RefineResults:
        """Metrics and constraint violations of grasps (N, nq) as given, no refinement.

        simulation: also run the MuJoCo physics check on each grasp (shaky pickup and
        six-gravity test; about a second per grasp on the server): True for the defaults, a
        SimulationOptions message or a dict of its fields, e.g. {"seed": 3, "squeeze_depth":
        0.004}. Outcomes in RefineResults.shaky_pickup_success / gravity_success, details in
        messages[i].simulation."""
        rows = _candidate_matrix(grasps)
        request = pb.EvaluateRequest(robot_id=_model_id(robot), object_id=_model_id(obj),
                                     options=_refine_options(options), grasps=_candidates(rows))
        simulation_options = _simulation_options(simulation)
        if simulation_options is not None:
            request.simulation.CopyFrom(simulation_options)
        pose = _pose(object_pose)
        if pose is not None:
            request.object_pose.CopyFrom(pose)
        started = time.monotonic()
        try:
            response = self._unary(self._stub.Evaluate, request, timeout)
        except FroggerError as error:
            if error.code != grpc.StatusCode.NOT_FOUND or not self._reregister(
                    request.robot_id, request.object_id):
                raise
            response = self._unary(self._stub.Evaluate, request, timeout)
        return results_from_messages(list(response.results), time.monotonic() - started, 1)

    def refine_stream(self, robot: ModelRef, obj: ModelRef, candidates: Iterable, *,
                      in_flight: int = 32, object_pose: PoseLike = None,
                      options: OptionsLike = None,
                      timeout: Optional[float] = None) -> RefineStream:
        """Streams candidates and yields StreamedGrasp answers as they are done.

        ``candidates`` is any iterable of (nq,) rows or (B, nq) batches (e.g. a generator that
        samples on a GPU); it is consumed lazily, keeping at most ``in_flight`` candidates sent
        and unanswered. Answers may come out of order: StreamedGrasp.index is the candidate's
        position in the stream. A bad candidate is answered in band (StreamedGrasp.error) and
        the stream goes on; a bad setup raises FroggerError. ``timeout`` bounds the whole
        stream (s; default the client's).
        """
        robot_id, object_id = _model_id(robot), _model_id(obj)
        setup = pb.RefineSetup(robot_id=robot_id, object_id=object_id,
                               options=_refine_options(options))
        pose = _pose(object_pose)
        if pose is not None:
            setup.object_pose.CopyFrom(pose)

        def start_call(requests):
            return self._stub.RefineStream(requests, timeout=self._deadline(timeout),
                                           metadata=self._metadata)

        return RefineStream(start_call, setup, candidates, in_flight,
                            reregister=lambda: self._reregister(robot_id, object_id))
