"""The asyncio client (grpc.aio): the methods of Client as coroutines, refine_stream and
generate_stream as async iterators.

    async with fc.AsyncClient("127.0.0.1:50051") as client:
        print(await client.health())
        results = await client.refine("allegro_rh", "sphere", candidates)
        async for grasp in client.refine_stream("allegro_rh", "sphere", async_or_plain_rows):
            ...

Create it inside a running event loop (grpc.aio channels belong to one loop).
"""

import asyncio
import time
from typing import AsyncIterator, Dict, List, Optional, Sequence, Tuple

import grpc
import grpc.aio
import numpy as np

from . import _health
from ._batching import AUTO, ChunkPlan, Span, store_chunk
from ._inputs import OptionsLike, PoseLike, SimulationLike, batch_rows, candidate_matrix
from ._progress import OnResult, Progress
from ._proto import pb
from .channel import Target, make_aio_channel
from .client import (DEFAULT_CHUNK_SIZE, RENDER_ATTEMPTS, ClientCore, ModelRef, render_retry_delay,
                     renumbered)
from .errors import BatchError, FroggerError, status_code_from_number
from .models import (GraspObject, Robot, object_request_from_mesh, object_request_from_primitive,
                     robot_request_from_files)
from .observations import ReconstructionLike
from .results import Picture, RefineResults, StreamedGrasp

_END = object()


class AsyncClient(ClientCore):
    """The asyncio twin of Client: same arguments, same methods, awaited."""

    def __init__(self, target: Target = "127.0.0.1:50051", *, token: Optional[str] = None,
                 root_certificates: Optional[bytes] = None, timeout: Optional[float] = 60.0,
                 timeout_per_candidate: float = 5.0, max_message_mb: int = 64,
                 max_attempts: int = 8):
        super().__init__(target, token, timeout, timeout_per_candidate, max_attempts,
                         root_certificates, max_message_mb)
        self._attach(make_aio_channel(target, root_certificates=root_certificates, max_message_mb=max_message_mb))

    async def close(self) -> None:
        await self._channel.close()
        with self._lock:
            replicas, self._replicas = list(self._replicas.values()), {}
        for channel, _ in replicas:
            await channel.close()

    async def __aenter__(self) -> "AsyncClient":
        return self

    async def __aexit__(self, *exc_info) -> None:
        await self.close()

    async def wait_for_ready(self, timeout: float = 10.0) -> None:
        try:
            await asyncio.wait_for(self._channel.channel_ready(), timeout)
        except asyncio.TimeoutError:
            raise FroggerError(grpc.StatusCode.UNAVAILABLE,
                               f"no frogger server reachable at {self.target} within "
                               f"{timeout} s") from None

    async def health(self, service: str = "", *, timeout: Optional[float] = 10.0) -> str:
        try:
            response = await self._health_check(_health.HealthCheckRequest(service=service),
                                                timeout=timeout, metadata=self._metadata)
        except grpc.RpcError as error:
            raised = self._error(error)
            if raised.code == grpc.StatusCode.NOT_FOUND:
                return "SERVICE_UNKNOWN"
            raise raised from None
        return _health.status_name(response)

    async def _unary(self, method, request, timeout=AUTO):
        try:
            return await method(request, timeout=self._unary_timeout(timeout),
                                metadata=self._metadata)
        except grpc.RpcError as error:
            raise self._error(error) from None

    # -- models ----------------------------------------------------------------------------

    async def register_robot(self, urdf_path: str, hand_spec_path: str, *,
                             mesh_dirs: Sequence[str] = (), timeout=AUTO) -> Robot:
        return await self.register_robot_request(
            robot_request_from_files(urdf_path, hand_spec_path, mesh_dirs), timeout=timeout)

    async def register_robot_request(self, request, *, timeout=AUTO) -> Robot:
        return self._remember_robot(request, await self._unary(self._stub.RegisterRobot, request,
                                                               timeout))

    async def register_object(self, mesh_path: str, *, scale: Optional[float] = None,
                              mesh_format: Optional[str] = None,
                              convex_pieces: Sequence[str] = (), timeout=AUTO) -> GraspObject:
        return await self.register_object_request(
            object_request_from_mesh(mesh_path, scale, mesh_format, convex_pieces),
            timeout=timeout)

    async def register_primitive(self, shape: str, *, timeout=AUTO, **dimensions) -> GraspObject:
        return await self.register_object_request(
            object_request_from_primitive(shape, **dimensions), timeout=timeout)

    async def register_object_request(self, request, *, timeout=AUTO) -> GraspObject:
        return self._remember_object(request, await self._unary(self._stub.RegisterObject,
                                                                request, timeout))

    async def register_point_cloud(self, points, normals=None, *, viewpoints=None,
                                   view_of_point=None, options: ReconstructionLike = None,
                                   timeout=AUTO) -> GraspObject:
        """See Client.register_point_cloud."""
        return await self.register_object_request(self._point_cloud_request(
            points, normals, viewpoints, view_of_point, options), timeout=timeout)

    async def register_depth(self, depth, K, X_WC, *, mask=None, crop=None,
                             options: ReconstructionLike = None, timeout=AUTO) -> GraspObject:
        """See Client.register_depth."""
        return await self.register_object_request(self._depth_request(
            depth, K, X_WC, mask, crop, options), timeout=timeout)

    async def render(self, robot: ModelRef, obj: ModelRef, grasp, *,
                     object_pose: PoseLike = None, options: OptionsLike = None,
                     width: Optional[int] = None, height: Optional[int] = None,
                     columns: Optional[int] = None, squeezed: bool = False,
                     timeout=AUTO) -> Picture:
        """See Client.render."""
        request = self._render_request(robot, obj, grasp, object_pose, options, width, height,
                                       columns, squeezed)
        deadline = self._deadline(timeout)
        for attempt in range(1, RENDER_ATTEMPTS + 1):
            rpc_timeout = timeout if deadline.auto else deadline.for_rpc(0)
            try:
                return Picture.from_message(await self._with_models(self._stub.Render, request,
                                                                    rpc_timeout))
            except FroggerError as error:
                delay = render_retry_delay(error, attempt)
                if delay is None:
                    raise
            await asyncio.sleep(delay)
        raise AssertionError("unreachable")  # render_retry_delay gives None on the last attempt

    async def robot(self, robot: ModelRef, *, timeout=AUTO) -> Robot:
        robot_id = robot if isinstance(robot, str) else robot.id
        try:
            message = await self._unary(self._stub.GetRobot,
                                        pb.GetRobotRequest(robot_id=robot_id), timeout)
        except FroggerError as error:
            request, _ = self._registrations(robot_id, "")
            if error.code != grpc.StatusCode.NOT_FOUND or request is None:
                raise
            return await self.register_robot_request(request, timeout=timeout)
        return self._cache_robot(Robot.from_message(message))

    async def object(self, obj: ModelRef, *, timeout=AUTO) -> GraspObject:
        object_id = obj if isinstance(obj, str) else obj.id
        return GraspObject.from_message(await self._unary(
            self._stub.GetObject, pb.GetObjectRequest(object_id=object_id), timeout))

    async def list_models(self, *, timeout=AUTO) -> Tuple[List[Robot], List[GraspObject]]:
        response = await self._unary(self._stub.ListModels, pb.ListModelsRequest(), timeout)
        return ([Robot.from_message(r) for r in response.robots],
                [GraspObject.from_message(o) for o in response.objects])

    async def _robot_info(self, robot: ModelRef) -> Robot:
        return self._cached_robot(robot) or await self.robot(robot)

    async def _reregister(self, robot_id: str, object_id: str) -> bool:
        """See Client._reregister: on every replica at once, each through its own channel."""
        calls = self._reregistrations(robot_id, object_id)
        if not calls:
            return False
        stubs, stale = self._replica_stubs(grpc.aio)
        for channel in stale:
            await channel.close()
        if stubs is None:
            for name, request in calls:
                await self._unary(getattr(self._stub, name), request)
            return True
        timeout = self._unary_timeout(AUTO)

        async def register(address, stub):
            try:
                for name, request in calls:
                    await getattr(stub, name)(request, timeout=timeout, metadata=self._metadata)
            except grpc.RpcError as error:
                return address, error
            return address, None

        self._replicas_registered(list(await asyncio.gather(
            *(register(address, stub) for address, stub in stubs))))
        return True

    async def _with_models(self, method, request, timeout=AUTO):
        """See Client._with_models."""
        try:
            return await self._unary(method, request, timeout)
        except FroggerError as error:
            if (error.code != grpc.StatusCode.NOT_FOUND
                    or not await self._reregister(request.robot_id, request.object_id)):
                raise
        return await self._unary(method, request, timeout)

    # -- batches ---------------------------------------------------------------------------

    async def refine(self, robot: ModelRef, obj: ModelRef, candidates, *,
                     object_pose: PoseLike = None, options: OptionsLike = None, timeout=AUTO,
                     chunk_size: Optional[int] = None, max_concurrent_rpcs: int = 8,
                     on_result: OnResult = None, progress=False) -> RefineResults:
        """See Client.refine."""
        return await self._batched(self._stub.Refine, pb.RefineRequest, "candidates", robot,
                                   obj, candidates, object_pose, options, None, timeout,
                                   chunk_size, max_concurrent_rpcs, on_result, progress, "refine")

    async def evaluate(self, robot: ModelRef, obj: ModelRef, grasps, *,
                       object_pose: PoseLike = None, options: OptionsLike = None,
                       simulation: SimulationLike = None, timeout=AUTO,
                       chunk_size: Optional[int] = None, max_concurrent_rpcs: int = 8,
                       on_result: OnResult = None, progress=False) -> RefineResults:
        """See Client.evaluate."""
        return await self._batched(self._stub.Evaluate, pb.EvaluateRequest, "grasps", robot, obj,
                                   grasps, object_pose, options, simulation, timeout, chunk_size,
                                   max_concurrent_rpcs, on_result, progress, "evaluate")

    async def _batched(self, method, message_type, field, robot, obj, candidates, object_pose,
                       options, simulation, timeout, chunk_size, max_concurrent_rpcs, on_result,
                       progress, description) -> RefineResults:
        rows = candidate_matrix(candidates, what=field)
        if max_concurrent_rpcs < 1:
            raise ValueError(f"max_concurrent_rpcs {max_concurrent_rpcs}: must be at least 1")
        deadline = self._deadline(timeout)
        if message_type is pb.EvaluateRequest:
            template = self._evaluate_template(robot, obj, object_pose, options, simulation)
        else:
            template = self._template(message_type, robot, obj, object_pose, options)
        info = await self._robot_info(robot)
        self._check_width(rows, info, field)
        n = rows.shape[0]
        plan = ChunkPlan(n, chunk_size or DEFAULT_CHUNK_SIZE, self._max_attempts)
        results: List[Optional["pb.GraspResult"]] = [None] * n
        in_flight: Dict[asyncio.Task, Span] = {}
        started = time.monotonic()
        with Progress(on_result, progress, n, description) as report:
            try:
                while plan.pending or in_flight:
                    while len(in_flight) < max_concurrent_rpcs:
                        span = plan.ready(time.monotonic())
                        if span is None:
                            break
                        call = method(self._chunk_request(template, field, rows, span),
                                      timeout=deadline.for_rpc(span[1] - span[0]),
                                      metadata=self._metadata)
                        in_flight[asyncio.ensure_future(call)] = span
                    wait = plan.next_ready_in(time.monotonic())
                    if not in_flight:
                        await asyncio.sleep(wait or 0.0)
                        continue
                    done, _ = await asyncio.wait(
                        list(in_flight), return_when=asyncio.FIRST_COMPLETED,
                        timeout=wait if len(in_flight) < max_concurrent_rpcs else None)
                    for task in done:
                        span = in_flight.pop(task)
                        try:
                            response = task.result()
                        except grpc.RpcError as rpc_error:
                            error = renumbered(self._error(rpc_error), span)
                            if plan.failed(span, error) == "reregister":
                                if not await self._reregister(template.robot_id,
                                                              template.object_id):
                                    raise error from None
                                plan.retry(span)
                            continue
                        for index in store_chunk(results, span, response.results):
                            report(StreamedGrasp.from_result(index, results[index]))
            except FroggerError as error:
                raise self._finish(results, started, plan, info, template, error) from None
            finally:
                for task in in_flight:
                    task.cancel()
        return self._finish(results, started, plan, info, template)

    # -- streams ---------------------------------------------------------------------------

    async def refine_stream(self, robot: ModelRef, obj: ModelRef, candidates, *,
                            in_flight: int = 32, object_pose: PoseLike = None,
                            options: OptionsLike = None, timeout=None,
                            on_result: OnResult = None, progress=False,
                            total: Optional[int] = None) -> AsyncIterator[StreamedGrasp]:
        """See Client.refine_stream: an async generator of StreamedGrasp. ``candidates`` may be
        an iterable or an async iterable of rows / batches, consumed lazily with at most
        ``in_flight`` candidates unanswered. An exception of the producer or of on_result ends
        the stream and propagates. The producer is read by a task of its own, at most two rows
        ahead of what was sent. A setup answered NOT_FOUND before any answer (a replica without
        the model) is retried once after registering the models on every replica, with the rows
        already sent sent again first (indices stay the producer's order)."""
        if in_flight < 1:
            raise ValueError(f"in_flight {in_flight}: must be at least 1")
        info = await self._robot_info(robot)
        setup = self._template(pb.RefineSetup, robot, obj, object_pose, options)
        producer_error: List[BaseException] = []
        counts = {"sent": 0, "produced": 0, "generation": 0}
        # The caller's candidates are read by their own task (never cancelled with a call) into a
        # queue of one row, so that a call restarted after NOT_FOUND goes on where the first one
        # stopped. A request generator takes rows under `pulling`; one of a call that has ended
        # hands a row it took back (to `returned`) instead of sending it, so rows keep their
        # order: a candidate's index is its position in the caller's stream.
        rows: "asyncio.Queue" = asyncio.Queue(maxsize=1)
        returned: List[object] = []
        pulling = asyncio.Lock()
        state = {"window": asyncio.Semaphore(in_flight), "call": None}
        taken: List[np.ndarray] = []  # rows sent on the current call, replayed on a restart

        async def produce():
            try:
                async def items():
                    if hasattr(candidates, "__aiter__"):
                        async for item in candidates:
                            yield item
                    else:
                        for item in candidates:
                            yield item

                async for item in items():
                    for row in batch_rows(item, info.nq, counts["produced"]):
                        counts["produced"] += 1
                        await rows.put(row)
            except asyncio.CancelledError:
                raise
            except BaseException as error:  # the caller's producer failed: end the call
                producer_error.append(error)
                if state["call"] is not None:
                    state["call"].cancel()
            await rows.put(_END)

        async def requests(generation: int, replay: List[np.ndarray]):
            yield pb.RefineStreamRequest(setup=setup)
            for row in replay:  # their window slots are still held (no answer came)
                yield pb.RefineStreamRequest(
                    candidate=pb.Candidate(q=pb.JointVector(values=row.tolist())))
            window = state["window"]
            while True:
                await window.acquire()
                async with pulling:
                    row = returned.pop() if returned else await rows.get()
                    if generation != counts["generation"]:
                        returned.append(row)  # this call has ended: the next one sends it
                        return
                    if row is _END:
                        returned.append(row)  # a restarted call ends there too
                        return
                    taken.append(row)
                    counts["sent"] += 1
                yield pb.RefineStreamRequest(
                    candidate=pb.Candidate(q=pb.JointVector(values=row.tolist())))

        producer = asyncio.ensure_future(produce())
        call_timeout = None if timeout is None else self._deadline(timeout).for_rpc(0)
        received = 0
        with Progress(on_result, progress, total, "refine_stream") as report:
            try:
                while True:
                    call = self._stub.RefineStream(
                        requests(counts["generation"], list(taken)), timeout=call_timeout,
                        metadata=self._metadata)
                    state["call"] = call
                    try:
                        async for response in call:
                            received += 1
                            state["window"].release()
                            if response.HasField("error"):
                                grasp = StreamedGrasp(
                                    index=response.candidate_index, error=FroggerError(
                                        status_code_from_number(response.error.code),
                                        f"candidates[{response.candidate_index}]: "
                                        f"{response.error.message}"))
                            else:
                                grasp = StreamedGrasp.from_result(response.candidate_index,
                                                                  response.result)
                            report(grasp)
                            yield grasp
                        break
                    except (grpc.RpcError, asyncio.CancelledError) as rpc_error:
                        if producer_error:
                            raise producer_error[0] from None
                        if isinstance(rpc_error, asyncio.CancelledError):
                            raise
                        error = self._error(rpc_error)
                        # A replica without the model refuses the setup before any answer:
                        # register the models on every replica, then send the same rows again.
                        if (error.code == grpc.StatusCode.NOT_FOUND and received == 0
                                and counts["generation"] == 0
                                and await self._reregister(setup.robot_id, setup.object_id)):
                            counts["generation"] += 1
                            state["window"] = asyncio.Semaphore(max(0, in_flight - len(taken)))
                            continue
                        raise error from None
                    finally:
                        call.cancel()
            finally:
                producer.cancel()
        if producer_error:
            raise producer_error[0]
        if received != counts["sent"]:
            raise FroggerError(grpc.StatusCode.DATA_LOSS, f"stream ended after {received} "
                               f"answers to {counts['sent']} candidates")

    async def generate_stream(self, robot: ModelRef, obj: ModelRef, n: int,
                              seed: Optional[int] = None, *, options: OptionsLike = None,
                              object_pose: PoseLike = None, time_limit: Optional[float] = None,
                              timeout=AUTO) -> AsyncIterator["pb.GenerateResponse"]:
        """The GenerateResponse messages as the server finds them (see Client.generate)."""
        request = self._generate_request(robot, obj, n, seed, object_pose, options, time_limit)
        deadline = self._generate_timeout(timeout, request)
        call = self._stub.Generate(request, timeout=deadline.for_rpc(0), metadata=self._metadata)
        try:
            async for response in call:
                yield response
        except grpc.RpcError as rpc_error:
            raise self._error(rpc_error) from None
        finally:
            call.cancel()

    async def generate(self, robot: ModelRef, obj: ModelRef, n: int, seed: Optional[int] = None,
                       *, options: OptionsLike = None, object_pose: PoseLike = None,
                       time_limit: Optional[float] = None, timeout=AUTO,
                       on_result: OnResult = None, progress=False) -> RefineResults:
        """See Client.generate."""
        info = await self._robot_info(robot)
        request = self._generate_request(robot, obj, n, seed, object_pose, options, time_limit)
        responses: List["pb.GenerateResponse"] = []
        started = time.monotonic()
        with Progress(on_result, progress, request.num_grasps, "generate") as report:
            for attempt in range(2):
                try:
                    async for response in self.generate_stream(
                            robot, obj, n, seed, options=options, object_pose=object_pose,
                            time_limit=time_limit, timeout=timeout):
                        responses.append(response)
                        report(StreamedGrasp.from_result(response.result.candidate_index,
                                                         response.result))
                    break
                except FroggerError as error:
                    if (attempt == 0 and error.code == grpc.StatusCode.NOT_FOUND and not responses
                            and await self._reregister(request.robot_id, request.object_id)):
                        continue
                    raise BatchError(error, self._generated(responses, started, info, request),
                                     []) from None
        return self._generated(responses, started, info, request)
