"""RefineStream with a bounded window: at most K candidates sent and not yet answered.

A learning pipeline produces candidates faster than the server refines them; the window keeps
the server's workers busy (K >= its threads) without queueing an unbounded backlog, and lets the
producer (a generator) run lazily, only as far ahead as the window allows.
"""

import itertools
import threading
from typing import Callable, Iterator, List, Optional

import grpc
import numpy as np

from ._proto import pb
from .errors import FroggerError, status_code_from_number
from .results import RefineResults, StreamedGrasp, results_from_messages


class _Window:
    """A counting gate the request thread waits on; closing it releases every waiter."""

    def __init__(self, size: int):
        self._condition = threading.Condition()
        self._free = size
        self._closed = False

    def acquire(self) -> bool:
        """Takes a slot; False when the window was closed meanwhile."""
        with self._condition:
            while self._free == 0 and not self._closed:
                self._condition.wait()
            if self._closed:
                return False
            self._free -= 1
            return True

    def release(self) -> None:
        with self._condition:
            self._free += 1
            self._condition.notify()

    def close(self) -> None:
        with self._condition:
            self._closed = True
            self._condition.notify_all()


class RefineStream:
    """Iterator over the answers of one RefineStream call (see Client.refine_stream).

    Attributes (readable while iterating): ``sent`` candidates sent, ``received`` answers,
    ``max_in_flight`` the most candidates that were ever sent and unanswered at once (<= K).

    A setup answered NOT_FOUND before any candidate was answered (a replica that has not cached
    the model) is retried once after ``reregister`` returns True; the candidates already taken
    from the producer are sent again first, so indices stay those of the producer's order.
    """

    def __init__(self, start_call: Callable, setup: "pb.RefineSetup", rows: Iterator[np.ndarray],
                 in_flight: int, reregister: Optional[Callable[[], bool]] = None,
                 progress=None, robot=None,
                 wrap_error: Callable[[grpc.RpcError], FroggerError] = FroggerError.from_rpc_error):
        if in_flight < 1:
            raise ValueError(f"in_flight {in_flight}: must be at least 1")
        self._start_call = start_call
        self._setup = setup
        self._in_flight = in_flight
        self._rows = rows
        self._reregister = reregister
        self._progress = progress
        self._robot = robot
        self._wrap_error = wrap_error
        self._lock = threading.Lock()  # counters, shared with the answer loop
        self._pull_lock = threading.Lock()  # taking rows from the producer vs. a restart
        self._taken: List[np.ndarray] = []  # rows sent on the current call, for a restart
        self._producer_error: Optional[BaseException] = None
        self.sent = 0
        self.received = 0
        self.max_in_flight = 0
        self._window = _Window(in_flight)
        self._call = None
        self._call = start_call(self._requests(self._window, iter(())))
        self._answers = self._iterate()

    def _requests(self, window: _Window,
                  replay: Iterator[np.ndarray]) -> Iterator["pb.RefineStreamRequest"]:
        # Runs on gRPC's request thread: it blocks here while the window is full.
        yield pb.RefineStreamRequest(setup=self._setup)
        source = itertools.chain(replay, self._rows)
        try:
            while window.acquire():
                # A row is taken from the producer only with a slot held and under the pull
                # lock that a restart also takes, so a restart never drops a taken row.
                with self._pull_lock:
                    if window is not self._window:  # this call was restarted meanwhile
                        return
                    row = next(source, None)
                    if row is None:
                        return
                    with self._lock:
                        if self.received == 0:
                            self._taken.append(row)
                        self.sent += 1
                        self.max_in_flight = max(self.max_in_flight, self.sent - self.received)
                yield pb.RefineStreamRequest(
                    candidate=pb.Candidate(q=pb.JointVector(values=row.tolist())))
        except Exception as error:  # the caller's producer failed: end the call, report it
            self._producer_error = error
            if self._call is not None:
                self._call.cancel()

    def _restart(self) -> None:
        self._window.close()
        self._call.cancel()
        with self._pull_lock, self._lock:
            replay, self._taken = self._taken, []
            self.sent = 0
            self._window = _Window(self._in_flight)
        self._call = self._start_call(self._requests(self._window, iter(replay)))

    def _iterate(self) -> Iterator[StreamedGrasp]:
        restarts = 0
        try:
            while True:
                try:
                    for response in self._call:
                        with self._lock:
                            self.received += 1
                            self._taken.clear()
                        self._window.release()
                        if response.HasField("error"):
                            error = FroggerError(status_code_from_number(response.error.code),
                                                 f"candidates[{response.candidate_index}]: "
                                                 f"{response.error.message}")
                            grasp = StreamedGrasp(index=response.candidate_index, error=error)
                        else:
                            grasp = StreamedGrasp.from_result(response.candidate_index,
                                                              response.result)
                        if self._progress is not None:
                            self._progress(grasp)
                        yield grasp
                    break
                except grpc.RpcError as rpc_error:
                    if self._producer_error is not None:
                        raise self._producer_error from None
                    error = self._wrap_error(rpc_error)
                    if (error.code == grpc.StatusCode.NOT_FOUND and self.received == 0
                            and restarts == 0 and self._reregister is not None
                            and self._reregister()):
                        restarts += 1
                        self._restart()
                        continue
                    raise error from None
        finally:
            self._window.close()
            self._call.cancel()  # no-op after a normal end; frees the call when abandoned
            if self._progress is not None:
                self._progress.close()
        if self._producer_error is not None:
            raise self._producer_error
        if self.received != self.sent:
            raise FroggerError(grpc.StatusCode.DATA_LOSS,
                               f"stream ended after {self.received} answers to {self.sent} "
                               "candidates")

    def __iter__(self) -> "RefineStream":
        return self

    def __next__(self) -> StreamedGrasp:
        return next(self._answers)

    def __enter__(self) -> "RefineStream":
        return self

    def __exit__(self, *exc_info) -> None:
        self.cancel()

    def collect(self) -> RefineResults:
        """Consumes the rest of the stream into RefineResults ordered by candidate index (rows
        of in-band errors hold NaN, their errors in ``errors``)."""
        grasps = sorted(self, key=lambda g: g.index)
        messages = []
        for grasp in grasps:
            if grasp.message is not None:
                messages.append(grasp.message)
            else:  # an in-band CandidateError: a GraspResult that carries it
                code = grasp.error.code.value[0] if grasp.error else 2
                messages.append(pb.GraspResult(candidate_index=grasp.index, error=pb.CandidateError(
                    code=code, message=grasp.error.details if grasp.error else "")))
        robot = self._robot
        context = {}
        if robot is not None:
            context = dict(nq=robot.nq, fingertips=len(robot.fingertips),
                           coordinate_names=robot.coordinate_names)
        return results_from_messages(messages, 0.0, 1, indices=[g.index for g in grasps],
                                     robot_id=self._setup.robot_id,
                                     object_id=self._setup.object_id,
                                     options=self._setup.options,
                                     object_pose=self._setup.object_pose, **context)

    def cancel(self) -> None:
        """Ends the call early; candidates not yet answered get no answer."""
        self._window.close()
        self._call.cancel()
