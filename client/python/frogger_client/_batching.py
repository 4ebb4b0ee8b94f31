"""How a large batch becomes RPCs: chunks, their deadlines, and what a failed chunk does next.

Shared by the blocking and the asyncio client (which only differ in how they wait). A chunk that
fails is, by its status:

* UNAVAILABLE (the replica went away; the channel has already retried), or RESOURCE_EXHAUSTED
  with a RetryInfo (the server's queue is full right now): sent again after a back-off, at most
  ``max_attempts`` times;
* RESOURCE_EXHAUSTED without a RetryInfo (the server says it can never fit, e.g. more candidates
  than its whole queue holds): split in two halves, which are sent instead (not a retry);
* NOT_FOUND (the replica has not cached a model this client registered): the model is
  registered again, then the chunk is sent again;
* anything else (INVALID_ARGUMENT, DEADLINE_EXCEEDED, ...): the call stops, keeping the results
  of the chunks that were answered (BatchError.partial).
"""

import time
from collections import deque
from typing import Deque, Dict, List, Optional, Tuple

import grpc

from .errors import FroggerError

Span = Tuple[int, int]  # candidates [start, stop) of the whole batch


class _Auto:
    """The default ``timeout``: a deadline per RPC that grows with the candidates it carries."""

    def __repr__(self) -> str:
        return "AUTO"


AUTO = _Auto()


class Deadline:
    """A call's deadline: ``timeout`` seconds from now (None: no limit; AUTO: none for the whole
    call, each RPC gets ``base + per_candidate * candidates``)."""

    def __init__(self, timeout, base: Optional[float], per_candidate: float):
        if timeout is not AUTO and timeout is not None and not timeout > 0:
            raise ValueError(f"timeout {timeout!r}: must be > 0 s, None (no limit) or AUTO")
        self.auto = timeout is AUTO
        self.base = base
        self.per_candidate = per_candidate
        self.end = None if timeout is None or self.auto else time.monotonic() + float(timeout)

    def for_rpc(self, candidates: int) -> Optional[float]:
        """Seconds the next RPC carrying ``candidates`` may take (None: no deadline)."""
        if self.auto:
            return None if self.base is None else self.base + self.per_candidate * candidates
        if self.end is None:
            return None
        remaining = self.end - time.monotonic()
        if remaining <= 0.0:
            raise FroggerError(grpc.StatusCode.DEADLINE_EXCEEDED,
                               "the call's timeout passed before every chunk was answered")
        return remaining


class ChunkPlan:
    """The chunks of one batch of ``n`` candidates and the fate of each."""

    def __init__(self, n: int, chunk_size: int, max_attempts: int):
        if chunk_size < 1:
            raise ValueError(f"chunk_size {chunk_size}: must be at least 1")
        self.n = n
        self.max_attempts = max_attempts
        # (span, not before this monotonic time)
        self.pending: Deque[Tuple[Span, float]] = deque(
            ((start, min(start + chunk_size, n)), 0.0) for start in range(0, n, chunk_size))
        self.failures: Dict[Span, int] = {}
        self.rpcs = 0
        self.splits = 0

    def ready(self, now: float) -> Optional[Span]:
        """A chunk that may be sent now (taken out of the plan), or None."""
        for position, (span, not_before) in enumerate(self.pending):
            if not_before <= now:
                del self.pending[position]
                self.rpcs += 1
                return span
        return None

    def next_ready_in(self, now: float) -> Optional[float]:
        """Seconds until the earliest waiting chunk may be sent; None when none waits."""
        if not self.pending:
            return None
        return max(0.0, min(not_before for _, not_before in self.pending) - now)

    def failed(self, span: Span, error: FroggerError) -> str:
        """What to do with a chunk that failed: "retry" (re-queued after a back-off), "split"
        (its halves re-queued), "reregister" (the caller registers the models, then calls
        ``retry(span)``), or raises ``error`` (annotated with the chunk) when nothing helps."""
        start, stop = span
        never_fits = (error.code == grpc.StatusCode.RESOURCE_EXHAUSTED
                      and error.retry_delay is None)
        if never_fits and stop - start > 1:
            middle = (start + stop) // 2
            self.pending.appendleft(((middle, stop), 0.0))
            self.pending.appendleft(((start, middle), 0.0))
            self.splits += 1
            return "split"
        retryable = error.code in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.NOT_FOUND) or (
            error.code == grpc.StatusCode.RESOURCE_EXHAUSTED and not never_fits)
        failures = self.failures.get(span, 0) + 1
        self.failures[span] = failures
        if not retryable or failures >= self.max_attempts:
            tried = f" after {failures} attempts" if retryable else ""
            raise FroggerError(error.code, f"candidates [{start}, {stop}){tried}: {error.details}",
                               error.field_violations, error.retry_delay)
        if error.code == grpc.StatusCode.NOT_FOUND:
            return "reregister"
        backoff = min(1.0, 0.05 * 2 ** (failures - 1))
        delay = max(backoff, min(error.retry_delay or 0.0, 5.0))
        self.pending.append((span, time.monotonic() + delay))
        return "retry"

    def retry(self, span: Span) -> None:
        self.pending.append((span, 0.0))


def store_chunk(results: List, span: Span, messages) -> List[int]:
    """Puts a chunk's GraspResults at their batch positions; the indices stored."""
    start, stop = span
    if len(messages) != stop - start:
        raise FroggerError(grpc.StatusCode.DATA_LOSS,
                           f"candidates [{start}, {stop}): {len(messages)} results for "
                           f"{stop - start} candidates")
    indices = []
    for offset, message in enumerate(messages):
        index = start + offset
        if results[index] is not None:  # cannot happen: each span is stored once
            raise FroggerError(grpc.StatusCode.INTERNAL, f"candidate {index}: two results")
        # The server numbers candidates within its RPC; renumber them within the batch.
        message.candidate_index = index
        results[index] = message
        indices.append(index)
    return indices
