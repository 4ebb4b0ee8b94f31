"""frogger_client against a live frogger-server on loopback: registration, numpy round trip,
streaming with K candidates in flight, errors as exceptions, and the pure helpers."""

import json
import os
import subprocess
import sys
import unittest

import grpc
import numpy as np

import frogger_client as fc
from frogger_client.rotations import matrix_from_rotation_vector, rotation_vector_from_matrix
from frogger_test_support import ServerProcess, build_has_mujoco, main

ASSETS = os.environ.get("FROGGER_ASSETS_DIR", "")
EXAMPLES = os.environ["FROGGER_PYTHON_EXAMPLES"]  # the source tree's; the package is the venv's
sys.path.insert(0, EXAMPLES)
from learning_pipeline import StandInSampler  # noqa: E402  (the example is importable)

# Short solves keep the suite fast; the assertions do not depend on convergence.
FAST = {"max_evaluations": 40, "seed": 7}


class HelperTest(unittest.TestCase):
    """Pure client-side pieces: no server needed."""

    def test_target_list_becomes_ipv4_scheme(self):
        self.assertEqual(fc.target_string(["127.0.0.1:1", "127.0.0.1:2"]),
                         "ipv4:127.0.0.1:1,127.0.0.1:2")
        self.assertEqual(fc.target_string(["[::1]:1", "[::1]:2"]), "ipv6:[::1]:1,[::1]:2")
        self.assertEqual(fc.target_string("dns:///frogger-headless:50051"),
                         "dns:///frogger-headless:50051")
        with self.assertRaisesRegex(ValueError, "dns:///"):
            fc.target_string(["frogger-a:1", "frogger-b:2"])
        with self.assertRaisesRegex(ValueError, "mix"):
            fc.target_string(["127.0.0.1:1", "[::1]:2"])

    def test_service_config_balances_and_retries_unavailable_only(self):
        config = json.loads(fc.service_config())
        self.assertEqual(config["loadBalancingConfig"], [{"round_robin": {}}])
        policy = config["methodConfig"][0]["retryPolicy"]
        self.assertEqual(policy["retryableStatusCodes"], ["UNAVAILABLE"])
        self.assertEqual(config["methodConfig"][0]["name"], [{"service": "frogger.v1.GraspService"}])

    def test_rotation_vector_round_trip_against_rodrigues(self):
        rng = np.random.default_rng(3)
        for angle in (0.0, 1e-9, 1e-4, 0.5, 1.5, 2.5, np.pi - 1e-7, np.pi):
            for _ in range(10):
                axis = rng.normal(size=3)
                axis /= np.linalg.norm(axis)
                R = matrix_from_rotation_vector(angle * axis)
                # Independent oracle: the axis is R's fixed direction, the angle its trace.
                self.assertLess(np.abs(R @ axis - axis).max(), 1e-12)
                self.assertAlmostEqual(np.trace(R), 1.0 + 2.0 * np.cos(angle), places=12)
                # ... and R v is Rodrigues' rotation of v by +angle about axis (this tells R
                # from its transpose, which the two checks above cannot).
                v = rng.normal(size=3)
                rotated = (v * np.cos(angle) + np.cross(axis, v) * np.sin(angle)
                           + axis * axis.dot(v) * (1.0 - np.cos(angle)))
                self.assertLess(np.abs(R @ v - rotated).max(), 1e-12)
                self.assertLess(np.abs(R.T @ R - np.eye(3)).max(), 1e-12)
                omega = rotation_vector_from_matrix(R)
                self.assertLess(np.abs(matrix_from_rotation_vector(omega) - R).max(), 1e-12)
                if angle < np.pi - 1e-6:  # at π, ±axis are both right
                    self.assertLess(np.abs(omega - angle * axis).max(), 1e-9)

    def test_rotation_vectors_of_scipy_rotations_and_matrix_batches(self):
        from scipy.spatial.transform import Rotation
        from frogger_client.rotations import rotation_vectors
        rotations = Rotation.random(5, random_state=2)
        omegas = rotation_vectors(rotations)
        self.assertEqual(omegas.shape, (5, 3))
        for omega, R in zip(omegas, rotations.as_matrix()):
            np.testing.assert_allclose(matrix_from_rotation_vector(omega), R, atol=1e-12)
        np.testing.assert_allclose(rotation_vectors(rotations.as_matrix()), omegas, atol=1e-9)
        with self.assertRaisesRegex(ValueError, r"shape \(2, 2\)"):
            rotation_vectors(np.eye(2))

    def test_rotation_vector_hand_computed(self):
        # A quarter turn about +z takes x to y (right-handed), never to -y.
        R = matrix_from_rotation_vector(np.array([0.0, 0.0, np.pi / 2]))
        np.testing.assert_allclose(R @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
        np.testing.assert_allclose(R @ [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], atol=1e-15)
        # A half turn about +x flips y and z.
        np.testing.assert_allclose(matrix_from_rotation_vector(np.array([np.pi, 0.0, 0.0])),
                                   np.diag([1.0, -1.0, -1.0]), atol=1e-15)

    def test_quaternion_from_matrix_against_the_axis_angle_formula(self):
        from frogger_client.rotations import quaternion_from_matrix
        rng = np.random.default_rng(3)
        angles = np.r_[rng.uniform(0.0, np.pi, 300), 0.0, 1e-9, np.pi - 1e-9, np.pi]
        for theta in angles:  # every branch of Shepperd's method, half turns included
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            q = quaternion_from_matrix(matrix_from_rotation_vector(theta * axis))
            expected = np.r_[np.cos(theta / 2), np.sin(theta / 2) * axis]  # Hamilton (w, x, y, z)
            if q @ expected < 0:  # q and -q are one rotation; w >= 0 leaves only w = 0 open
                self.assertLess(abs(q[0]), 1e-12, f"theta {theta}: w < 0 or the wrong rotation")
                expected = -expected
            np.testing.assert_allclose(q, expected, atol=1e-12, err_msg=f"theta {theta}")

    def test_stand_in_sampler_faces_the_object(self):
        nominal = np.linspace(0.0, 1.0, 22)
        noiseless = dict(object_radius=0.05, standoff=0.02, joint_noise=0.0,
                         position_noise=0.0, rotation_noise=0.0, seed=1)
        rows = StandInSampler(nominal, **noiseless).batch(5)
        self.assertEqual(rows.shape, (5, 22))
        np.testing.assert_array_equal(rows[:, 6:], np.tile(nominal[6:], (5, 1)))
        for row in rows:
            R_WB = matrix_from_rotation_vector(row[3:6])
            p_WP = row[0:3] + R_WB @ np.array([0.0, 0.0, 0.095])  # the palm origin
            self.assertAlmostEqual(np.linalg.norm(p_WP), 0.07, places=12)
            normal_W = R_WB @ np.array([1.0, 0.0, 0.0])
            np.testing.assert_allclose(normal_W, -p_WP / np.linalg.norm(p_WP), atol=1e-12)
        noisy = StandInSampler(nominal, 0.05, seed=4).batch(3)
        np.testing.assert_array_equal(noisy, StandInSampler(nominal, 0.05, seed=4).batch(3))

    def test_bad_candidate_shapes_raise_before_any_rpc(self):
        client = fc.Client("127.0.0.1:1")  # nothing listens: the error must come first
        with self.assertRaisesRegex(ValueError, r"shape \(2, 2, 2\)"):
            client.refine("allegro_rh", "sphere", np.zeros((2, 2, 2)))
        with self.assertRaisesRegex(ValueError, "N >= 1"):
            client.refine("allegro_rh", "sphere", np.zeros((0, 22)))
        with self.assertRaisesRegex(ValueError, "primitive 'torus'"):
            client.register_primitive("torus", radius=1.0)
        with self.assertRaises(ValueError):  # protobuf names the unknown field
            client.refine("allegro_rh", "sphere", np.zeros((1, 22)), options={"mu": 0.5})
        client.close()


class LiveServerTest(unittest.TestCase):
    """Registration and errors (need a server, not the refiner)."""

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(threads=2)
        cls.client = fc.Client(cls.server.address, timeout=60.0)
        cls.client.wait_for_ready(timeout=20.0)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop_cleanly()

    def test_builtin_robot_describes_its_coordinates(self):
        robot = self.client.robot("allegro_rh")
        self.assertEqual(robot.nq, 22)
        self.assertTrue(robot.floating_base)
        self.assertEqual(robot.coordinate_names[:6],
                         ("base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"))
        self.assertEqual(robot.fingertips, ("index", "middle", "ring", "thumb"))
        self.assertEqual(robot.nominal_q.dtype, np.float64)
        self.assertEqual(robot.q_lower.shape, (22,))
        self.assertTrue(np.all(robot.q_lower[6:] <= robot.q_upper[6:]))

    def test_register_robot_from_files_is_content_addressed(self):
        folder = os.path.join(ASSETS, "robots", "barrett_bh280")
        args = (os.path.join(folder, "barrett_bh280.urdf"),
                os.path.join(folder, "barrett_bh280.hand.json"))
        first = self.client.register_robot(*args)
        second = self.client.register_robot(*args)
        self.assertRegex(first.id, r"^sha256:[0-9a-f]{64}$")
        self.assertEqual(first.id, second.id)
        self.assertTrue(second.already_registered)
        self.assertEqual(self.client.robot(first.id).coordinate_names, first.coordinate_names)

    def test_register_mesh_and_primitive(self):
        cup = self.client.register_object(os.path.join(ASSETS, "objects", "cup.obj"))
        self.assertRegex(cup.id, r"^sha256:")
        self.assertTrue(np.all(cup.aabb_max > cup.aabb_min))
        box = self.client.register_primitive("box", size=(0.1, 0.06, 0.2))
        np.testing.assert_allclose(box.aabb_max, [0.05, 0.03, 0.1])
        self.assertTrue(box.watertight)
        self.assertAlmostEqual(box.volume, 0.1 * 0.06 * 0.2, places=12)
        self.assertEqual(self.client.object(box.id).id, box.id)

    def test_register_mesh_with_convex_pieces(self):
        import tempfile
        bracket = os.path.join(ASSETS, "objects", "l_bracket.obj")
        with tempfile.TemporaryDirectory() as folder:
            pieces = []
            # The bracket's two boxes (builtin: legs 80 x 60 mm, 12 mm thick, 32 mm wide).
            for name, lo, hi in (("a", (-0.04, -0.016, -0.03), (0.04, 0.016, -0.018)),
                                 ("b", (-0.04, -0.016, -0.018), (-0.028, 0.016, 0.03))):
                path = os.path.join(folder, name + ".obj")
                with open(path, "w") as out:
                    for i in range(8):
                        out.write("v %g %g %g\n" % tuple(hi[k] if i >> k & 1 else lo[k] for k in range(3)))
                    out.write("f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
                              "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n")
                pieces.append(path)
            plain = self.client.register_object(bracket)
            split = self.client.register_object(bracket, convex_pieces=pieces)
        self.assertEqual((plain.convex_pieces, split.convex_pieces), (0, 2))
        self.assertNotEqual(plain.id, split.id)

    def test_bad_input_surfaces_as_froggererror(self):
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.register_primitive("sphere", radius=-1.0)
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.robot("no_such_robot")
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        # A wrong-length candidate is rejected by the client, which knows the robot's nq.
        with self.assertRaisesRegex(ValueError, r"candidates\[0\]: expected 22 values .*got 21"):
            self.client.refine("allegro_rh", "sphere", np.zeros((2, 21)))
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.refine("allegro_rh", "sphere", np.zeros((1, 22)),
                               options={"friction_coefficient": -1.0})
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("INVALID_ARGUMENT", str(caught.exception))

    def test_invalid_field_is_surfaced_structurally(self):
        # The server sends google.rpc.BadRequest in grpc-status-details-bin; FroggerError
        # decodes it (message text unchanged).
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.refine("allegro_rh", "sphere", np.zeros((1, 22)),
                               options={"friction_coefficient": 11.0})
        error = caught.exception
        self.assertEqual(error.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(len(error.field_violations), 1)
        self.assertEqual(error.field_violations[0].field, "options.friction_coefficient")
        self.assertIn(f"options.friction_coefficient: {error.field_violations[0].description}",
                      error.details)
        self.assertIsNone(error.retry_delay)

    def test_unknown_object_is_not_found_not_reregistered(self):
        with self.assertRaises(fc.FroggerError) as caught:
            self.client.refine("allegro_rh", "sha256:" + "0" * 64, np.zeros((1, 22)))
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)

    def test_missing_urdf_mesh_is_named(self):
        folder = self.id().replace(".", "_")
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), folder + ".urdf")
        with open(path, "w", encoding="utf-8") as file:
            file.write('<robot name="r"><link name="a"><collision><geometry>'
                       '<mesh filename="package://r/meshes/finger.stl"/></geometry></collision>'
                       '</link></robot>')
        try:
            with self.assertRaisesRegex(FileNotFoundError, "package://r/meshes/finger.stl"):
                self.client.register_robot(path, path)
        finally:
            os.remove(path)


class RefineTest(unittest.TestCase):
    """Refine and RefineStream (an UNIMPLEMENTED answer is a failure: Refine is wired)."""

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(threads=2)
        cls.client = fc.Client(cls.server.address, timeout=60.0)
        try:
            cls.client.wait_for_ready(timeout=20.0)
            cls.robot = cls.client.robot("allegro_rh")
            cls.sphere = cls.client.object("sphere")
            sampler = StandInSampler(cls.robot.nominal_q,
                                     object_radius=float(cls.sphere.aabb_max[0]), seed=11)
            cls.candidates = sampler.batch(12)
            cls.batch = cls.client.refine(cls.robot, cls.sphere, cls.candidates, options=FAST)
        except BaseException:
            cls.client.close()
            cls.server.kill()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop_cleanly()

    def test_numpy_round_trip(self):
        r = self.batch
        n = len(self.candidates)
        self.assertEqual(len(r), n)
        self.assertEqual((r.q.shape, r.q.dtype), ((n, 22), np.float64))
        self.assertEqual((r.feasible.shape, r.feasible.dtype), ((n,), np.bool_))
        for array in (r.normalized_min_weight, r.epsilon, r.solve_time, r.nlopt_status,
                      r.iterations, *r.violations.values()):
            self.assertEqual(array.shape, (n,))
        self.assertEqual(r.p_OC.shape, (n, 4, 3))
        self.assertEqual(r.quat_WB.shape, (n, 4))
        self.assertEqual(r.rpcs, 1)
        self.assertTrue(np.all(np.isfinite(r.q)))
        self.assertTrue(np.all(r.solve_time > 0.0))
        self.assertLessEqual(r.normalized_min_weight.max(), 1.0 + 1e-9)
        for i, message in enumerate(r.messages):
            self.assertEqual(message.candidate_index, i)
            np.testing.assert_array_equal(r.q[i], np.asarray(message.q))
            self.assertEqual(r.feasible[i], message.feasible)
        # The base pose reported is the one q* encodes (position and rotation vector).
        np.testing.assert_allclose(r.p_WB, r.q[:, 0:3], atol=1e-12)
        for i in range(n):
            w, x, y, z = r.quat_WB[i]
            R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                          [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                          [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
            np.testing.assert_allclose(R, matrix_from_rotation_vector(r.q[i, 3:6]), atol=1e-9)
        # Feasible means every violation within the default tolerances.
        within = ((r.violations["surface"] <= 5e-4) & (r.violations["collision"] <= 1e-3)
                  & (r.violations["joint_limits"] <= 1e-2) & (r.violations["min_weight"] <= 1e-5))
        np.testing.assert_array_equal(r.feasible, within)

    def test_evaluate_with_the_physics_check(self):
        grasps = self.batch.q[:2]
        plain = self.client.evaluate(self.robot, self.sphere, grasps, options=FAST)
        self.assertFalse(plain.simulated.any())
        self.assertFalse(plain.shaky_pickup_success.any())
        simulation = {"seed": 2, "gravity_test": False}
        if not build_has_mujoco():
            # Without MuJoCo the physics check is absent, and says so.
            with self.assertRaises(fc.FroggerError) as absent:
                self.client.evaluate(self.robot, self.sphere, grasps, options=FAST,
                                     simulation=simulation)
            self.assertEqual(absent.exception.code, grpc.StatusCode.UNIMPLEMENTED)
            return
        # Built with MuJoCo: any error (UNIMPLEMENTED included) fails the test.
        checked = self.client.evaluate(self.robot, self.sphere, grasps, options=FAST,
                                       simulation=simulation)
        self.assertEqual(checked.simulated.tolist(), [True, True])
        np.testing.assert_array_equal(checked.normalized_min_weight, plain.normalized_min_weight)
        for i, message in enumerate(checked.messages):
            sim = message.simulation
            self.assertEqual(checked.shaky_pickup_success[i], sim.shaky_pickup_success)
            self.assertEqual(len(sim.gravity_episodes), 0)  # gravity_test off
            self.assertFalse(checked.gravity_success[i])
            self.assertIn(sim.object_geometry, ("primitive", "convex_hull", "convex_pieces"))
            self.assertGreater(sim.simulated_time, 0.0)
            # Success means the object stayed within the default thresholds.
            if sim.shaky_pickup_success:
                self.assertLessEqual(sim.max_translation, 0.02)
        with self.assertRaises(fc.FroggerError) as bad:
            self.client.evaluate(self.robot, self.sphere, grasps[:1],
                                 simulation={"max_rotation": -1.0})
        self.assertEqual(bad.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("simulation.max_rotation", bad.exception.details)

    def test_results_do_not_depend_on_chunking(self):
        chunked = self.client.refine(self.robot, self.sphere, self.candidates, options=FAST,
                                     chunk_size=5, max_concurrent_rpcs=2)
        self.assertEqual(chunked.rpcs, 3)
        np.testing.assert_array_equal(chunked.q, self.batch.q)
        self.assertEqual([m.candidate_index for m in chunked.messages], list(range(12)))

    def test_stream_keeps_k_in_flight(self):
        produced = []

        def producer():
            for start in range(0, 12, 3):  # batches of 3, as a sampler would yield them
                produced.append(start)
                yield self.candidates[start:start + 3]

        stream = self.client.refine_stream(self.robot, self.sphere, producer(), in_flight=4,
                                           options=FAST)
        answers = {}
        for grasp in stream:
            self.assertIsNone(grasp.error)
            self.assertNotIn(grasp.index, answers)
            answers[grasp.index] = grasp
            self.assertLessEqual(stream.sent - stream.received, 4)
        self.assertEqual(sorted(answers), list(range(12)))
        self.assertLessEqual(stream.max_in_flight, 4)
        self.assertGreaterEqual(stream.max_in_flight, 2)  # the window was actually used
        self.assertEqual((stream.sent, stream.received), (12, 12))
        # Candidate i of a stream is refined exactly as candidate i of a batch.
        streamed = np.stack([answers[i].q for i in range(12)])
        np.testing.assert_array_equal(streamed, self.batch.q)
        np.testing.assert_array_equal([answers[i].feasible for i in range(12)],
                                      self.batch.feasible)

    def test_stream_checks_rows_with_their_index_in_the_stream(self):
        # Batches of 2, then a short row: its index counts every row before it.
        rows = [self.candidates[0:2], self.candidates[2:4], self.candidates[4][:-1]]
        with self.assertRaisesRegex(ValueError, r"candidates\[4\]: expected 22 values, got 21"):
            list(self.client.refine_stream(self.robot, self.sphere, rows, in_flight=2,
                                           options=FAST))
        bad = self.candidates[:3].copy()
        bad[2, 5] = np.inf
        with self.assertRaisesRegex(ValueError, r"candidates\[5\]\[5\]: inf is not finite"):
            list(self.client.refine_stream(self.robot, self.sphere, [self.candidates[:3], bad],
                                           options=FAST))

    def test_stream_with_bad_setup_raises(self):
        with self.assertRaises(fc.FroggerError) as caught:
            list(self.client.refine_stream(self.robot, "sha256:" + "1" * 64,
                                           self.candidates[:2], options=FAST))
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)

    def test_stream_reports_a_failing_producer(self):
        def producer():
            yield self.candidates[0]
            raise RuntimeError("sampler crashed")

        with self.assertRaisesRegex(RuntimeError, "sampler crashed"):
            list(self.client.refine_stream(self.robot, self.sphere, producer(), options=FAST))

    def test_reregisters_on_a_replica_that_lacks_the_object(self):
        # Two replicas behind one round-robin channel; the box is registered through the
        # channel, so only one of them has it until a NOT_FOUND makes the client register again.
        other = ServerProcess(threads=1)
        try:
            with fc.Client([self.server.address, other.address], timeout=60.0) as client:
                client.wait_for_ready(timeout=20.0)
                for _ in range(4):  # let both subchannels connect before picking
                    client.list_models()
                box = client.register_primitive("box", size=(0.05, 0.05, 0.08))
                result = client.refine(self.robot, box, self.candidates[:6], options=FAST,
                                       chunk_size=1, max_concurrent_rpcs=1)
                self.assertEqual(len(result), 6)
                self.assertGreater(result.rpcs, 6)  # at least one NOT_FOUND, then a retry
            for address in (self.server.address, other.address):
                with fc.Client(address) as direct:
                    self.assertEqual(direct.object(box.id).id, box.id)
        finally:
            other.stop_cleanly()

    def test_learning_pipeline_example_runs(self):
        script = os.path.join(EXAMPLES, "learning_pipeline.py")
        completed = subprocess.run(
            [sys.executable, script, "--target", self.server.address, "--batches", "2",
             "--batch-size", "4", "--in-flight", "3", "--max-evaluations", "40"],
            capture_output=True, text=True, timeout=120, env=os.environ)
        self.assertEqual(completed.returncode, 0, completed.stderr)
        self.assertRegex(completed.stdout, r"refined 8/8 candidates in .* candidates/s")
        self.assertRegex(completed.stdout, r"acceptance rate \d+\.\d %")

    def test_notebook_example_runs(self):
        import tempfile
        with tempfile.TemporaryDirectory() as folder:
            completed = subprocess.run(
                [sys.executable, os.path.join(EXAMPLES, "notebook.py"), "--target",
                 self.server.address, "--n", "4", "--keep", "2", "--max-evaluations", "30",
                 "--out", folder], capture_output=True, text=True, timeout=120, env=os.environ)
            self.assertEqual(completed.returncode, 0, completed.stderr)
            self.assertRegex(completed.stdout, r"feasible \d+/4")
            self.assertRegex(completed.stdout, r"m·l\* .* \| ")  # the printed histogram
            for name in ("quality.png", "best_grasp.png", "grasps.json"):
                self.assertTrue(os.path.isfile(os.path.join(folder, name)), name)
            # The server's picture where the build can draw, else the reason.
            rendered = os.path.isfile(os.path.join(folder, "best_render.png"))
            self.assertEqual(rendered, os.environ.get("FROGGER_WITH_RENDER") == "1")
            if not rendered:
                self.assertIn("no picture from this server", completed.stdout)


if __name__ == "__main__":
    sys.exit(main())
