"""Robot and object descriptions: registration requests built from files, and what the server
reports back about a cached model."""

import os
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from ._proto import pb


@dataclass(frozen=True)
class Robot:
    """A robot the server has cached. q vectors follow ``coordinate_names`` (SI: m, rad).

    ``id`` is the content id (or a built-in name such as "allegro_rh") to pass to refine().
    """

    id: str
    name: str
    floating_base: bool
    coordinate_names: Tuple[str, ...]
    q_lower: np.ndarray
    q_upper: np.ndarray
    nominal_q: np.ndarray
    fingertips: Tuple[str, ...]
    already_registered: bool = False
    message: Optional["pb.RobotInfo"] = field(default=None, repr=False, compare=False)

    @property
    def nq(self) -> int:
        """Number of coordinates of q."""
        return len(self.coordinate_names)

    @classmethod
    def from_message(cls, info: "pb.RobotInfo", already_registered: bool = False) -> "Robot":
        return cls(id=info.robot_id, name=info.name, floating_base=info.floating_base,
                   coordinate_names=tuple(info.coordinate_names),
                   q_lower=np.asarray(info.q_lower, dtype=np.float64),
                   q_upper=np.asarray(info.q_upper, dtype=np.float64),
                   nominal_q=np.asarray(info.nominal_q, dtype=np.float64),
                   fingertips=tuple(f.name for f in info.fingertips),
                   already_registered=already_registered, message=info)


@dataclass(frozen=True)
class GraspObject:
    """An object the server has cached; geometry in the object frame O (m, m^3)."""

    id: str
    name: str
    aabb_min: np.ndarray
    aabb_max: np.ndarray
    watertight: bool
    volume: float
    warnings: Tuple[str, ...]
    already_registered: bool = False
    convex_pieces: int = 0  # convex decomposition pieces registered with it (physics check)
    message: Optional["pb.ObjectInfo"] = field(default=None, repr=False, compare=False)

    @classmethod
    def from_message(cls, info: "pb.ObjectInfo", already_registered: bool = False) -> "GraspObject":
        report = info.report
        return cls(id=info.object_id, name=info.name,
                   aabb_min=np.array([report.aabb_min.x, report.aabb_min.y, report.aabb_min.z]),
                   aabb_max=np.array([report.aabb_max.x, report.aabb_max.y, report.aabb_max.z]),
                   watertight=report.watertight, volume=report.volume,
                   warnings=tuple(report.warnings), already_registered=already_registered,
                   convex_pieces=info.convex_pieces, message=info)


def _read_bytes(path: str, what: str) -> bytes:
    try:
        with open(path, "rb") as file:
            return file.read()
    except OSError as error:
        raise FileNotFoundError(f"{what} '{path}': {error.strerror}") from error


def _mesh_candidates(filename: str, urdf_dir: str, mesh_dirs: Sequence[str]) -> List[str]:
    """Where a URDF mesh reference may live on disk, most specific first."""
    if filename.startswith("package://"):
        # package://<package>/<relative>: without ROS, look beside the URDF and in mesh_dirs.
        relative = filename[len("package://"):].partition("/")[2]
    elif filename.startswith("file://"):
        return [filename[len("file://"):]]
    elif os.path.isabs(filename):
        return [filename]
    else:
        relative = filename
    roots = list(mesh_dirs) + [urdf_dir, os.path.dirname(urdf_dir)]
    return [os.path.join(root, relative) for root in roots]


def robot_request_from_files(urdf_path: str, hand_spec_path: str,
                             mesh_dirs: Sequence[str] = ()) -> "pb.RegisterRobotRequest":
    """A RegisterRobotRequest with the URDF, the hand spec and every mesh the URDF references.

    Raises FileNotFoundError naming the URDF <mesh> filename that no candidate path matches,
    ValueError for a URDF that is not XML.
    """
    urdf = _read_bytes(urdf_path, "URDF").decode("utf-8")
    hand_spec = _read_bytes(hand_spec_path, "hand spec").decode("utf-8")
    try:
        root = ElementTree.fromstring(urdf)
    except ElementTree.ParseError as error:
        raise ValueError(f"URDF '{urdf_path}': not well-formed XML: {error}") from error
    urdf_dir = os.path.dirname(os.path.abspath(urdf_path))
    meshes: Dict[str, bytes] = {}
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename")
        if not filename or filename in meshes:
            continue
        candidates = _mesh_candidates(filename, urdf_dir, mesh_dirs)
        found = next((path for path in candidates if os.path.isfile(path)), None)
        if found is None:
            raise FileNotFoundError(f"URDF '{urdf_path}': <mesh filename=\"{filename}\"> not "
                                    f"found (looked at {', '.join(candidates)})")
        meshes[filename] = _read_bytes(found, "mesh")
    return pb.RegisterRobotRequest(
        urdf=urdf, hand_spec=hand_spec,
        meshes=[pb.MeshFile(filename=name, data=data) for name, data in sorted(meshes.items())])


def object_request_from_mesh(mesh_path: str, scale: Optional[float] = None,
                             mesh_format: Optional[str] = None,
                             convex_pieces: Sequence[str] = ()) -> "pb.RegisterObjectRequest":
    """A RegisterObjectRequest for a mesh file; ``scale`` turns its units into metres.
    ``convex_pieces``: mesh files of a convex decomposition (e.g. a YCB ``collisions/``
    folder), scaled alike, for the server's physics check (Evaluate with ``simulation``)."""

    def source_of(path: str, what: str, file_format: Optional[str]) -> "pb.MeshSource":
        if file_format is None:
            file_format = os.path.splitext(path)[1].lstrip(".").lower()
        source = pb.MeshSource(data=_read_bytes(path, what), format=file_format)
        if scale is not None:
            source.scale = float(scale)
        return source

    return pb.RegisterObjectRequest(
        mesh=source_of(mesh_path, "mesh", mesh_format),
        convex_pieces=[source_of(p, f"convex_pieces[{i}]", None) for i, p in enumerate(convex_pieces)])


def object_request_from_primitive(shape: str, **dimensions) -> "pb.RegisterObjectRequest":
    """A RegisterObjectRequest for an analytic solid centred at O (metres), e.g.
    ``("sphere", radius=0.04)``, ``("box", size=(0.1, 0.05, 0.2))``,
    ``("cylinder", radius=0.03, length=0.1)``, ``("capsule", radius=0.02, length=0.1)``,
    ``("ellipsoid", semi_axes=(0.05, 0.04, 0.03))``. The server validates the values."""
    vector_fields = {"box": "size", "ellipsoid": "semi_axes"}
    scalar_fields = {"sphere": ("radius",), "cylinder": ("radius", "length"),
                     "capsule": ("radius", "length")}
    if shape in vector_fields:
        name = vector_fields[shape]
        expected = {name}
    elif shape in scalar_fields:
        expected = set(scalar_fields[shape])
    else:
        raise ValueError(f"primitive '{shape}': expected one of sphere, box, cylinder, capsule, "
                         "ellipsoid")
    if set(dimensions) != expected:
        raise ValueError(f"primitive '{shape}': expected the dimensions {sorted(expected)}, "
                         f"got {sorted(dimensions)}")
    primitive = pb.Primitive()
    message = getattr(primitive, shape)
    message.SetInParent()  # selects the oneof even when every dimension is 0 (server rejects it)
    if shape in vector_fields:
        x, y, z = (float(v) for v in dimensions[vector_fields[shape]])
        target = getattr(message, vector_fields[shape])
        target.x, target.y, target.z = x, y, z
    else:
        for name in expected:
            setattr(message, name, float(dimensions[name]))
    return pb.RegisterObjectRequest(primitive=primitive)
