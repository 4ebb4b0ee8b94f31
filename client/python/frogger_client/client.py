"""The blocking frogger gRPC client: health, models, refine (chunked), refine_stream, generate,
evaluate; numpy in, numpy out. AsyncClient (aio.py) has the same methods for asyncio."""

import queue
import re
import threading
import time
from typing import Dict, Iterable, List, Optional, Sequence, Tuple, Union

import grpc
import numpy as np

from . import _health
from ._batching import AUTO, ChunkPlan, Deadline, Span, store_chunk
from ._inputs import (COORDINATE_BOUND, OptionsLike, PoseLike, SimulationLike, candidate_matrix,
                      candidate_messages, candidate_rows, pose, refine_options,
                      simulation_options)
from ._progress import OnResult, Progress
from ._proto import pb, pb_grpc
from ._replicas import host_of, replica_addresses
from .channel import Target, make_channel, replica_channel, target_string
from .errors import BatchError, FieldViolation, FroggerError, unreachable
from .models import (GraspObject, Robot, object_request_from_mesh, object_request_from_primitive,
                     robot_request_from_files)
from .observations import ReconstructionLike, depth_source, point_cloud_source
from .results import Picture, RefineResults, StreamedGrasp, results_from_messages
from .streaming import RefineStream

ModelRef = Union[str, Robot, GraspObject]

#: Candidates per Refine/Evaluate RPC when chunk_size is not given: 8 such chunks in flight
#: (2048 candidates) stay well within a server's default queue of 4096.
DEFAULT_CHUNK_SIZE = 256


#: Render calls a server refuses because it is drawing other pictures (RESOURCE_EXHAUSTED with
#: a retry delay: frogger-server --max-renders) are sent again after the delay, at most this often.
RENDER_ATTEMPTS = 60


def render_retry_delay(error: FroggerError, attempt: int) -> Optional[float]:
    """Seconds to wait before sending a refused Render again, or None to give up (any other
    error, a RESOURCE_EXHAUSTED without a retry delay, or the last attempt)."""
    if (error.code != grpc.StatusCode.RESOURCE_EXHAUSTED or error.retry_delay is None
            or attempt >= RENDER_ATTEMPTS):
        return None
    return min(max(error.retry_delay, 0.05), 5.0)


def model_id(model: ModelRef) -> str:
    return model if isinstance(model, str) else model.id


def renumbered(error: FroggerError, span: Span) -> FroggerError:
    """The server names candidates by their index in its RPC ("candidates[3].q: ..."); a chunk
    starting at ``span[0]`` names them by their index in the whole batch instead."""
    start = span[0]
    if start == 0:
        return error

    def shift(text: str) -> str:
        return re.sub(r"\b(candidates|grasps)\[(\d+)\]",
                      lambda m: f"{m.group(1)}[{start + int(m.group(2))}]", text)

    return FroggerError(error.code, shift(error.details),
                        [FieldViolation(shift(v.field), v.description)
                         for v in error.field_violations], error.retry_delay)


class ClientCore:
    """What the blocking and the asyncio client share: options, remembered registrations,
    cached robot descriptions, and the requests built from Python values."""

    def __init__(self, target: Target, token: Optional[str], timeout: Optional[float],
                 timeout_per_candidate: float, max_attempts: int,
                 root_certificates: Optional[bytes] = None, max_message_mb: int = 64):
        if max_attempts < 1:
            raise ValueError(f"max_attempts {max_attempts}: must be at least 1")
        if timeout is not None and not timeout > 0:
            raise ValueError(f"timeout {timeout!r}: must be > 0 s or None (no limit)")
        self.target = target_string(target)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self._timeout = timeout
        self._timeout_per_candidate = float(timeout_per_candidate)
        self._max_attempts = max_attempts
        self._lock = threading.Lock()
        self._robot_requests: Dict[str, "pb.RegisterRobotRequest"] = {}
        self._object_requests: Dict[str, "pb.RegisterObjectRequest"] = {}
        self._robots: Dict[str, Robot] = {}
        self._root_certificates = root_certificates
        self._max_message_mb = max_message_mb
        # address -> (channel, stub) of each replica, for re-registration (see _replicas.py)
        self._replicas: Dict[str, Tuple[object, object]] = {}

    def _attach(self, channel) -> None:
        """Uses ``channel`` (blocking or grpc.aio): the service stub and the health probe on it."""
        self._channel = channel
        self._stub = pb_grpc.GraspServiceStub(channel)
        self._health_check = channel.unary_unary(
            _health.CHECK_METHOD, request_serializer=_health.HealthCheckRequest.SerializeToString,
            response_deserializer=_health.HealthCheckResponse.FromString)

    def _error(self, rpc_error: grpc.RpcError) -> FroggerError:
        return unreachable(FroggerError.from_rpc_error(rpc_error), self.target)

    def _deadline(self, timeout) -> Deadline:
        return Deadline(timeout, self._timeout, self._timeout_per_candidate)

    def _unary_timeout(self, timeout) -> Optional[float]:
        return self._deadline(timeout).for_rpc(0)

    def _remember_robot(self, request, response) -> Robot:
        robot = Robot.from_message(response.robot, response.already_registered)
        with self._lock:
            self._robot_requests[response.robot_id] = request
            self._robots[robot.id] = robot
        return robot

    def _remember_object(self, request, response) -> GraspObject:
        with self._lock:
            self._object_requests[response.object_id] = request
        return GraspObject.from_message(response.object, response.already_registered)

    def _registrations(self, robot_id: str, object_id: str):
        with self._lock:
            return self._robot_requests.get(robot_id), self._object_requests.get(object_id)

    def _reregistrations(self, robot_id: str, object_id: str) -> List[Tuple[str, object]]:
        """(RPC name, request) of each remembered registration among the two ids."""
        robot_request, object_request = self._registrations(robot_id, object_id)
        return [(name, request) for name, request in (("RegisterRobot", robot_request),
                                                      ("RegisterObject", object_request))
                if request is not None]

    def _replica_stubs(self, api) -> Tuple[Optional[List[Tuple[str, object]]], List[object]]:
        """(address, stub) of every replica the target resolves to now (None: the target cannot
        be enumerated), each through its own pick_first channel, kept for later; and the
        channels of replicas no longer resolved, for the caller to close."""
        addresses = replica_addresses(self.target)
        if addresses is None:
            return None, []
        server_name = host_of(self.target)
        with self._lock:
            stale = [self._replicas.pop(a)[0] for a in list(self._replicas) if a not in addresses]
            for address in addresses:
                if address not in self._replicas:
                    channel = replica_channel(api, address, self._root_certificates,
                                              self._max_message_mb, server_name)
                    self._replicas[address] = (channel, pb_grpc.GraspServiceStub(channel))
            return [(a, self._replicas[a][1]) for a in addresses], stale

    def _replicas_registered(self, outcomes: List[Tuple[str, Optional[grpc.RpcError]]]) -> None:
        """Raises the first failure when no replica took the registrations (all down)."""
        failed = {address for address, error in outcomes if error is not None}
        addresses = {address for address, _ in outcomes}
        if addresses and failed == addresses:
            error = next(error for _, error in outcomes if error is not None)
            raise self._error(error)

    def _cached_robot(self, robot: ModelRef) -> Optional[Robot]:
        if isinstance(robot, Robot):
            return robot
        with self._lock:
            return self._robots.get(model_id(robot))

    def _cache_robot(self, robot: Robot) -> Robot:
        with self._lock:
            self._robots[robot.id] = robot
        return robot

    @staticmethod
    def _check_width(rows: np.ndarray, robot: Robot, what: str) -> None:
        if rows.shape[1] != robot.nq:
            raise ValueError(f"{what}[0]: expected {robot.nq} values (robot '{robot.id}'), got "
                             f"{rows.shape[1]}")

    @staticmethod
    def _template(message_type, robot: ModelRef, obj: ModelRef, object_pose: PoseLike,
                  options: OptionsLike):
        message = message_type(robot_id=model_id(robot), object_id=model_id(obj),
                               options=refine_options(options))
        where = pose(object_pose)
        if where is not None:
            message.object_pose.CopyFrom(where)
        return message

    def _render_request(self, robot, obj, grasp, object_pose, options, width, height, columns,
                        squeezed) -> "pb.RenderRequest":
        q = np.asarray(grasp, dtype=np.float64)
        if q.ndim != 1 or q.size == 0:
            raise ValueError(f"grasp: expected one configuration of shape (nq,), got shape "
                             f"{q.shape}")
        known = self._cached_robot(robot)
        if known is not None and q.size != known.nq:
            raise ValueError(f"grasp.q: expected {known.nq} values (robot '{known.id}'), got "
                             f"{q.size}")
        bad = ~np.isfinite(q) | (np.abs(q) > COORDINATE_BOUND)
        if bad.any():
            i = int(np.argmax(bad))
            reason = "not finite" if not np.isfinite(q[i]) else f"outside ±{COORDINATE_BOUND:g}"
            raise ValueError(f"grasp.q[{i}]: {q[i]!r} is {reason}")
        request = self._template(pb.RenderRequest, robot, obj, object_pose, options)
        request.grasp.q.values.extend(q.tolist())
        for name, value in (("view_width", width), ("view_height", height), ("columns", columns)):
            if value is not None:
                if int(value) != value or not 0 <= value < 2 ** 32:
                    raise ValueError(f"{name}: {value!r} is not a pixel count")
                setattr(request, name, int(value))
        request.squeezed = bool(squeezed)
        return request

    @staticmethod
    def _point_cloud_request(points, normals, viewpoints, view_of_point,
                             options) -> "pb.RegisterObjectRequest":
        return pb.RegisterObjectRequest(point_cloud=point_cloud_source(
            points, normals, viewpoints, view_of_point, options))

    @staticmethod
    def _depth_request(depth, K, X_WC, mask, crop, options) -> "pb.RegisterObjectRequest":
        return pb.RegisterObjectRequest(depth=depth_source(depth, K, X_WC, mask, crop, options))

    def _evaluate_template(self, robot, obj, object_pose, options, simulation):
        template = self._template(pb.EvaluateRequest, robot, obj, object_pose, options)
        sim = simulation_options(simulation)
        if sim is not None:
            template.simulation.CopyFrom(sim)
        return template

    def _generate_request(self, robot, obj, n: int, seed: Optional[int], object_pose, options,
                          time_limit: Optional[float]) -> "pb.GenerateRequest":
        if not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n {n!r}: the number of grasps must be an integer >= 1")
        request = self._template(pb.GenerateRequest, robot, obj, object_pose, options)
        request.num_grasps = int(n)
        if seed is not None:
            request.options.seed = int(seed)
        if time_limit is not None:
            request.time_limit = float(time_limit)
        return request

    def _generate_timeout(self, timeout, request) -> Deadline:
        if timeout is not AUTO:
            return self._deadline(timeout)
        limit = request.time_limit if request.HasField("time_limit") else 60.0
        return Deadline(AUTO, None if self._timeout is None else self._timeout + limit, 0.0)

    @staticmethod
    def _chunk_request(template, field: str, rows: np.ndarray, span: Span):
        request = type(template)()
        request.CopyFrom(template)
        getattr(request, field).extend(candidate_messages(rows[span[0]:span[1]]))
        return request

    @staticmethod
    def _finish(results: List, started: float, plan: ChunkPlan, robot: Robot,
                template, error: Optional[FroggerError] = None) -> RefineResults:
        done = [i for i, r in enumerate(results) if r is not None]
        context = dict(robot_id=template.robot_id, object_id=template.object_id,
                       options=template.options, coordinate_names=robot.coordinate_names,
                       object_pose=template.object_pose)
        answered = results_from_messages([results[i] for i in done], time.monotonic() - started,
                                         plan.rpcs, nq=robot.nq, fingertips=len(robot.fingertips),
                                         indices=done, **context)
        if error is None:
            return answered
        missing = [i for i, r in enumerate(results) if r is None]
        return BatchError(error, answered, missing)

    @staticmethod
    def _generated(responses, started: float, robot: Robot, request) -> RefineResults:
        return results_from_messages(
            [r.result for r in responses], time.monotonic() - started, 1, nq=robot.nq,
            fingertips=len(robot.fingertips), indices=[r.result.candidate_index for r in responses],
            solves=np.asarray([r.solves for r in responses], dtype=np.int64),
            trial_time=np.asarray([r.trial_time for r in responses], dtype=np.float64),
            robot_id=request.robot_id, object_id=request.object_id, options=request.options,
            coordinate_names=robot.coordinate_names, object_pose=request.object_pose)


class Client(ClientCore):
    """A connection to a frogger server or to a set of interchangeable replicas.

    Args:
        target: "host:port", a list of "ip:port" replicas, or a resolver target such as
            "dns:///frogger-headless:50051" (calls are balanced round-robin, see channel.py).
        token: bearer token, sent as "authorization: Bearer <token>".
        root_certificates: PEM bytes of the CA for TLS; None for plaintext.
        timeout: the base deadline of an RPC (s); None: no deadlines by default.
        timeout_per_candidate: added to an RPC's deadline per candidate it carries (s), so a
            call's default deadline scales with its batch.
        max_attempts: attempts per batch chunk for retryable failures (UNAVAILABLE,
            RESOURCE_EXHAUSTED with a RetryInfo, NOT_FOUND after re-registering).

    Every call takes ``timeout``: AUTO (default: timeout + timeout_per_candidate × candidates
    per RPC), a number of seconds for the whole call, or None for no limit.

    The client remembers how it registered each model, so that a replica answering NOT_FOUND
    (it has never seen the model, or evicted it) gets it again without the caller noticing.
    Thread-safe: one client may serve several threads.
    """

    def __init__(self, target: Target = "127.0.0.1:50051", *, token: Optional[str] = None,
                 root_certificates: Optional[bytes] = None, timeout: Optional[float] = 60.0,
                 timeout_per_candidate: float = 5.0, max_message_mb: int = 64,
                 max_attempts: int = 8):
        super().__init__(target, token, timeout, timeout_per_candidate, max_attempts,
                         root_certificates, max_message_mb)
        self._attach(make_channel(target, root_certificates=root_certificates, max_message_mb=max_message_mb))

    # -- connection ------------------------------------------------------------------------

    def wait_for_ready(self, timeout: float = 10.0) -> None:
        """Blocks until the channel is connected; FroggerError UNAVAILABLE after ``timeout`` s."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise FroggerError(grpc.StatusCode.UNAVAILABLE,
                               f"no frogger server reachable at {self.target} within "
                               f"{timeout} s") from None

    def health(self, service: str = "", *, timeout: Optional[float] = 10.0) -> str:
        """The server's gRPC health status: "SERVING", "NOT_SERVING" (draining or overloaded),
        "SERVICE_UNKNOWN" or "UNKNOWN". ``service``: "" (the whole server) or
        "frogger.v1.GraspService". FroggerError UNAVAILABLE when no server answers."""
        try:
            response = self._health_check(_health.HealthCheckRequest(service=service),
                                          timeout=timeout, metadata=self._metadata)
        except grpc.RpcError as error:
            raised = self._error(error)
            if raised.code == grpc.StatusCode.NOT_FOUND:  # the health service's "unknown service"
                return "SERVICE_UNKNOWN"
            raise raised from None
        return _health.status_name(response)

    def close(self) -> None:
        self._channel.close()
        with self._lock:
            replicas, self._replicas = list(self._replicas.values()), {}
        for channel, _ in replicas:
            channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def _unary(self, method, request, timeout=AUTO):
        try:
            return method(request, timeout=self._unary_timeout(timeout), metadata=self._metadata)
        except grpc.RpcError as error:
            raise self._error(error) from None

    # -- models ----------------------------------------------------------------------------

    def register_robot(self, urdf_path: str, hand_spec_path: str, *,
                       mesh_dirs: Sequence[str] = (), timeout=AUTO) -> Robot:
        """Registers a robot from a URDF, its hand spec and the meshes the URDF references
        (looked up beside the URDF, its parent and ``mesh_dirs``; package:// is stripped)."""
        return self.register_robot_request(
            robot_request_from_files(urdf_path, hand_spec_path, mesh_dirs), timeout=timeout)

    def register_robot_request(self, request: "pb.RegisterRobotRequest", *,
                               timeout=AUTO) -> Robot:
        return self._remember_robot(request, self._unary(self._stub.RegisterRobot, request, timeout))

    def register_object(self, mesh_path: str, *, scale: Optional[float] = None,
                        mesh_format: Optional[str] = None, convex_pieces: Sequence[str] = (),
                        timeout=AUTO) -> GraspObject:
        """Registers a mesh file (any format assimp reads); ``scale`` converts it to metres.
        ``convex_pieces``: files of its convex decomposition, for the physics check."""
        return self.register_object_request(
            object_request_from_mesh(mesh_path, scale, mesh_format, convex_pieces),
            timeout=timeout)

    def register_primitive(self, shape: str, *, timeout=AUTO, **dimensions) -> GraspObject:
        """Registers an analytic solid, e.g. register_primitive("sphere", radius=0.04)."""
        return self.register_object_request(
            object_request_from_primitive(shape, **dimensions), timeout=timeout)

    def register_object_request(self, request: "pb.RegisterObjectRequest", *,
                                timeout=AUTO) -> GraspObject:
        return self._remember_object(request,
                                     self._unary(self._stub.RegisterObject, request, timeout))

    def register_point_cloud(self, points, normals=None, *, viewpoints=None, view_of_point=None,
                             options: ReconstructionLike = None, timeout=AUTO) -> GraspObject:
        """Registers an observed object: ``points`` (N, 3) in the object frame (m), ``normals``
        None (estimated by the server) or (N, 3) outward; ``viewpoints`` the camera position(s)
        (3,) or (V, 3) (m), ``view_of_point`` None or (N,) indices into them; ``options`` a
        ReconstructionOptions or a dict (grid_resolution, neighbours, outlier_std_ratio).
        Shapes and finiteness are checked here (ValueError naming the field and the row); the
        server reconstructs a closed surface, reported in ``message.report.point_cloud``."""
        return self.register_object_request(self._point_cloud_request(
            points, normals, viewpoints, view_of_point, options), timeout=timeout)

    def register_depth(self, depth, K, X_WC, *, mask=None, crop=None,
                       options: ReconstructionLike = None, timeout=AUTO) -> GraspObject:
        """Registers an object seen in depth images: ``depth`` (H, W) in m (0, NaN, +inf: no
        return) with its intrinsics ``K`` (3, 3) and camera pose ``X_WC`` (4 × 4, a pb.Pose or
        (p, (w, x, y, z)); OpenCV camera axes), or several views as (V, H, W) / a list with as
        many K and X_WC; the world frame W becomes the object frame. ``mask`` (H, W) nonzero =
        use the pixel; ``crop`` (min (3,), max (3,)) a box in W. Checked here like
        register_point_cloud (``views[v].depth[i]`` names a bad pixel)."""
        return self.register_object_request(self._depth_request(
            depth, K, X_WC, mask, crop, options), timeout=timeout)

    def robot(self, robot: ModelRef, *, timeout=AUTO) -> Robot:
        """Describes a cached robot (canonical coordinate order, limits, fingertips)."""
        robot_id = model_id(robot)
        try:
            message = self._unary(self._stub.GetRobot, pb.GetRobotRequest(robot_id=robot_id),
                                  timeout)
        except FroggerError as error:
            request, _ = self._registrations(robot_id, "")
            if error.code != grpc.StatusCode.NOT_FOUND or request is None:
                raise
            return self.register_robot_request(request, timeout=timeout)
        return self._cache_robot(Robot.from_message(message))

    def object(self, obj: ModelRef, *, timeout=AUTO) -> GraspObject:
        """Describes a cached object (bounding boxes, volume, warnings)."""
        return GraspObject.from_message(self._unary(
            self._stub.GetObject, pb.GetObjectRequest(object_id=model_id(obj)), timeout))

    def list_models(self, *, timeout=AUTO) -> Tuple[List[Robot], List[GraspObject]]:
        """The robots and objects the server (one replica) has cached, built-ins first."""
        response = self._unary(self._stub.ListModels, pb.ListModelsRequest(), timeout)
        return ([Robot.from_message(r) for r in response.robots],
                [GraspObject.from_message(o) for o in response.objects])

    def _robot_info(self, robot: ModelRef) -> Robot:
        return self._cached_robot(robot) or self.robot(robot)

    # -- pictures --------------------------------------------------------------------------

    def render(self, robot: ModelRef, obj: ModelRef, grasp, *, object_pose: PoseLike = None,
               options: OptionsLike = None, width: Optional[int] = None,
               height: Optional[int] = None, columns: Optional[int] = None,
               squeezed: bool = False, timeout=AUTO) -> Picture:
        """A picture of one grasp (nq,) — e.g. ``results.q[i]`` — as ``frogger render`` draws
        it: the scene from four viewpoints (``columns`` per row, default 2), ``width`` ×
        ``height`` px each (16 to 1024; default 480 × 360), contact points and inward normals
        marked; ``squeezed``: after the simulated squeeze. FroggerError UNIMPLEMENTED from a
        server built without MuJoCo and OSMesa."""
        request = self._render_request(robot, obj, grasp, object_pose, options, width, height,
                                       columns, squeezed)
        deadline = self._deadline(timeout)
        for attempt in range(1, RENDER_ATTEMPTS + 1):
            rpc_timeout = timeout if deadline.auto else deadline.for_rpc(0)
            try:
                return Picture.from_message(self._with_models(self._stub.Render, request,
                                                              rpc_timeout))
            except FroggerError as error:
                delay = render_retry_delay(error, attempt)
                if delay is None:
                    raise
            time.sleep(delay)
        raise AssertionError("unreachable")  # render_retry_delay gives None on the last attempt

    def _reregister(self, robot_id: str, object_id: str) -> bool:
        """Sends the registrations this client made for the two ids again, to EVERY replica the
        target resolves to (each through its own channel, all at once; a replica that is down
        is passed over), so that the one that answered NOT_FOUND has them whichever replica
        the balanced channel picks next. Targets that cannot be enumerated (unix:, ...) get
        them through the balanced channel. False when it registered neither (e.g. built-ins):
        nothing to do. FroggerError when no replica took them."""
        calls = self._reregistrations(robot_id, object_id)
        if not calls:
            return False
        stubs, stale = self._replica_stubs(grpc)
        for channel in stale:
            channel.close()
        if stubs is None:
            for name, request in calls:
                self._unary(getattr(self._stub, name), request)
            return True
        timeout = self._unary_timeout(AUTO)
        futures = [(address, getattr(stub, name).future(request, timeout=timeout,
                                                        metadata=self._metadata))
                   for address, stub in stubs for name, request in calls]
        outcomes = []
        for address, future in futures:
            try:
                future.result()
                outcomes.append((address, None))
            except grpc.RpcError as error:
                outcomes.append((address, error))
        self._replicas_registered(outcomes)
        return True

    def _with_models(self, method, request, timeout=AUTO):
        """A unary call; on NOT_FOUND for a model this client registered, registers it on
        every replica again and calls once more."""
        try:
            return self._unary(method, request, timeout)
        except FroggerError as error:
            if (error.code != grpc.StatusCode.NOT_FOUND
                    or not self._reregister(request.robot_id, request.object_id)):
                raise
        return self._unary(method, request, timeout)

    # -- batches ---------------------------------------------------------------------------

    def refine(self, robot: ModelRef, obj: ModelRef, candidates, *,
               object_pose: PoseLike = None, options: OptionsLike = None, timeout=AUTO,
               chunk_size: Optional[int] = None, max_concurrent_rpcs: int = 8,
               on_result: OnResult = None, progress=False) -> RefineResults:
        """Refines candidates (N, nq) into RefineResults, row i belonging to candidate i.

        Args:
            robot, obj: ids (or the Robot / GraspObject of a registration).
            candidates: (N, nq) initial guesses in the robot's canonical coordinate order,
                checked here first (ValueError naming candidates[i] for a wrong length, a value
                that is not finite or beyond ±1000).
            object_pose: X_WO as a pb.Pose or (p_WO (m), quaternion (w, x, y, z)); None: identity.
            options: a pb.RefineOptions or a dict of its fields (see the proto).
            timeout: AUTO, seconds for the whole call, or None (see Client).
            chunk_size: candidates per RPC (default 256), ``max_concurrent_rpcs`` in flight, so
                replicas share a batch and a failed chunk is sent again alone. A chunk the
                server says can never fit its queue is split in halves. A candidate's seed
                derives from its position in its RPC, so with the paper's random Hessian
                (HESSIAN_METHOD_PAPER) results depend on chunk_size; the default smooth Hessian
                is deterministic.
            on_result: called with a StreamedGrasp for each candidate as its chunk is answered.
            progress: True (or a dict of tqdm arguments) shows a tqdm bar.

        Raises BatchError (a FroggerError whose ``partial`` holds the answered candidates) once
        retries cannot help; an exception raised by on_result propagates unchanged.
        """
        return self._batched(self._stub.Refine, pb.RefineRequest, "candidates", robot, obj,
                             candidates, object_pose, options, None, timeout, chunk_size,
                             max_concurrent_rpcs, on_result, progress, "refine")

    def evaluate(self, robot: ModelRef, obj: ModelRef, grasps, *, object_pose: PoseLike = None,
                 options: OptionsLike = None, simulation: SimulationLike = None, timeout=AUTO,
                 chunk_size: Optional[int] = None, max_concurrent_rpcs: int = 8,
                 on_result: OnResult = None, progress=False) -> RefineResults:
        """Metrics and constraint violations of grasps (N, nq) as given, no refinement; chunked,
        checked and retried like refine.

        simulation: also run the MuJoCo physics check on each grasp (shaky pickup and
        six-gravity test; about a second per grasp on the server): True for the defaults, a
        SimulationOptions message or a dict of its fields, e.g. {"seed": 3, "squeeze_depth":
        0.004}. Outcomes in RefineResults.shaky_pickup_success / gravity_success, details in
        messages[i].simulation."""
        return self._batched(self._stub.Evaluate, pb.EvaluateRequest, "grasps", robot, obj,
                             grasps, object_pose, options, simulation, timeout, chunk_size,
                             max_concurrent_rpcs, on_result, progress, "evaluate")

    def _batched(self, method, message_type, field, robot, obj, candidates, object_pose, options,
                 simulation, timeout, chunk_size, max_concurrent_rpcs, on_result, progress,
                 description) -> RefineResults:
        rows = candidate_matrix(candidates, what=field)
        if max_concurrent_rpcs < 1:
            raise ValueError(f"max_concurrent_rpcs {max_concurrent_rpcs}: must be at least 1")
        deadline = self._deadline(timeout)
        if message_type is pb.EvaluateRequest:
            template = self._evaluate_template(robot, obj, object_pose, options, simulation)
        else:
            template = self._template(message_type, robot, obj, object_pose, options)
        info = self._robot_info(robot)
        self._check_width(rows, info, field)
        n = rows.shape[0]
        plan = ChunkPlan(n, chunk_size or DEFAULT_CHUNK_SIZE, self._max_attempts)
        results: List[Optional["pb.GraspResult"]] = [None] * n
        finished: "queue.Queue" = queue.Queue()
        in_flight: Dict[object, Span] = {}
        started = time.monotonic()
        with Progress(on_result, progress, n, description) as report:
            try:
                while plan.pending or in_flight:
                    while len(in_flight) < max_concurrent_rpcs:
                        span = plan.ready(time.monotonic())
                        if span is None:
                            break
                        future = method.future(
                            self._chunk_request(template, field, rows, span),
                            timeout=deadline.for_rpc(span[1] - span[0]), metadata=self._metadata)
                        in_flight[future] = span
                        future.add_done_callback(finished.put)
                    wait = plan.next_ready_in(time.monotonic())
                    if not in_flight:
                        time.sleep(wait or 0.0)
                        continue
                    try:
                        future = finished.get(
                            timeout=wait if len(in_flight) < max_concurrent_rpcs else None)
                    except queue.Empty:
                        continue
                    span = in_flight.pop(future)
                    try:
                        response = future.result()
                    except grpc.RpcError as rpc_error:
                        error = renumbered(self._error(rpc_error), span)
                        if plan.failed(span, error) == "reregister":
                            # On every replica: the channel sends the retry wherever it likes.
                            if not self._reregister(template.robot_id, template.object_id):
                                raise error from None
                            plan.retry(span)
                        continue
                    for index in store_chunk(results, span, response.results):
                        report(StreamedGrasp.from_result(index, results[index]))
            except FroggerError as error:
                raise self._finish(results, started, plan, info, template, error) from None
            finally:
                for future in in_flight:
                    future.cancel()
        return self._finish(results, started, plan, info, template)

    # -- streams ---------------------------------------------------------------------------

    def refine_stream(self, robot: ModelRef, obj: ModelRef, candidates: Iterable, *,
                      in_flight: int = 32, object_pose: PoseLike = None,
                      options: OptionsLike = None, timeout=None,
                      on_result: OnResult = None, progress=False,
                      total: Optional[int] = None) -> RefineStream:
        """Streams candidates and yields StreamedGrasp answers as they are done.

        ``candidates`` is any iterable of (nq,) rows or (B, nq) batches (e.g. a generator that
        samples on a GPU); it is consumed lazily, keeping at most ``in_flight`` candidates sent
        and unanswered, and checked row by row (ValueError naming the row's index in the whole
        stream). Answers may come out of order: StreamedGrasp.index is the candidate's position
        in the stream. A bad candidate is answered in band (StreamedGrasp.error) and the stream
        goes on; a bad setup raises FroggerError. ``timeout``: seconds for the whole stream, or
        None (default: no limit; a stream's length is not known up front). ``total``: the
        number of candidates, for the progress bar. RefineStream.collect() gathers every answer
        into RefineResults.
        """
        info = self._robot_info(robot)
        setup = self._template(pb.RefineSetup, robot, obj, object_pose, options)
        call_timeout = None if timeout is None else self._deadline(timeout).for_rpc(0)

        def start_call(requests):
            return self._stub.RefineStream(requests, timeout=call_timeout,
                                           metadata=self._metadata)

        return RefineStream(start_call, setup, candidate_rows(candidates, info.nq), in_flight,
                            reregister=lambda: self._reregister(setup.robot_id, setup.object_id),
                            progress=Progress(on_result, progress, total, "refine_stream"),
                            robot=info, wrap_error=self._error)

    def generate(self, robot: ModelRef, obj: ModelRef, n: int, seed: Optional[int] = None, *,
                 options: OptionsLike = None, object_pose: PoseLike = None,
                 time_limit: Optional[float] = None, timeout=AUTO, on_result: OnResult = None,
                 progress=False) -> RefineResults:
        """Samples with the server's heuristic and refines until ``n`` feasible grasps are found
        or ``time_limit`` (s, the server's default 60) passes; each grasp is streamed to
        on_result / the bar as it is found. Returns RefineResults of the grasps (indices: trial
        index; solves and trial_time per grasp). ``seed`` overrides options.seed.
        timeout AUTO: time_limit + the client's timeout. A failure mid-stream raises BatchError
        with the grasps found so far in ``partial``."""
        info = self._robot_info(robot)
        request = self._generate_request(robot, obj, n, seed, object_pose, options, time_limit)
        deadline = self._generate_timeout(timeout, request)
        responses: List["pb.GenerateResponse"] = []
        started = time.monotonic()
        restarted = False
        with Progress(on_result, progress, request.num_grasps, "generate") as report:
            while True:
                call = self._stub.Generate(request, timeout=deadline.for_rpc(0),
                                           metadata=self._metadata)
                try:
                    for response in call:
                        responses.append(response)
                        report(StreamedGrasp.from_result(response.result.candidate_index,
                                                         response.result))
                    break
                except grpc.RpcError as rpc_error:
                    error = self._error(rpc_error)
                    if (error.code == grpc.StatusCode.NOT_FOUND and not responses and not restarted
                            and self._reregister(request.robot_id, request.object_id)):
                        restarted = True
                        continue
                    partial = self._generated(responses, started, info, request)
                    raise BatchError(error, partial, []) from None
                finally:
                    call.cancel()
        return self._generated(responses, started, info, request)
