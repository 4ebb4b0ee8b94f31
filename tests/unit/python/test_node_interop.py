"""A second, independent gRPC stack: a Node.js client (@grpc/grpc-js + @grpc/proto-loader,
loading proto/ at run time) registers an object, describes a robot and refines one candidate
on the same server as the Python client and the C++ client (the `frogger` CLI's remote mode),
and must get the same ids and the same q*."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import frogger_client as fc
from frogger_test_support import ServerProcess, main

sys.path.insert(0, os.environ["FROGGER_PYTHON_EXAMPLES"])
from learning_pipeline import StandInSampler  # noqa: E402

OPTIONS = {"max_evaluations": 60, "seed": 2}


class NodeInteropTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # CMake registers this test only where node and npm are installed, and the
        # python_node_install fixture runs npm ci first: missing modules are a failure.
        node_dir = os.environ.get("FROGGER_NODE_DIR", "")
        if not os.path.isdir(os.path.join(node_dir, "node_modules", "@grpc", "grpc-js")):
            raise AssertionError(f"no node_modules in '{node_dir}': the python_node_install "
                                 "fixture (npm ci) did not install them")
        cls.server = ServerProcess(threads=2)
        cls.client = fc.Client(cls.server.address, timeout=60.0)
        cls.client.wait_for_ready(timeout=20.0)
        cls.robot = cls.client.robot("allegro_rh")
        cls.cylinder = cls.client.register_primitive("cylinder", radius=0.03, length=0.12)
        cls.q0 = StandInSampler(cls.robot.nominal_q, object_radius=0.065, seed=9).batch(1)[0]
        job = {"address": cls.server.address, "robot_id": "allegro_rh",
               "object": {"primitive": {"cylinder": {"radius": 0.03, "length": 0.12}}},
               "options": OPTIONS, "q": cls.q0.tolist()}
        completed = subprocess.run(
            [os.environ.get("FROGGER_NODE", "node"), os.path.join(node_dir, "refine_check.js")],
            input=json.dumps(job), capture_output=True, text=True, timeout=60)
        if completed.returncode != 0:
            cls.tearDownClass()
            raise AssertionError(f"refine_check.js failed: {completed.stderr}")
        cls.node = json.loads(completed.stdout)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop_cleanly()

    def test_node_gets_the_same_content_id_and_coordinates(self):
        self.assertEqual(self.node["object_id"], self.cylinder.id)
        self.assertEqual(tuple(self.node["coordinate_names"]), self.robot.coordinate_names)

    def test_node_refines_to_the_same_q(self):
        self.assertNotIn("code", self.node["refine"], self.node["refine"])
        python = self.client.refine(self.robot, self.cylinder, self.q0[None, :], options=OPTIONS)
        node_q = np.asarray(self.node["refine"]["q"], dtype=np.float64)
        # Same server, same request: bit-identical doubles through two independent stacks.
        np.testing.assert_array_equal(node_q, python.q[0])
        self.assertEqual(self.node["refine"]["feasible"], bool(python.feasible[0]))

    def test_node_refines_to_the_same_q_as_the_cpp_client(self):
        cli = os.environ.get("FROGGER_CLI", "")
        self.assertTrue(os.path.isfile(cli), f"FROGGER_CLI '{cli}' is not the built frogger CLI")
        self.assertNotIn("code", self.node["refine"], self.node["refine"])
        with tempfile.TemporaryDirectory() as directory:
            candidates = os.path.join(directory, "candidates.json")
            report = os.path.join(directory, "cpp.json")
            with open(candidates, "w") as stream:
                json.dump({"candidates": [self.q0.tolist()]}, stream)
            completed = subprocess.run(
                [cli, "refine", "--server", self.server.address, "--robot", "allegro_rh",
                 "--object", "cylinder:0.03,0.12", "--candidates", candidates,
                 "--max-evaluations", str(OPTIONS["max_evaluations"]), "--seed", str(OPTIONS["seed"]),
                 "--json", report], capture_output=True, text=True, timeout=60)
            self.assertEqual(completed.returncode, 0, completed.stdout + completed.stderr)
            with open(report) as stream:
                cpp = json.load(stream)["results"][0]
        node_q = np.asarray(self.node["refine"]["q"], dtype=np.float64)
        np.testing.assert_array_equal(node_q, np.asarray(cpp["q"], dtype=np.float64))
        self.assertEqual(self.node["refine"]["feasible"], cpp["feasible"])


if __name__ == "__main__":
    sys.exit(main())
