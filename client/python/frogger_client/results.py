"""Refinement results as numpy arrays (one row per candidate) and as single streamed grasps."""

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from ._proto import pb
from .errors import FroggerError, status_code_from_number

#: The constraint violations of a result, in the order of ConstraintViolations in the proto.
VIOLATION_NAMES = ("joint_limits", "surface", "collision", "min_weight", "coupling",
                   "force_closure", "edge_margin")


@dataclass
class RefineResults:
    """Results of a batch, row i belonging to candidate i. Units SI, frames as in the proto.

    Attributes:
        q: (N, nq) refined configurations q* in the robot's canonical coordinate order.
        feasible: (N,) bool, every constraint within tolerance at q*.
        normalized_min_weight: (N,) m·l* at q* (dimensionless, <= 1; > 0 robust force closure).
        epsilon: (N,) Ferrari-Canny epsilon at q* (-1 outside the wrench hull).
        violations: name -> (N,) constraint violation (see VIOLATION_NAMES), each >= 0.
        p_WB: (N, 3) base position at q* (m); quat_WB: (N, 4) base orientation (w, x, y, z).
        p_OC: (N, F, 3) contact points in the object frame (m), F fingertips.
        n_O: (N, F, 3) inward unit surface normals at the contacts.
        nlopt_status: (N,) NLopt result codes; iterations, function_evaluations: (N,) counts.
        solve_time: (N,) server-side wall-clock time of each solve (s).
        shaky_pickup_success, gravity_success: (N,) bool, the physics check's outcomes
            (evaluate(..., simulation=...)); False where no simulation ran (see simulated).
        simulated: (N,) bool, the result carries a physics check (messages[i].simulation).
        wall_time: client-side wall-clock time of the whole call (s).
        rpcs: RPCs the call needed, retries included.
        messages: the GraspResult messages themselves.
    """

    q: np.ndarray
    feasible: np.ndarray
    normalized_min_weight: np.ndarray
    epsilon: np.ndarray
    violations: Dict[str, np.ndarray]
    p_WB: np.ndarray
    quat_WB: np.ndarray
    p_OC: np.ndarray
    n_O: np.ndarray
    nlopt_status: np.ndarray
    iterations: np.ndarray
    function_evaluations: np.ndarray
    solve_time: np.ndarray
    shaky_pickup_success: np.ndarray
    gravity_success: np.ndarray
    simulated: np.ndarray
    wall_time: float = 0.0
    rpcs: int = 0
    messages: List["pb.GraspResult"] = field(default_factory=list, repr=False)

    def __len__(self) -> int:
        return len(self.messages)

    @property
    def acceptance_rate(self) -> float:
        """Fraction of feasible results (0 for an empty batch)."""
        return float(self.feasible.mean()) if len(self) else 0.0


def results_from_messages(messages: Sequence["pb.GraspResult"], wall_time: float = 0.0,
                          rpcs: int = 0) -> RefineResults:
    """Stacks GraspResult messages (already in candidate order) into arrays.

    Raises FroggerError when a candidate failed on the server (GraspResult.error: its fault is
    isolated to it, the other results are real) rather than stacking an empty row."""
    for message in messages:
        if message.HasField("error"):
            raise FroggerError(status_code_from_number(message.error.code), message.error.message)
    n = len(messages)
    nq = len(messages[0].q) if n else 0
    fingertips = len(messages[0].contacts) if n else 0
    for i, message in enumerate(messages):
        if len(message.q) != nq or len(message.contacts) != fingertips:
            raise ValueError(f"result {i}: {len(message.q)} coordinates and "
                             f"{len(message.contacts)} contacts, expected {nq} and {fingertips}")

    def vector(get, dtype=np.float64) -> np.ndarray:
        return np.fromiter((get(m) for m in messages), dtype=dtype, count=n)

    def contact_array(get) -> np.ndarray:
        values = [[get(c) for c in m.contacts] for m in messages]
        return np.asarray(values, dtype=np.float64).reshape(n, fingertips, 3)

    base = [m.base_pose for m in messages]
    return RefineResults(
        q=np.asarray([list(m.q) for m in messages], dtype=np.float64).reshape(n, nq),
        feasible=vector(lambda m: m.feasible, bool),
        normalized_min_weight=vector(lambda m: m.normalized_min_weight),
        epsilon=vector(lambda m: m.epsilon),
        violations={name: vector(lambda m, name=name: getattr(m.violations, name))
                    for name in VIOLATION_NAMES},
        p_WB=np.asarray([[p.position.x, p.position.y, p.position.z] for p in base],
                        dtype=np.float64).reshape(n, 3),
        quat_WB=np.asarray([_quaternion(p) for p in base], dtype=np.float64).reshape(n, 4),
        p_OC=contact_array(lambda c: (c.p_OC.x, c.p_OC.y, c.p_OC.z)),
        n_O=contact_array(lambda c: (c.n_O.x, c.n_O.y, c.n_O.z)),
        nlopt_status=vector(lambda m: m.nlopt_status, np.int32),
        iterations=vector(lambda m: m.iterations, np.int64),
        function_evaluations=vector(lambda m: m.function_evaluations, np.int64),
        solve_time=vector(lambda m: m.solve_time),
        shaky_pickup_success=vector(lambda m: m.simulation.shaky_pickup_success, bool),
        gravity_success=vector(lambda m: m.simulation.gravity_success, bool),
        simulated=vector(lambda m: m.HasField("simulation"), bool),
        wall_time=wall_time,
        rpcs=rpcs,
        messages=list(messages),
    )


def _quaternion(pose: "pb.Pose"):
    # An unset orientation is the identity rotation (proto convention), not the zero quaternion.
    if not pose.HasField("orientation"):
        return (1.0, 0.0, 0.0, 0.0)
    o = pose.orientation
    return (o.w, o.x, o.y, o.z)


@dataclass
class StreamedGrasp:
    """One answer of a stream: a refined grasp, or the in-band error of that candidate.

    Attributes:
        index: position of the candidate in the stream (0-based; answers may come out of order).
        q: (nq,) q* (None on error); feasible, normalized_min_weight, epsilon, solve_time as in
            RefineResults.
        error: why the candidate has no result (e.g. INVALID_ARGUMENT naming the field, or
            RESOURCE_EXHAUSTED: retry it later), else None.
        message: the GraspResult message (None on error).
    """

    index: int
    q: Optional[np.ndarray] = None
    feasible: bool = False
    normalized_min_weight: float = float("nan")
    epsilon: float = float("nan")
    solve_time: float = 0.0
    error: Optional[FroggerError] = None
    message: Optional["pb.GraspResult"] = field(default=None, repr=False)

    @classmethod
    def from_result(cls, index: int, result: "pb.GraspResult") -> "StreamedGrasp":
        return cls(index=index, q=np.asarray(result.q, dtype=np.float64),
                   feasible=result.feasible,
                   normalized_min_weight=result.normalized_min_weight,
                   epsilon=result.epsilon, solve_time=result.solve_time, message=result)
