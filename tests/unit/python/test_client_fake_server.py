"""frogger_client's batching, streaming window and re-registration against an in-process fake
GraspService (Python grpcio): the client's logic is tested whether or not the real server's
refiner is wired in. The fake "refines" q into q + 1 after a short sleep and counts how many
candidates are in flight on its side."""

import sys
import threading
import time
import unittest
from concurrent import futures

import grpc
import numpy as np

import frogger_client as fc
from frogger_client import pb
from frogger_client._generated import frogger_pb2_grpc as pb_grpc
from frogger_test_support import main

NQ = 3


def _varint(value: int) -> bytes:
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        out.append(byte | (0x80 if value else 0))
        if not value:
            return bytes(out)


def _field(number: int, payload: bytes) -> bytes:  # length-delimited
    return _varint(number << 3 | 2) + _varint(len(payload)) + payload


def retry_info_status(code: int, message: str, delay_s: float) -> bytes:
    """A serialized google.rpc.Status carrying a google.rpc.RetryInfo of `delay_s`."""
    duration = _varint(2 << 3) + _varint(int(round(delay_s * 1e9)))  # Duration.nanos
    retry_info = _field(1, duration)
    any_detail = _field(1, b"type.googleapis.com/google.rpc.RetryInfo") + _field(2, retry_info)
    return _varint(1 << 3) + _varint(code) + _field(2, message.encode()) + _field(3, any_detail)


class FakeGraspService(pb_grpc.GraspServiceServicer):
    """Knows the objects registered with it; answers NOT_FOUND for the others."""

    def __init__(self, solve_seconds: float = 0.01):
        self.solve_seconds = solve_seconds
        self.objects = {"sphere"}
        self.lock = threading.Lock()
        self.in_flight = 0
        self.max_in_flight = 0
        self.refine_calls = 0
        self.fail_next_refines = 0  # answer this many Refine calls with UNAVAILABLE
        self.refine_sizes = []  # candidates per Refine call, in arrival order
        self.queue_limit = None  # a Refine of more candidates: RESOURCE_EXHAUSTED, no RetryInfo
        self.render_calls = 0
        self.busy_renders = 0  # refuse this many Render calls as busy (with a retry delay)

    def Render(self, request, context):
        with self.lock:
            self.render_calls += 1
        if request.object_id not in self.objects:
            context.abort(grpc.StatusCode.NOT_FOUND, f"object_id '{request.object_id}' unknown")
        with self.lock:
            busy = self.busy_renders > 0
            if busy:
                self.busy_renders -= 1
        if busy:  # as frogger-server --max-renders: RESOURCE_EXHAUSTED with a RetryInfo
            context.set_trailing_metadata((("grpc-status-details-bin",
                                            retry_info_status(8, "render: busy", 0.05)),))
            context.abort(grpc.StatusCode.RESOURCE_EXHAUSTED, "render: busy")
        return pb.RenderResponse(png=b"\x89PNG fake", width=1, height=1)

    def GetRobot(self, request, context):
        return pb.RobotInfo(robot_id=request.robot_id,
                            coordinate_names=[f"q{i}" for i in range(NQ)])

    def RegisterObject(self, request, context):
        object_id = f"sha256:{request.primitive.sphere.radius}"
        with self.lock:
            already = object_id in self.objects
            self.objects.add(object_id)
        return pb.RegisterObjectResponse(object_id=object_id, already_registered=already,
                                         object=pb.ObjectInfo(object_id=object_id))

    def _solve(self, candidate, index):
        time.sleep(self.solve_seconds)
        q = [v + 1.0 for v in candidate.q.values]
        even_row = int(candidate.q.values[0]) // NQ % 2 == 0  # rows hold 3i, 3i+1, 3i+2
        return pb.GraspResult(candidate_index=index, q=q, feasible=even_row,
                              normalized_min_weight=candidate.q.values[0] / 100.0,
                              solve_time=self.solve_seconds)

    def Refine(self, request, context):
        with self.lock:
            self.refine_calls += 1
            self.refine_sizes.append(len(request.candidates))
            if self.queue_limit is not None and len(request.candidates) > self.queue_limit:
                context.abort(grpc.StatusCode.RESOURCE_EXHAUSTED, "can never fit the queue")
            if self.fail_next_refines:
                self.fail_next_refines -= 1
                context.abort(grpc.StatusCode.UNAVAILABLE, "replica going away")
            known = request.object_id in self.objects
        if not known:
            context.abort(grpc.StatusCode.NOT_FOUND, f"object_id '{request.object_id}' unknown")
        for i, candidate in enumerate(request.candidates):  # a value the fake calls invalid
            if candidate.q.values[0] == -999.0:
                context.abort(grpc.StatusCode.INVALID_ARGUMENT,
                              f"candidates[{i}].q: -999 is not allowed here")
        return pb.RefineResponse(results=[self._solve(c, i)
                                          for i, c in enumerate(request.candidates)])

    def RefineStream(self, request_iterator, context):
        setup = next(request_iterator).setup
        if setup.object_id not in self.objects:
            context.abort(grpc.StatusCode.NOT_FOUND, f"object_id '{setup.object_id}' unknown")
        for index, request in enumerate(request_iterator):
            with self.lock:
                self.in_flight += 1
                self.max_in_flight = max(self.max_in_flight, self.in_flight)
            # Answer in order but only after a while, so the client's window fills up.
            if request.candidate.q.values[0] == -999.0:
                response = pb.RefineStreamResponse(candidate_index=index, error=pb.CandidateError(
                    code=grpc.StatusCode.INVALID_ARGUMENT.value[0], message="candidate.q: bad"))
            else:
                response = pb.RefineStreamResponse(
                    candidate_index=index, result=self._solve(request.candidate, index))
            with self.lock:
                self.in_flight -= 1
            yield response


class FakeServerTest(unittest.TestCase):
    def setUp(self):
        self.service = FakeGraspService()
        self.server = grpc.server(futures.ThreadPoolExecutor(max_workers=8))
        pb_grpc.add_GraspServiceServicer_to_server(self.service, self.server)
        port = self.server.add_insecure_port("127.0.0.1:0")
        self.server.start()
        self.client = fc.Client(f"127.0.0.1:{port}", timeout=20.0)
        self.candidates = np.arange(10 * NQ, dtype=np.float64).reshape(10, NQ)

    def tearDown(self):
        self.client.close()
        self.server.stop(grace=None)

    def test_render_refused_as_busy_is_sent_again_after_the_delay(self):
        self.service.busy_renders = 2
        picture = self.client.render("r", "sphere", np.zeros(NQ))
        self.assertEqual(picture.png, b"\x89PNG fake")
        self.assertEqual(self.service.render_calls, 3)
        # Any other refusal is not retried.
        self.service.busy_renders = 0
        with self.assertRaises(fc.FroggerError) as raised:
            self.client.render("r", "unknown-object", np.zeros(NQ))
        self.assertEqual(raised.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertEqual(self.service.render_calls, 4)

    def test_chunks_are_reassembled_in_order(self):
        results = self.client.refine("r", "sphere", self.candidates, chunk_size=3,
                                     max_concurrent_rpcs=3)
        np.testing.assert_array_equal(results.q, self.candidates + 1.0)
        np.testing.assert_array_equal(results.feasible, np.arange(10) % 2 == 0)
        self.assertEqual([m.candidate_index for m in results.messages], list(range(10)))
        self.assertEqual(results.rpcs, 4)
        self.assertAlmostEqual(results.acceptance_rate, 0.5)
        # The best feasible by m·l* (which grows with the row here): rows 8, 6, 4.
        self.assertEqual(results.best(3).tolist(), [8, 6, 4])

    def test_unavailable_chunk_is_sent_again(self):
        # The channel's retry policy sends it again: the client sees 2 RPCs, the server 4 calls.
        self.service.fail_next_refines = 2
        results = self.client.refine("r", "sphere", self.candidates, chunk_size=5,
                                     max_concurrent_rpcs=1)
        np.testing.assert_array_equal(results.q, self.candidates + 1.0)
        self.assertEqual(results.rpcs, 2)
        self.assertEqual(self.service.refine_calls, 4)

    def test_unavailable_beyond_the_channel_retries_is_retried_by_the_client(self):
        self.service.fail_next_refines = 7  # more than the channel's 5 attempts
        results = self.client.refine("r", "sphere", self.candidates)
        np.testing.assert_array_equal(results.q, self.candidates + 1.0)
        self.assertEqual(results.rpcs, 2)
        self.assertEqual(self.service.refine_calls, 8)

    def test_not_found_registers_again(self):
        obj = self.client.register_primitive("sphere", radius=0.5)
        self.service.objects.discard(obj.id)  # as if another replica answered the first time
        results = self.client.refine("r", obj, self.candidates)
        np.testing.assert_array_equal(results.q, self.candidates + 1.0)
        self.assertEqual(results.rpcs, 2)
        self.assertIn(obj.id, self.service.objects)

    def test_not_found_for_a_model_the_client_never_registered_raises(self):
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.refine("r", "sha256:unknown", self.candidates)
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertEqual(self.service.refine_calls, 1)

    def test_stream_window_bounds_the_candidates_in_flight(self):
        taken = []

        def producer():
            for row in self.candidates:
                taken.append(row)
                yield row

        stream = self.client.refine_stream("r", "sphere", producer(), in_flight=3)
        answers = []
        for grasp in stream:
            # The producer runs at most K ahead of the answers (lazily consumed).
            self.assertLessEqual(len(taken) - len(answers), 4)
            answers.append(grasp)
        self.assertEqual([g.index for g in answers], list(range(10)))
        np.testing.assert_array_equal(np.stack([g.q for g in answers]), self.candidates + 1.0)
        self.assertEqual(stream.max_in_flight, 3)
        self.assertLessEqual(self.service.max_in_flight, 3)

    def test_stream_restarts_once_after_not_found_at_setup(self):
        obj = self.client.register_primitive("sphere", radius=0.25)
        self.service.objects.discard(obj.id)
        answers = list(self.client.refine_stream("r", obj, self.candidates, in_flight=4))
        self.assertEqual([g.index for g in answers], list(range(10)))
        np.testing.assert_array_equal(np.stack([g.q for g in answers]), self.candidates + 1.0)

    def test_stream_in_band_error_and_early_cancel(self):
        rows = [self.candidates[0], np.full(NQ, -999.0), self.candidates[2]]
        answers = list(self.client.refine_stream("r", "sphere", rows, in_flight=2))
        self.assertEqual(answers[1].error.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(answers[1].error.details, "candidates[1]: candidate.q: bad")
        collected = self.client.refine_stream("r", "sphere", rows, in_flight=2).collect()
        self.assertEqual(collected.failed.tolist(), [False, True, False])
        self.assertTrue(np.isnan(collected.q[1]).all())
        np.testing.assert_array_equal(collected.q[[0, 2]], self.candidates[[0, 2]] + 1.0)
        with self.client.refine_stream("r", "sphere", iter(self.candidates), in_flight=2) as s:
            first = next(s)
        self.assertEqual(first.index, 0)
        self.assertLess(s.sent, 10)  # cancelled: the producer was not drained

    def test_a_failed_chunk_keeps_the_answered_ones_and_names_the_batch_index(self):
        rows = self.candidates.copy()
        rows[7, 0] = -999.0  # chunk [6, 9) fails on the server
        with self.assertRaises(fc.BatchError) as caught:
            self.client.refine("r", "sphere", rows, chunk_size=3, max_concurrent_rpcs=1)
        error = caught.exception
        self.assertEqual(error.code, grpc.StatusCode.INVALID_ARGUMENT)
        # The server named candidates[1] of its RPC: the client names it in the whole batch.
        self.assertIn("candidates[7].q", error.details)
        self.assertEqual(error.field_violations, [])
        self.assertEqual(error.partial.indices.tolist(), [0, 1, 2, 3, 4, 5])
        np.testing.assert_array_equal(error.partial.q, rows[:6] + 1.0)
        self.assertEqual(error.missing, [6, 7, 8, 9])

    def test_a_chunk_that_never_fits_is_split_not_retried(self):
        self.service.queue_limit = 3
        results = self.client.refine("r", "sphere", self.candidates, chunk_size=10,
                                     max_concurrent_rpcs=1)
        np.testing.assert_array_equal(results.q, self.candidates + 1.0)
        self.assertEqual(self.service.refine_sizes, [10, 5, 2, 3, 5, 2, 3])
        self.assertEqual(results.rpcs, 7)
        # A single candidate that never fits cannot be split: it fails at once.
        self.service.queue_limit = 0
        with self.assertRaises(fc.BatchError) as caught:
            self.client.refine("r", "sphere", self.candidates[:1])
        self.assertEqual(caught.exception.code, grpc.StatusCode.RESOURCE_EXHAUSTED)

    def test_deadline_scales_with_the_chunk(self):
        self.service.solve_seconds = 0.05
        # 6 candidates of 50 ms: a 0.1 s base + 1 ms per candidate is too short ...
        tight = fc.Client(self.client.target, timeout=0.1, timeout_per_candidate=0.001)
        with self.assertRaises(fc.BatchError) as caught:
            tight.refine("r", "sphere", self.candidates[:6])
        self.assertEqual(caught.exception.code, grpc.StatusCode.DEADLINE_EXCEEDED)
        # ... 0.5 s per candidate is ample; and timeout=None is no deadline at all.
        ample = fc.Client(self.client.target, timeout=0.1, timeout_per_candidate=0.5)
        self.assertEqual(len(ample.refine("r", "sphere", self.candidates[:6])), 6)
        self.assertEqual(len(tight.refine("r", "sphere", self.candidates[:6], timeout=None)), 6)
        tight.close()
        ample.close()


if __name__ == "__main__":
    sys.exit(main())
