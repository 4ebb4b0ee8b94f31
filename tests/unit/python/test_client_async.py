"""frogger_client.AsyncClient (grpc.aio) against a real frogger-server on 127.0.0.1: every
method of the blocking client, awaited, with the same answers; async producers; errors."""

import asyncio
import sys
import unittest

import grpc
import numpy as np

import frogger_client as fc
from frogger_test_support import ServerProcess, build_has_mujoco, free_port, main

FAST = {"max_evaluations": 30, "seed": 4}


class AsyncClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(threads=2, extra_args=["--queue-limit", "6"])
        with fc.Client(cls.server.address) as client:
            try:
                client.wait_for_ready(timeout=20.0)
                cls.robot = client.robot("allegro_rh")
                cls.candidates = np.tile(cls.robot.nominal_q, (8, 1))
                cls.candidates[:, 0] += np.linspace(0.08, 0.12, 8)
                cls.expected = client.refine(cls.robot, "sphere", cls.candidates, options=FAST,
                                             chunk_size=4)
            except BaseException:
                cls.server.kill()
                raise

    @classmethod
    def tearDownClass(cls):
        cls.server.stop_cleanly()

    def run_async(self, body):
        async def with_client():
            async with fc.AsyncClient(self.server.address, timeout=60.0) as client:
                await client.wait_for_ready(timeout=20.0)
                return await body(client)

        return asyncio.run(with_client())

    def test_health_models_and_registration(self):
        async def body(client):
            self.assertEqual(await client.health(), "SERVING")
            robot = await client.robot("allegro_rh")
            self.assertEqual(robot.coordinate_names, self.robot.coordinate_names)
            box = await client.register_primitive("box", size=(0.05, 0.05, 0.08))
            self.assertEqual((await client.object(box)).id, box.id)
            robots, objects = await client.list_models()
            self.assertIn("allegro_rh", [r.id for r in robots])
            self.assertIn(box.id, [o.id for o in objects])
            with self.assertRaises(fc.FroggerError) as caught:
                await client.robot("no_such_robot")
            self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)

        self.run_async(body)

    def test_refine_matches_the_blocking_client_and_splits_what_never_fits(self):
        async def body(client):
            seen = []
            # 8 candidates in one chunk never fit a queue of 6: split into 4 + 4.
            # One RPC at a time: two halves in flight together could find the queue full for now
            # (a retry, not a split), which would make the count of RPCs depend on timing.
            results = await client.refine("allegro_rh", "sphere", self.candidates, options=FAST,
                                          chunk_size=8, max_concurrent_rpcs=1,
                                          on_result=seen.append)
            self.assertEqual(results.rpcs, 3)
            np.testing.assert_array_equal(results.q, self.expected.q)
            self.assertEqual(sorted(g.index for g in seen), list(range(8)))
            evaluated = await client.evaluate("allegro_rh", "sphere", results.q[:2])
            np.testing.assert_array_equal(evaluated.feasible, results.feasible[:2])
            with self.assertRaisesRegex(ValueError, r"candidates\[2\]\[1\]: nan is not finite"):
                bad = self.candidates.copy()
                bad[2, 1] = np.nan
                await client.refine(self.robot, "sphere", bad)

        self.run_async(body)

    def test_refine_stream_from_an_async_producer(self):
        async def body(client):
            async def producer():
                for start in range(0, 8, 3):
                    await asyncio.sleep(0)  # a sampler awaiting its GPU
                    yield self.candidates[start:start + 3]

            answers = {}
            async for grasp in client.refine_stream(self.robot, "sphere", producer(),
                                                    in_flight=3, options=FAST):
                self.assertIsNone(grasp.error)
                answers[grasp.index] = grasp
            self.assertEqual(sorted(answers), list(range(8)))
            np.testing.assert_array_equal(np.stack([answers[i].q for i in range(8)]),
                                          self.expected.q)

            async def bad_producer():
                yield self.candidates[:2]
                yield self.candidates[2][:-1]

            with self.assertRaisesRegex(ValueError, r"candidates\[2\]: expected 22 values"):
                async for _ in client.refine_stream(self.robot, "sphere", bad_producer(),
                                                    options=FAST):
                    pass

            def throwing(grasp):
                raise RuntimeError("async callback")

            with self.assertRaisesRegex(RuntimeError, "async callback"):
                async for _ in client.refine_stream(self.robot, "sphere", self.candidates[:2],
                                                    options=FAST, on_result=throwing):
                    pass
            self.assertEqual(await client.health(), "SERVING")

        self.run_async(body)

    def test_generate(self):
        async def body(client):
            generated = await client.generate("allegro_rh", "sphere", 1, seed=3,
                                              time_limit=30.0, options={"max_evaluations": 300})
            self.assertEqual(len(generated), 1)
            self.assertTrue(generated.feasible.all())
            messages = [m async for m in client.generate_stream(
                "allegro_rh", "sphere", 1, seed=3, time_limit=30.0,
                options={"max_evaluations": 300})]
            self.assertEqual(len(messages), 1)
            self.assertTrue(messages[0].result.feasible)
            # Trials run in parallel, so which trial finds the grasp first depends on timing;
            # the same trial gives the same grasp (it depends on (seed, trial index) only).
            if messages[0].result.candidate_index == generated.indices[0]:
                self.assertEqual(list(messages[0].result.q), list(generated.q[0]))

        self.run_async(body)

    def test_evaluate_with_simulation_or_unimplemented(self):
        async def body(client):
            grasps = self.expected.q[:1]
            if not build_has_mujoco():
                with self.assertRaises(fc.FroggerError) as caught:
                    await client.evaluate("allegro_rh", "sphere", grasps,
                                          simulation={"gravity_test": False})
                self.assertEqual(caught.exception.code, grpc.StatusCode.UNIMPLEMENTED)
                return
            checked = await client.evaluate("allegro_rh", "sphere", grasps,
                                            simulation={"gravity_test": False})
            self.assertTrue(checked.simulated.all())

        self.run_async(body)

    def test_unreachable_server(self):
        async def body():
            async with fc.AsyncClient(f"127.0.0.1:{free_port()}", timeout=5.0) as client:
                with self.assertRaises(fc.FroggerError) as caught:
                    await client.refine("allegro_rh", "sphere", self.candidates)
                self.assertEqual(caught.exception.code, grpc.StatusCode.UNAVAILABLE)
                self.assertIn("no frogger server reachable", str(caught.exception))

        asyncio.run(body())


if __name__ == "__main__":
    sys.exit(main())
