"""Re-registration across replicas: three frogger-server replicas on loopback plus an address
where nothing listens, behind one round-robin channel. A model registered through the channel
reaches one replica; when another answers NOT_FOUND, the client registers it again on EVERY
replica (each through its own channel, passing over the dead one), so that with sequential
one-candidate calls every replica ends up serving the model — blocking and asyncio clients,
batches and asyncio streams (restarted with the same rows after re-registering)."""

import asyncio
import sys
import unittest

import numpy as np

import frogger_client as fc
from frogger_client._replicas import replica_addresses
from frogger_test_support import ServerProcess, free_port, main

FAST = {"max_evaluations": 15, "seed": 1}
CALLS = 6


class ReregistrationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.replicas = [ServerProcess(threads=1, metrics=True) for _ in range(3)]
        cls.dead = f"127.0.0.1:{free_port()}"
        cls.target = [r.address for r in cls.replicas] + [cls.dead]

    @classmethod
    def tearDownClass(cls):
        for replica in cls.replicas:
            replica.stop_cleanly()

    def served(self):
        return [r.refined_candidates() for r in self.replicas]

    def check_every_replica_served_and_has(self, before, object_id):
        """Every replica refined more than `before` (self.served() earlier) and holds the object."""
        after = self.served()
        for address, b, a in zip(self.target, before, after):
            self.assertGreater(a, b, f"replica {address} never served: {before} -> {after}")
        for replica in self.replicas:
            with fc.Client(replica.address) as direct:
                self.assertEqual(direct.object(object_id).id, object_id, replica.address)

    def test_target_addresses(self):
        self.assertEqual(replica_addresses("ipv4:127.0.0.1:1,127.0.0.1:2"),
                         ["127.0.0.1:1", "127.0.0.1:2"])
        self.assertEqual(replica_addresses(fc.target_string(["[::1]:5", "[::1]:6"])),
                         ["[::1]:5", "[::1]:6"])
        self.assertEqual(replica_addresses("dns:///localhost:7")[0].rsplit(":", 1)[1], "7")
        self.assertIn("127.0.0.1:8", replica_addresses("localhost:8"))
        self.assertEqual(replica_addresses("127.0.0.1:9"), ["127.0.0.1:9"])
        self.assertIsNone(replica_addresses("unix:/tmp/frogger.sock"))
        self.assertIsNone(replica_addresses("localhost"))  # no port: left to gRPC

    def test_sequential_calls_reach_every_replica(self):
        before = self.served()
        with fc.Client(self.target, timeout=60.0) as client:
            client.wait_for_ready(timeout=20.0)
            for _ in range(9):  # let every subchannel connect (or fail), so round_robin uses all
                client.list_models()
            robot = client.robot("allegro_rh")
            box = client.register_primitive("box", size=(0.05, 0.06, 0.08))
            for i in range(CALLS):
                result = client.refine(robot, box, robot.nominal_q, options=FAST)
                self.assertEqual(len(result), 1, f"call {i}")
        self.check_every_replica_served_and_has(before, box.id)

    def test_async_client_registers_on_every_replica_too(self):
        before = self.served()

        async def run():
            async with fc.AsyncClient(self.target, timeout=60.0) as client:
                await client.wait_for_ready(timeout=20.0)
                for _ in range(9):
                    await client.list_models()
                robot = await client.robot("allegro_rh")
                sphere = await client.register_primitive("sphere", radius=0.037)
                for _ in range(CALLS):
                    await client.refine(robot, sphere, robot.nominal_q, options=FAST)
                return sphere

        sphere = asyncio.run(run())
        self.check_every_replica_served_and_has(before, sphere.id)

    def test_async_streams_restart_after_registering_on_every_replica(self):
        before = self.served()

        async def run():
            async with fc.AsyncClient(self.target, timeout=60.0) as client:
                await client.wait_for_ready(timeout=20.0)
                for _ in range(9):
                    await client.list_models()
                robot = await client.robot("allegro_rh")
                capsule = await client.register_primitive("capsule", radius=0.02, length=0.05)
                rows = np.tile(robot.nominal_q, (2, 1))
                rows[1, 0] += 0.01
                for i in range(CALLS):
                    answers = [g async for g in client.refine_stream(
                        robot, capsule, iter(rows), in_flight=1, options=FAST)]
                    # Both candidates answered once, by their position in the stream.
                    self.assertEqual(sorted(g.index for g in answers), [0, 1], f"stream {i}")
                    self.assertTrue(all(g.error is None for g in answers), f"stream {i}")
                return capsule

        capsule = asyncio.run(run())
        self.check_every_replica_served_and_has(before, capsule.id)

    def test_no_live_replica_raises_the_registration_failure(self):
        dead_only = [f"127.0.0.1:{free_port()}", f"127.0.0.1:{free_port()}"]
        client = fc.Client(dead_only, timeout=2.0)
        try:
            request = fc.pb.RegisterObjectRequest(
                primitive=fc.pb.Primitive(sphere=fc.pb.Primitive.Sphere(radius=0.03)))
            with client._lock:  # as if registered earlier, before every replica went away
                client._object_requests["sha256:" + "1" * 64] = request
            with self.assertRaises(fc.FroggerError) as raised:
                client._reregister("", "sha256:" + "1" * 64)
            self.assertEqual(raised.exception.code.name, "UNAVAILABLE")
        finally:
            client.close()


if __name__ == "__main__":
    sys.exit(main())
