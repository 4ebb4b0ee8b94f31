"""Refinement results as numpy arrays (one row per candidate) and as single streamed grasps."""

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

import numpy as np
from google.protobuf import json_format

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
        indices: (N,) position of each row's candidate in the call's batch (0..N-1 for a whole
            batch; for the partial results of a failed call, which candidates were answered;
            for generate, the trial index).
        errors: per row, the FroggerError of a candidate that failed on the server while it was
            worked on (GraspResult.error; its row holds NaN and feasible False), else None.
        solves, trial_time: (N,) per generated grasp (generate only, else None).
        robot_id, object_id, options, coordinate_names, object_pose: what the call was made
            with (to_json).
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
    indices: Optional[np.ndarray] = None
    errors: List[Optional[FroggerError]] = field(default_factory=list, repr=False)
    solves: Optional[np.ndarray] = None
    trial_time: Optional[np.ndarray] = None
    robot_id: str = ""
    object_id: str = ""
    options: Optional["pb.RefineOptions"] = field(default=None, repr=False)
    coordinate_names: Sequence[str] = ()
    object_pose: Optional["pb.Pose"] = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.messages)

    @property
    def acceptance_rate(self) -> float:
        """Fraction of feasible results (0 for an empty batch)."""
        return float(self.feasible.mean()) if len(self) else 0.0

    @property
    def failed(self) -> np.ndarray:
        """(N,) bool: the candidate failed on the server (see errors)."""
        return np.array([e is not None for e in self.errors], dtype=bool)

    def best(self, k: int = 1) -> np.ndarray:
        """Row numbers of the k feasible results with the highest m·l*, best first."""
        feasible = np.flatnonzero(self.feasible)
        order = np.argsort(-self.normalized_min_weight[feasible], kind="stable")
        return feasible[order[:k]]

    def to_json(self, object_spec: Optional[str] = None, *, scale: float = 1.0,
                indent: Optional[int] = 2) -> str:
        """The results as a grasp file of the CLI: `frogger evaluate / simulate / render FILE`
        read it like one written by `frogger refine --json` ("trials": q in the canonical form,
        R_ref = I; X_WO; contacts), each record also carrying the whole GraspResult ("result").

        object_spec: the CLI's --object for the file (a built-in name, a primitive spec such as
        "box:0.1,0.06,0.2", or a mesh path, with ``scale``). Default: the object id when it is a
        built-in name; a registered object (sha256 id) needs it. Rows that failed on the server
        are left out.
        """
        if object_spec is None:
            if not self.object_id or self.object_id.startswith("sha256:"):
                raise ValueError("to_json: object_spec is required for a registered object "
                                 "(the CLI's --object: a built-in name, primitive spec or mesh)")
            object_spec = self.object_id
        options = self.options if self.options is not None else pb.RefineOptions()
        origin = options.torque_reference == pb.TORQUE_REFERENCE_OBJECT_ORIGIN
        pose = self.object_pose if self.object_pose is not None else pb.Pose()
        position = [pose.position.x, pose.position.y, pose.position.z]
        quaternion = list(_quaternion(pose))
        indices = self.indices if self.indices is not None else range(len(self.messages))
        errors = self.errors or [None] * len(self.messages)
        trials = []
        for index, message, error in zip(indices, self.messages, errors):
            if error is not None:
                continue
            trials.append({
                "trial": int(index),
                "q": list(message.q),
                "R_ref": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                "feasible": message.feasible,
                "l_norm": message.normalized_min_weight,
                "eps": message.epsilon,
                "contacts": [{"fingertip": c.fingertip, "p_O": [c.p_OC.x, c.p_OC.y, c.p_OC.z],
                              "n_O": [c.n_O.x, c.n_O.y, c.n_O.z]} for c in message.contacts],
                "result": json_format.MessageToDict(message, preserving_proto_field_name=True,
                                                    including_default_value_fields=True),
            })
        document: Dict[str, Any] = {
            "mode": "python",
            "robot": self.robot_id,
            "object": self.object_id,
            "object_spec": object_spec,
            "method": "wu" if options.method == pb.METHOD_WU else "frogger",
            "seed": options.seed,
            "options": {"scale": float(scale), "edge_margin": options.edge_margin,
                        "torque_reference": "origin" if origin else "com"},
            "X_WO": {"p_WO": position, "q_WO_wxyz": quaternion},
            "coordinate_names": list(self.coordinate_names),
            "trials": trials,
        }
        return json.dumps(document, indent=indent)

    def save_json(self, path: str, object_spec: Optional[str] = None, **kwargs) -> None:
        """Writes to_json(object_spec, **kwargs) to ``path``."""
        with open(path, "w", encoding="utf-8") as file:
            file.write(self.to_json(object_spec, **kwargs))


def candidate_error(message: "pb.GraspResult") -> Optional[FroggerError]:
    """The in-band error of a GraspResult (a candidate that failed on the server), else None."""
    if not message.HasField("error"):
        return None
    return FroggerError(status_code_from_number(message.error.code),
                        f"candidate {message.candidate_index}: {message.error.message}")


def results_from_messages(messages: Sequence["pb.GraspResult"], wall_time: float = 0.0,
                          rpcs: int = 0, *, nq: Optional[int] = None,
                          fingertips: Optional[int] = None,
                          indices: Optional[Sequence[int]] = None, **context) -> RefineResults:
    """Stacks GraspResult messages (already in candidate order) into arrays.

    A candidate that failed on the server (GraspResult.error: its fault is isolated to it) keeps
    its row, filled with NaN and feasible False, and its error in ``errors``. ``nq`` and
    ``fingertips`` size the rows when no answered result says (default: the first answer's).
    ``context``: robot_id, object_id, options, coordinate_names, solves, trial_time."""
    n = len(messages)
    errors = [candidate_error(m) for m in messages]
    answered = [m for m, e in zip(messages, errors) if e is None]
    if nq is None:
        nq = len(answered[0].q) if answered else 0
    if fingertips is None:
        fingertips = len(answered[0].contacts) if answered else 0
    for i, (message, error) in enumerate(zip(messages, errors)):
        if error is None and (len(message.q) != nq or len(message.contacts) != fingertips):
            raise ValueError(f"result {i}: {len(message.q)} coordinates and "
                             f"{len(message.contacts)} contacts, expected {nq} and {fingertips}")
    nan = float("nan")

    def vector(get, dtype=np.float64, missing=nan) -> np.ndarray:
        return np.fromiter((get(m) if e is None else missing for m, e in zip(messages, errors)),
                           dtype=dtype, count=n)

    def contact_array(get) -> np.ndarray:
        values = [[get(c) for c in m.contacts] if e is None else [(nan,) * 3] * fingertips
                  for m, e in zip(messages, errors)]
        return np.asarray(values, dtype=np.float64).reshape(n, fingertips, 3)

    def rows(get, width: int) -> np.ndarray:
        return np.asarray([get(m) if e is None else [nan] * width
                           for m, e in zip(messages, errors)], dtype=np.float64).reshape(n, width)

    return RefineResults(
        q=rows(lambda m: list(m.q), nq),
        feasible=vector(lambda m: m.feasible, bool, False),
        normalized_min_weight=vector(lambda m: m.normalized_min_weight),
        epsilon=vector(lambda m: m.epsilon),
        violations={name: vector(lambda m, name=name: getattr(m.violations, name))
                    for name in VIOLATION_NAMES},
        p_WB=rows(lambda m: [m.base_pose.position.x, m.base_pose.position.y,
                             m.base_pose.position.z], 3),
        quat_WB=rows(lambda m: _quaternion(m.base_pose), 4),
        p_OC=contact_array(lambda c: (c.p_OC.x, c.p_OC.y, c.p_OC.z)),
        n_O=contact_array(lambda c: (c.n_O.x, c.n_O.y, c.n_O.z)),
        nlopt_status=vector(lambda m: m.nlopt_status, np.int32, 0),
        iterations=vector(lambda m: m.iterations, np.int64, 0),
        function_evaluations=vector(lambda m: m.function_evaluations, np.int64, 0),
        solve_time=vector(lambda m: m.solve_time),
        shaky_pickup_success=vector(lambda m: m.simulation.shaky_pickup_success, bool, False),
        gravity_success=vector(lambda m: m.simulation.gravity_success, bool, False),
        simulated=vector(lambda m: m.HasField("simulation"), bool, False),
        wall_time=wall_time,
        rpcs=rpcs,
        messages=list(messages),
        indices=np.asarray(range(n) if indices is None else indices, dtype=np.int64),
        errors=errors,
        **context,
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
        error = candidate_error(result)
        if error is not None:
            return cls(index=index, error=error, message=result)
        return cls(index=index, q=np.asarray(result.q, dtype=np.float64),
                   feasible=result.feasible,
                   normalized_min_weight=result.normalized_min_weight,
                   epsilon=result.epsilon, solve_time=result.solve_time, message=result)


@dataclass
class Picture:
    """A picture of one grasp from Client.render: PNG bytes (8-bit RGB), the whole image's
    size (px), and the grasp as the server evaluated it (contacts, m·l*, feasibility). Shown
    inline by Jupyter (``_repr_png_``); ``save(path)`` writes the file."""

    png: bytes
    width: int
    height: int
    grasp: StreamedGrasp

    def save(self, path: str) -> None:
        with open(path, "wb") as file:
            file.write(self.png)

    def _repr_png_(self) -> bytes:
        return self.png

    def __repr__(self) -> str:
        return f"Picture({self.width}×{self.height} px, {len(self.png)} bytes PNG)"

    @classmethod
    def from_message(cls, response: "pb.RenderResponse") -> "Picture":
        return cls(png=response.png, width=response.width, height=response.height,
                   grasp=StreamedGrasp.from_result(0, response.grasp))
