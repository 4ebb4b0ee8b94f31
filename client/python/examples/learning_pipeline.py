#!/usr/bin/env python3
"""A learning pipeline's loop against a frogger server.

A stand-in for a learned grasp sampler (on a GPU, in a real pipeline) produces batches of noisy
candidate grasps; they are streamed to the server with a bounded number in flight, the refined
grasps are collected as they come back, the feasible ones are kept, and the loop reports
throughput and acceptance rate.

    venv/bin/python client/python/examples/learning_pipeline.py --target 127.0.0.1:50051

(venv: a virtual environment with frogger_client installed, see client/python/README.md.)

The stand-in places the palm facing the object from a random direction at a random roll, then
adds Gaussian noise to the base pose and the joints (what a learned sampler's output looks like
before refinement). Its palm geometry defaults to allegro_rh's hand spec (the palm link is the
URDF root, palm origin (0, 0, 0.095) m, normal +x, fingers along +z); --hand-spec reads another.
"""

import argparse
import json
import os
import sys
import time
from typing import Iterator, List

import numpy as np

import frogger_client as fc
from frogger_client.rotations import rotation_vector_from_matrix


class StandInSampler:
    """Noisy palm-facing candidates for a floating-base hand whose base is the palm link.

    Args:
        nominal_q: the robot's nominal configuration (RobotInfo.nominal_q), base first.
        object_radius: radius of a sphere around the object frame's origin that bounds it (m).
        standoff: distance from that sphere to the palm origin (m).
        palm_origin, palm_normal, finger_direction: the hand spec's palm, in the base frame.
        joint_noise, position_noise, rotation_noise: standard deviations of the noise added to
            the joints (rad), the base position (m) and the base rotation vector (rad).
        seed: the generator's seed; the same seed gives the same candidates.
    """

    def __init__(self, nominal_q, object_radius: float, standoff: float = 0.02,
                 palm_origin=(0.0, 0.0, 0.095), palm_normal=(1.0, 0.0, 0.0),
                 finger_direction=(0.0, 0.0, 1.0), joint_noise: float = 0.1,
                 position_noise: float = 0.01, rotation_noise: float = 0.1, seed: int = 0):
        self.nominal_q = np.asarray(nominal_q, dtype=np.float64)
        self.distance = object_radius + standoff
        self.p_BP = np.asarray(palm_origin, dtype=np.float64)
        normal = np.asarray(palm_normal, dtype=np.float64)
        finger = np.asarray(finger_direction, dtype=np.float64)
        # R_BP: the palm frame (x normal, z fingers) in the base frame.
        self.R_BP = np.column_stack([normal, np.cross(finger, normal), finger])
        self.joint_noise = joint_noise
        self.position_noise = position_noise
        self.rotation_noise = rotation_noise
        self.rng = np.random.default_rng(seed)

    def batch(self, size: int) -> np.ndarray:
        """(size, nq) candidates."""
        rows = np.tile(self.nominal_q, (size, 1))
        for row in rows:
            u = self.rng.normal(size=3)
            u /= np.linalg.norm(u)  # from the object towards the palm
            helper = self.rng.normal(size=3)
            finger = helper - (helper @ u) * u
            finger /= np.linalg.norm(finger)
            R_WP = np.column_stack([-u, np.cross(finger, -u), finger])
            R_WB = R_WP @ self.R_BP.T
            p_WB = self.distance * u - R_WB @ self.p_BP
            row[0:3] = p_WB + self.rng.normal(scale=self.position_noise, size=3)
            row[3:6] = (rotation_vector_from_matrix(R_WB)
                        + self.rng.normal(scale=self.rotation_noise, size=3))
            row[6:] += self.rng.normal(scale=self.joint_noise, size=row.size - 6)
        return rows


def palm_from_hand_spec(path: str) -> dict:
    with open(path, encoding="utf-8") as file:
        palm = json.load(file)["palm"]
    return {"palm_origin": palm["origin"], "palm_normal": palm["normal"],
            "finger_direction": palm["finger_direction"]}


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", default="127.0.0.1:50051",
                        help="server address, comma-separated replicas, or dns:///name:port")
    parser.add_argument("--robot", default="allegro_rh", help="a built-in robot name or id")
    parser.add_argument("--object", default="sphere", help="a built-in object name or id")
    parser.add_argument("--hand-spec", help="read the palm geometry from this .hand.json")
    parser.add_argument("--batches", type=int, default=4)
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--in-flight", type=int, default=16, help="candidates in flight (K)")
    parser.add_argument("--max-evaluations", type=int, default=None,
                        help="NLopt evaluations per solve (default: the server's)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--token", default=os.environ.get("FROGGER_AUTH_TOKEN") or None,
                        help="bearer token of the server (default: $FROGGER_AUTH_TOKEN)")
    parser.add_argument("--out", default=None, help="save the feasible q* here (.npy)")
    args = parser.parse_args(argv)

    target = args.target.split(",") if "," in args.target else args.target
    with fc.Client(target, token=args.token) as client:
        client.wait_for_ready(timeout=30.0)
        robot = client.robot(args.robot)
        obj = client.object(args.object)
        object_radius = float(np.linalg.norm(np.maximum(np.abs(obj.aabb_min),
                                                        np.abs(obj.aabb_max))))
        palm = palm_from_hand_spec(args.hand_spec) if args.hand_spec else {}
        sampler = StandInSampler(robot.nominal_q, object_radius, seed=args.seed, **palm)
        options = {"seed": args.seed}
        if args.max_evaluations is not None:
            options["max_evaluations"] = args.max_evaluations

        def candidates() -> Iterator[np.ndarray]:
            for _ in range(args.batches):
                yield sampler.batch(args.batch_size)  # a real pipeline: the model's forward pass

        kept: List[np.ndarray] = []
        answered = failed = 0
        started = time.monotonic()
        for grasp in client.refine_stream(robot, obj, candidates(), in_flight=args.in_flight,
                                          options=options):
            answered += 1
            if grasp.error is not None:
                failed += 1
                print(f"candidate {grasp.index}: {grasp.error}", file=sys.stderr)
            elif grasp.feasible:
                kept.append(grasp.q)
        elapsed = time.monotonic() - started

    total = args.batches * args.batch_size
    rate = len(kept) / answered if answered else 0.0
    print(f"refined {answered}/{total} candidates in {elapsed:.2f} s "
          f"({answered / elapsed:.1f} candidates/s), {failed} errors")
    print(f"feasible {len(kept)}: acceptance rate {100.0 * rate:.1f} %")
    if args.out:
        np.save(args.out, np.asarray(kept).reshape(len(kept), robot.nq))
        print(f"saved the feasible grasps to {args.out}")
    return 0 if answered == total and failed == 0 else 1


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except fc.FroggerError as error:
        print(f"learning_pipeline: {error}", file=sys.stderr)
        sys.exit(2)
