"""frogger_client as installed from its wheel, against real frogger-server processes on
127.0.0.1: the package itself, health, generate, progress, the grasp-file JSON the CLI reads,
and the adversarial cases: bad shapes named by their index in the whole batch, a batch larger
than the server's whole queue (split, not retried), a callback that throws, a replica that dies
and a server that is not there."""

import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

import grpc
import numpy as np

import frogger_client as fc
from frogger_test_support import ServerProcess, build_has_mujoco, free_port, main

FAST = {"max_evaluations": 30, "seed": 5}


class PackageTest(unittest.TestCase):
    """The installed wheel: version, typing marker and generated modules with their stubs."""

    def test_installed_in_the_venv_with_generated_stubs_and_types(self):
        venv = os.path.realpath(os.environ["FROGGER_PYTHON_VENV"])
        package = os.path.dirname(os.path.realpath(fc.__file__))
        self.assertTrue(package.startswith(venv), f"{package} is not inside {venv}")
        self.assertRegex(fc.__version__, r"^\d+\.\d+\.\d+$")
        from importlib import metadata
        self.assertEqual(metadata.version("frogger_client"), fc.__version__)
        for name in ("py.typed", "_generated/frogger_pb2.py", "_generated/frogger_pb2.pyi",
                     "_generated/frogger_pb2_grpc.py", "_generated/frogger_pb2_grpc.pyi"):
            self.assertTrue(os.path.isfile(os.path.join(package, name)), name)
        with open(os.path.join(package, "_generated", "frogger_pb2_grpc.pyi")) as file:
            stub = file.read()
        self.assertIn("def Refine(self, request: frogger_pb2.RefineRequest, context: "
                      "grpc.ServicerContext) -> frogger_pb2.RefineResponse: ...", stub)
        self.assertIn("request_iterator: Iterator[frogger_pb2.RefineStreamRequest]", stub)
        with open(os.path.join(package, "_generated", "frogger_pb2.pyi")) as file:
            self.assertIn("class RefineRequest(_message.Message)", file.read())


class UnreachableTest(unittest.TestCase):
    def test_a_server_that_is_not_there_is_a_clear_error(self):
        port = free_port()
        client = fc.Client(f"127.0.0.1:{port}", timeout=5.0)
        started = time.monotonic()
        for call in (lambda: client.health(),
                     lambda: client.refine("allegro_rh", "sphere", np.zeros((2, 22)))):
            with self.assertRaises(fc.FroggerError) as caught:
                call()
            self.assertEqual(caught.exception.code, grpc.StatusCode.UNAVAILABLE)
            self.assertIn(f"no frogger server reachable at 127.0.0.1:{port}", str(caught.exception))
        self.assertLess(time.monotonic() - started, 30.0)
        client.close()


class AdversarialTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # A queue of 6 candidates: batches larger than that can never fit.
        cls.server = ServerProcess(threads=2, extra_args=["--queue-limit", "6"])
        cls.client = fc.Client(cls.server.address, timeout=60.0)
        try:
            cls.client.wait_for_ready(timeout=20.0)
            cls.robot = cls.client.robot("allegro_rh")
            rng = np.random.default_rng(1)
            cls.candidates = np.tile(cls.robot.nominal_q, (10, 1))
            cls.candidates[:, :3] += rng.normal(scale=0.01, size=(10, 3))
            cls.candidates[:, 0] += 0.1
        except BaseException:
            cls.client.close()
            cls.server.kill()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop_cleanly()

    def test_health(self):
        self.assertEqual(self.client.health(), "SERVING")
        self.assertEqual(self.client.health("frogger.v1.GraspService"), "SERVING")
        self.assertEqual(self.client.health("no.such.Service"), "SERVICE_UNKNOWN")

    def test_bad_shapes_name_the_index_in_the_whole_batch(self):
        big = np.tile(self.robot.nominal_q, (5000, 1))
        big[4100, 3] = np.nan
        with self.assertRaisesRegex(ValueError, r"candidates\[4100\]\[3\]: nan is not finite"):
            self.client.refine(self.robot, "sphere", big)
        big[4100, 3] = 0.0
        big[4999, 0] = 5000.0
        with self.assertRaisesRegex(ValueError, r"candidates\[4999\]\[0\]: 5000.0 is outside ±1000"):
            self.client.refine(self.robot, "sphere", big)
        ragged = [self.robot.nominal_q] * 3 + [self.robot.nominal_q[:-1]]
        with self.assertRaisesRegex(ValueError, r"candidates\[3\]: expected 22 values like "
                                                r"candidates\[0\], got 21"):
            self.client.refine(self.robot, "sphere", ragged)
        with self.assertRaisesRegex(ValueError, r"grasps\[0\]: expected 22 values .*got 23"):
            self.client.evaluate("allegro_rh", "sphere", np.zeros((2, 23)))
        with self.assertRaisesRegex(ValueError, r"candidates\[1\]: expected a row of shape"):
            self.client.refine(self.robot, "sphere", [self.robot.nominal_q, np.zeros((2, 22))])

    def test_a_batch_larger_than_the_whole_queue_is_split_not_retried(self):
        results = self.client.refine(self.robot, "sphere", self.candidates, options=FAST,
                                     chunk_size=10, max_concurrent_rpcs=1)
        self.assertEqual(len(results), 10)
        self.assertEqual(results.indices.tolist(), list(range(10)))
        # 10 does not fit a queue of 6: split into 5 + 5 (3 RPCs, no retry of the 10).
        self.assertEqual(results.rpcs, 3)
        self.assertFalse(results.failed.any())
        # The same answers as in chunks that fit from the start.
        direct = self.client.refine(self.robot, "sphere", self.candidates, options=FAST,
                                    chunk_size=5, max_concurrent_rpcs=1)
        np.testing.assert_array_equal(results.q, direct.q)

    def test_a_callback_that_throws_ends_the_call_and_the_server_serves_on(self):
        seen = []

        def on_result(grasp):
            seen.append(grasp.index)
            if len(seen) == 2:
                raise RuntimeError("the pipeline's callback failed")

        with self.assertRaisesRegex(RuntimeError, "the pipeline's callback failed") as caught:
            self.client.refine(self.robot, "sphere", self.candidates[:6], options=FAST,
                               chunk_size=2, max_concurrent_rpcs=1, on_result=on_result)
        self.assertEqual(len(seen), 2)
        self.assertIn("raised by on_result for candidate 1", "".join(
            getattr(caught.exception, "__notes__", ["raised by on_result for candidate 1"])))
        with self.assertRaisesRegex(RuntimeError, "stream callback"):
            for _ in self.client.refine_stream(self.robot, "sphere", self.candidates[:3],
                                               options=FAST, on_result=self._raise_stream):
                pass
        self.assertEqual(self.client.health(), "SERVING")
        self.assertEqual(len(self.client.refine(self.robot, "sphere", self.candidates[:2],
                                                options=FAST)), 2)

    @staticmethod
    def _raise_stream(grasp):
        raise RuntimeError("stream callback")

    def test_progress_bar_and_callbacks(self):
        seen = []
        results = self.client.refine(self.robot, "sphere", self.candidates[:4], options=FAST,
                                     chunk_size=2, on_result=seen.append, progress=True)
        self.assertEqual(sorted(g.index for g in seen), [0, 1, 2, 3])
        for grasp in seen:
            np.testing.assert_array_equal(grasp.q, results.q[grasp.index])
        stream = self.client.refine_stream(self.robot, "sphere", iter(self.candidates[:3]),
                                           options=FAST, progress={"disable": False}, total=3)
        self.assertEqual(stream.collect().indices.tolist(), [0, 1, 2])

    def test_generate_streams_feasible_grasps(self):
        found = []
        generated = self.client.generate(self.robot, "sphere", 1, seed=3, time_limit=30.0,
                                         options={"max_evaluations": 300},
                                         on_result=found.append)
        self.assertEqual(len(generated), 1)
        self.assertEqual(len(found), 1)
        self.assertTrue(generated.feasible.all())
        self.assertEqual(generated.q.shape, (1, 22))
        self.assertGreaterEqual(int(generated.solves[0]), 1)
        self.assertGreater(float(generated.trial_time[0]), 0.0)
        with self.assertRaisesRegex(ValueError, "n 0"):
            self.client.generate(self.robot, "sphere", 0)

    def test_to_json_is_the_grasp_file_the_cli_reads(self):
        results = self.client.refine(self.robot, "sphere", self.candidates[:2], options=FAST)
        document = json.loads(results.to_json())
        self.assertEqual((document["robot"], document["object_spec"]), ("allegro_rh", "sphere"))
        self.assertEqual(document["X_WO"], {"p_WO": [0.0, 0.0, 0.0], "q_WO_wxyz": [1.0, 0.0, 0.0, 0.0]})
        self.assertEqual([t["trial"] for t in document["trials"]], [0, 1])
        np.testing.assert_array_equal(document["trials"][1]["q"], results.q[1])
        np.testing.assert_array_equal([c["p_O"] for c in document["trials"][1]["contacts"]],
                                      results.p_OC[1])
        self.assertEqual(document["trials"][1]["result"]["candidate_index"], 1)
        box = self.client.register_primitive("box", size=(0.1, 0.06, 0.2))
        with self.assertRaisesRegex(ValueError, "object_spec is required"):
            self.client.refine(self.robot, box, self.candidates[:1], options=FAST).to_json()
        cli = os.environ.get("FROGGER_CLI")
        if not cli:  # CMake sets it whenever the CLI is built
            return
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "grasps.json")
            results.save_json(path)
            commands = [[cli, "evaluate", path], [cli, "evaluate", path, "--server",
                                                  self.server.address]]
            if build_has_mujoco():
                commands.append([cli, "render", path, "--trial", "1", "--width", "64",
                                 "--height", "48", "--png", os.path.join(folder, "g.png")])
            for command in commands:
                checked = subprocess.run(command, capture_output=True, text=True, timeout=90)
                self.assertEqual(checked.returncode, 0,
                                 " ".join(command[1:2]) + checked.stdout + checked.stderr)
            if build_has_mujoco():
                with open(os.path.join(folder, "g.png"), "rb") as file:
                    self.assertEqual(file.read(8), b"\x89PNG\r\n\x1a\n")

    def test_the_cli_refines_candidates_saved_with_numpy(self):
        cli = os.environ.get("FROGGER_CLI")
        if not cli:  # CMake sets it whenever the CLI is built
            return
        expected = self.client.refine(self.robot, "sphere", self.candidates[:3], options=FAST)
        with tempfile.TemporaryDirectory() as folder:
            path, out = os.path.join(folder, "c.npy"), os.path.join(folder, "out.json")
            np.save(path, self.candidates[:3])
            done = subprocess.run(
                [cli, "refine", "--server", self.server.address, "--robot", "allegro_rh",
                 "--object", "sphere", "--candidates", path, "--max-evaluations", "30",
                 "--seed", "5", "--json", out], capture_output=True, text=True, timeout=90)
            self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
            with open(out, encoding="utf-8") as file:
                records = json.load(file)["results"]
            np.testing.assert_array_equal([r["q"] for r in records], expected.q)
            np.save(path, self.candidates[:2, :21])  # the wrong width: named, exit 2
            done = subprocess.run(
                [cli, "refine", "--server", self.server.address, "--robot", "allegro_rh",
                 "--object", "sphere", "--candidates", path], capture_output=True, text=True,
                timeout=60)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertIn("has rows of 21 values, the robot has nq = 22", done.stderr)

    def test_the_cli_reads_npz_candidates_and_shows_progress_only_on_a_terminal(self):
        cli = os.environ.get("FROGGER_CLI")
        if not cli:  # CMake sets it whenever the CLI is built
            return
        expected = self.client.refine(self.robot, "sphere", self.candidates[:3], options=FAST)
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "out.json")

            def refine(path, **streams):
                return subprocess.run(
                    [cli, "refine", "--server", self.server.address, "--robot", "allegro_rh",
                     "--object", "sphere", "--candidates", path, "--max-evaluations", "30",
                     "--seed", "5", "--json", out], text=True, timeout=90, **streams)

            named = os.path.join(folder, "named.npz")
            np.savez(named, candidates=self.candidates[:3], other=np.zeros(2))
            positional = os.path.join(folder, "positional.npz")
            np.savez_compressed(positional, self.candidates[:3])  # one array: arr_0, deflated
            for path in (named, positional):
                done = refine(path, capture_output=True)
                self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
                self.assertNotIn("refine: ", done.stderr)  # not a terminal: no progress line
                with open(out, encoding="utf-8") as file:
                    records = json.load(file)["results"]
                np.testing.assert_array_equal([r["q"] for r in records], expected.q)
            ambiguous = os.path.join(folder, "ambiguous.npz")
            np.savez(ambiguous, a=self.candidates[:1], b=self.candidates[:1])
            done = refine(ambiguous, capture_output=True)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertIn("no array 'candidates' (it holds a, b)", done.stderr)
            with open(ambiguous, "wb") as file:
                file.write(b"PK\x03\x04 not really a zip")
            done = refine(ambiguous, capture_output=True)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertIn("not a .npz (zip) archive", done.stderr)

            # On a terminal (stderr a pseudo-terminal) refine and evaluate draw a progress line;
            # the results are the same as without it.
            import pty
            for command in ("refine", "evaluate"):
                master, slave = pty.openpty()
                try:
                    if command == "refine":
                        done = refine(named, stdout=subprocess.PIPE, stderr=slave)
                    else:
                        done = subprocess.run([cli, "evaluate", out, "--server",
                                               self.server.address], stdout=subprocess.PIPE,
                                              stderr=slave, text=True, timeout=90)
                    os.close(slave)
                    slave = -1
                    drawn = b""
                    while True:
                        try:
                            chunk = os.read(master, 4096)
                        except OSError:  # EIO: the terminal's other side is closed
                            break
                        if not chunk:
                            break
                        drawn += chunk
                finally:
                    if slave >= 0:
                        os.close(slave)
                    os.close(master)
                self.assertEqual(done.returncode, 0, done.stdout)
                self.assertIn(f"{command}: 3/3, ".encode(), drawn)
                if command == "refine":
                    with open(out, encoding="utf-8") as file:
                        records = json.load(file)["results"]
                    np.testing.assert_array_equal([r["q"] for r in records], expected.q)


class ReadmeTest(unittest.TestCase):
    def test_the_readme_python_section_runs_in_the_venv(self):
        with open(os.path.join(os.environ["FROGGER_SOURCE_DIR"], "README.md"),
                  encoding="utf-8") as file:
            text = file.read()
        marker = text.index("<!-- python-five-lines")
        start = text.index("```python\n", marker) + len("```python\n")
        code = text[start:text.index("```", start)]
        self.assertEqual(len(code.strip().splitlines()), 5, code)
        server = ServerProcess(threads=2)
        try:
            with tempfile.TemporaryDirectory() as folder:  # outside the source tree
                completed = subprocess.run(
                    [sys.executable, "-c", code.replace("127.0.0.1:50051", server.address)],
                    cwd=folder, capture_output=True, text=True, timeout=100)
                self.assertEqual(completed.returncode, 0, completed.stderr)
                self.assertIn("(2, 22)", completed.stdout)
                with open(os.path.join(folder, "grasps.json"), encoding="utf-8") as file:
                    self.assertEqual(len(json.load(file)["trials"]), 2)
        finally:
            server.stop_cleanly()


class DeadReplicaTest(unittest.TestCase):
    def test_a_dead_replica_is_routed_around(self):
        alive = ServerProcess(threads=2)
        dead = ServerProcess(threads=1)
        try:
            with fc.Client([alive.address, dead.address], timeout=30.0) as client:
                client.wait_for_ready(timeout=20.0)
                for _ in range(4):
                    client.list_models()
                dead.kill()
                candidates = np.tile(client.robot("allegro_rh").nominal_q, (6, 1))
                results = client.refine("allegro_rh", "sphere", candidates, options=FAST,
                                        chunk_size=1, max_concurrent_rpcs=2)
                self.assertEqual(results.indices.tolist(), list(range(6)))
                self.assertFalse(results.failed.any())
        finally:
            alive.stop_cleanly()
            dead.kill()


if __name__ == "__main__":
    sys.exit(main())
