"""Scale-out on loopback: three frogger-server replicas behind one round-robin channel, a batch
of 300 candidates spread over them, one replica killed (SIGKILL) mid-batch. Every candidate must
get exactly one result (none lost, none duplicated), identical to a single server's result, and
every replica must have served some of the batch."""

import os
import sys
import threading
import time
import unittest

import numpy as np

import frogger_client as fc
from frogger_test_support import ServerProcess, main

sys.path.insert(0, os.environ["FROGGER_PYTHON_EXAMPLES"])
from learning_pipeline import StandInSampler  # noqa: E402

NUM_CANDIDATES = 300
CHUNK = 10
OPTIONS = {"max_evaluations": 25, "seed": 3}


class ScaleOutTest(unittest.TestCase):
    def setUp(self):
        self.replicas = [ServerProcess(threads=1, metrics=True) for _ in range(3)]

    def tearDown(self):
        # The victim was SIGKILLed (-9); every other replica must exit 0 after SIGTERM.
        for replica in self.replicas:
            if replica is self.replicas[2]:
                replica.stop()
            else:
                replica.stop_cleanly()

    def test_batch_survives_a_replica_killed_mid_batch(self):
        client = fc.Client([r.address for r in self.replicas], timeout=60.0)
        client.wait_for_ready(timeout=20.0)
        for _ in range(6):  # let every subchannel connect, so round_robin uses all three
            client.list_models()
        robot = client.robot("allegro_rh")
        # Registered through the channel, so it reaches one replica: the others answer NOT_FOUND
        # and the client registers it again where needed.
        box = client.register_primitive("box", size=(0.06, 0.06, 0.1))
        candidates = StandInSampler(robot.nominal_q, object_radius=0.07, seed=5).batch(
            NUM_CANDIDATES)

        outcome = {}

        def run_batch():
            try:
                outcome["results"] = client.refine(robot, box, candidates, options=OPTIONS,
                                                   chunk_size=CHUNK, max_concurrent_rpcs=6)
            except Exception as error:  # reported by the main thread
                outcome["error"] = error

        batch = threading.Thread(target=run_batch)
        batch.start()
        victim = self.replicas[2]
        deadline = time.monotonic() + 60.0
        while victim.refined_candidates() < 3 * CHUNK and time.monotonic() < deadline:
            time.sleep(0.02)
        served_by_victim = victim.refined_candidates()
        self.assertGreaterEqual(served_by_victim, 3 * CHUNK, "the victim got too few chunks")
        self.assertTrue(batch.is_alive(), "the batch ended before the kill: make it longer")
        victim.kill()
        batch.join(timeout=90.0)
        self.assertFalse(batch.is_alive(), "the batch did not finish after the kill")
        if "error" in outcome:
            raise outcome["error"]
        results = outcome["results"]

        # Exactly one result per candidate, in order.
        self.assertEqual(len(results), NUM_CANDIDATES)
        self.assertEqual([m.candidate_index for m in results.messages],
                         list(range(NUM_CANDIDATES)))
        self.assertEqual(results.q.shape, (NUM_CANDIDATES, robot.nq))
        survivors = [r.refined_candidates() for r in self.replicas[:2]]
        self.assertTrue(all(count > 0 for count in survivors), survivors)
        self.assertGreaterEqual(sum(survivors) + served_by_victim, NUM_CANDIDATES)
        print(f"\ncandidates refined per replica: {survivors[0]}, {survivors[1]}, "
              f"{served_by_victim} (killed); {results.rpcs} RPCs for "
              f"{NUM_CANDIDATES // CHUNK} chunks, {results.wall_time:.2f} s", file=sys.stderr)

        # Each result is the one a single server computes for that candidate (chunks are
        # whole RPCs, so the chunking matches and the results must be identical).
        with fc.Client(self.replicas[0].address, timeout=60.0) as single:
            reference = single.refine(robot, box, candidates, options=OPTIONS, chunk_size=CHUNK,
                                      max_concurrent_rpcs=2)
        np.testing.assert_array_equal(results.q, reference.q)
        np.testing.assert_array_equal(results.feasible, reference.feasible)
        client.close()


if __name__ == "__main__":
    sys.exit(main())
