"""Request pieces built from Python values, and the client-side checks of candidate batches.

Candidates are checked before any RPC, and every error names the row's index in the whole batch
(as the caller numbered it, not within a chunk): ``candidates[4100]: expected 22 values, got 21``.
"""

from typing import Iterable, Iterator, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._proto import pb

OptionsLike = Union[None, "pb.RefineOptions", Mapping]
PoseLike = Union[None, "pb.Pose", Tuple[Sequence[float], Sequence[float]]]
SimulationLike = Union[None, bool, "pb.SimulationOptions", Mapping]

#: Configuration coordinates the server accepts (m or rad), see the proto's Candidate.q.
COORDINATE_BOUND = 1000.0


def refine_options(options: OptionsLike) -> "pb.RefineOptions":
    """A RefineOptions from None, a message, or a dict of its fields, e.g. {"friction_coefficient":
    0.5, "method": "METHOD_WU", "tolerances": {"surface": 1e-3}} (unknown names: ValueError)."""
    if options is None:
        return pb.RefineOptions()
    if isinstance(options, pb.RefineOptions):
        return options
    return pb.RefineOptions(**dict(options))


def simulation_options(simulation: SimulationLike) -> Optional["pb.SimulationOptions"]:
    if simulation is None or simulation is False:
        return None
    if simulation is True:
        return pb.SimulationOptions()
    if isinstance(simulation, pb.SimulationOptions):
        return simulation
    return pb.SimulationOptions(**dict(simulation))


def pose(value: PoseLike) -> Optional["pb.Pose"]:
    """X_WO from a pb.Pose or (p_WO (m), quaternion (w, x, y, z))."""
    if value is None or isinstance(value, pb.Pose):
        return value
    position, quaternion = value
    x, y, z = (float(v) for v in position)
    w, qx, qy, qz = (float(v) for v in quaternion)
    return pb.Pose(position=pb.Vector3(x=x, y=y, z=z),
                   orientation=pb.Quaternion(w=w, x=qx, y=qy, z=qz))


def _check_rows(array: np.ndarray, nq: Optional[int], first: int, what: str) -> None:
    """Lengths, finiteness and range of the rows of a (B, n) array; row i is what[first + i]."""
    if nq is not None and array.shape[1] != nq:
        raise ValueError(f"{what}[{first}]: expected {nq} values, got {array.shape[1]}")
    bad = ~np.isfinite(array) | (np.abs(array) > COORDINATE_BOUND)
    if bad.any():
        row, column = (int(v) for v in np.argwhere(bad)[0])
        value = array[row, column]
        reason = "not finite" if not np.isfinite(value) else f"outside ±{COORDINATE_BOUND:g}"
        raise ValueError(f"{what}[{first + row}][{column}]: {value!r} is {reason}")


def candidate_matrix(candidates, nq: Optional[int] = None, what: str = "candidates") -> np.ndarray:
    """(N, nq) float64 rows from an array or a sequence of rows, checked.

    ValueError naming the index in the whole batch for a row of the wrong length, a value that
    is not finite or outside ±1000, and for a batch that is not (N, nq) with N >= 1.
    """
    if isinstance(candidates, np.ndarray):
        array = candidates
    else:
        rows = list(candidates)
        # A ragged list would become an object array (or fail) in numpy: name the row instead.
        lengths = [np.shape(row) for row in rows]
        for index, shape in enumerate(lengths):
            if len(shape) != 1:
                raise ValueError(f"{what}[{index}]: expected a row of shape (nq,), got shape {shape}")
            if shape != lengths[0]:
                raise ValueError(f"{what}[{index}]: expected {lengths[0][0]} values like "
                                 f"{what}[0], got {shape[0]}")
        array = np.asarray(rows)
    try:
        array = np.asarray(array, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{what}: not an array of numbers ({error})") from None
    if array.ndim == 1:
        array = array[np.newaxis, :]
    if array.ndim != 2 or array.shape[0] == 0:
        raise ValueError(f"{what}: expected an array of shape (N, nq) with N >= 1, got shape "
                         f"{array.shape}")
    _check_rows(array, nq, 0, what)
    return array


def batch_rows(item, nq: Optional[int], first: int, what: str = "candidates") -> np.ndarray:
    """One item of a stream, a (nq,) row or a (B, nq) batch, as checked (B, nq) rows; the rows
    are what[first], what[first + 1], ... of the whole stream."""
    try:
        array = np.asarray(item, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{what}[{first}]: not an array of numbers ({error})") from None
    if array.ndim == 1:
        array = array[np.newaxis, :]
    if array.ndim != 2:
        raise ValueError(f"{what}[{first}]: expected rows of shape (nq,) or batches (B, nq), "
                         f"got shape {array.shape}")
    _check_rows(array, nq, first, what)
    return array


def candidate_rows(candidates: Iterable, nq: Optional[int] = None,
                   what: str = "candidates") -> Iterator[np.ndarray]:
    """Flattens an iterable of (nq,) rows and/or (B, nq) batches into checked (nq,) rows.

    The index in an error is the row's position in the whole stream."""
    index = 0
    for item in candidates:
        for row in batch_rows(item, nq, index, what):
            yield row
            index += 1


def candidate_messages(rows: np.ndarray):
    return [pb.Candidate(q=pb.JointVector(values=row.tolist())) for row in rows]
