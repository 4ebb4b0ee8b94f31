"""Objects observed by a sensor: RegisterObject requests from point clouds (field point_cloud)
and depth images (field depth), built from numpy arrays and checked here first.

Every check names the request field and the index, as the server would:
``points[17]: (nan, 0.1, 0.0) is not finite``, ``views[0].depth[4803] (row 10, column 3): -0.2 m
is negative``. The server then reconstructs a closed surface (ObjectReport.point_cloud says how
well it fits the input); its own limits (100 to 4,000,000 points, ...) are checked there.
"""

from typing import Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._proto import pb
from .rotations import quaternion_from_matrix

ReconstructionLike = Union[None, "pb.ReconstructionOptions", Mapping]
#: A camera pose X_WC: a 4 × 4 homogeneous matrix, a pb.Pose, or (p_WC (m), (w, x, y, z)).
PoseMatrixLike = Union[np.ndarray, Sequence, "pb.Pose"]

MAX_VIEWPOINTS = 64  # PointCloudSource.viewpoints
MAX_VIEWS = 16       # DepthSource.views
MAX_DEPTH = 100.0    # DepthView.depth (m)


def reconstruction_options(options: ReconstructionLike) -> "pb.ReconstructionOptions":
    """A ReconstructionOptions from None, a message or a dict of its fields (grid_resolution,
    neighbours, outlier_std_ratio)."""
    if options is None:
        return pb.ReconstructionOptions()
    if isinstance(options, pb.ReconstructionOptions):
        return options
    return pb.ReconstructionOptions(**dict(options))


def _float_array(values, what: str) -> np.ndarray:
    try:
        return np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{what}: not an array of numbers ({error})") from None


def _xyz_rows(values, what: str, count: Optional[int] = None) -> np.ndarray:
    """(N, 3) finite float64 rows; ValueError naming ``what[i]`` for the first bad row."""
    array = _float_array(values, what)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{what}: expected an array of shape (N, 3), got shape {array.shape}")
    if count is not None and array.shape[0] != count:
        raise ValueError(f"{what}: expected {count} rows (one per point), got {array.shape[0]}")
    finite = np.isfinite(array).all(axis=1)
    if not finite.all():
        row = int(np.argmin(finite))
        raise ValueError(f"{what}[{row}]: {tuple(array[row].tolist())} is not finite")
    return array


def point_cloud_source(points, normals=None, viewpoints=None, view_of_point=None,
                       options: ReconstructionLike = None) -> "pb.PointCloudSource":
    """A PointCloudSource: ``points`` (N, 3) in the object frame (m); ``normals`` None or (N, 3)
    outward, any nonzero length; ``viewpoints`` None, one camera position (3,) or (V, 3);
    ``view_of_point`` None or (N,) indices into viewpoints."""
    xyz = _xyz_rows(points, "points")
    if xyz.shape[0] == 0:
        raise ValueError("points: the cloud is empty")
    source = pb.PointCloudSource(points=xyz.ravel().tolist(),
                                 options=reconstruction_options(options))
    if normals is not None:
        n = _xyz_rows(normals, "normals", xyz.shape[0])
        zero = ~(np.linalg.norm(n, axis=1) > 0.0)
        if zero.any():
            raise ValueError(f"normals[{int(np.argmax(zero))}]: zero length (give a direction)")
        source.normals.extend(n.ravel().tolist())
    views = np.zeros((0, 3))
    if viewpoints is not None:
        views = _float_array(viewpoints, "viewpoints")
        views = _xyz_rows(views[np.newaxis, :] if views.ndim == 1 else views, "viewpoints")
        if views.shape[0] > MAX_VIEWPOINTS:
            raise ValueError(f"viewpoints: at most {MAX_VIEWPOINTS}, got {views.shape[0]}")
        source.viewpoints.extend(pb.Vector3(x=v[0], y=v[1], z=v[2]) for v in views.tolist())
    if view_of_point is not None:
        indices = np.asarray(view_of_point)
        if indices.shape != (xyz.shape[0],) or not np.issubdtype(indices.dtype, np.integer):
            raise ValueError(f"view_of_point: expected {xyz.shape[0]} integers (one per point), "
                             f"got shape {indices.shape} of {indices.dtype}")
        bad = (indices < 0) | (indices >= views.shape[0])
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"view_of_point[{i}]: {int(indices[i])} is not an index into the "
                             f"{views.shape[0]} viewpoints")
        source.view_of_point.extend(indices.tolist())
    return source


def pose_from_matrix(X, what: str) -> "pb.Pose":
    """A pb.Pose from a 4 × 4 homogeneous matrix (rotation orthonormal within 1e-6, last row
    0 0 0 1), a pb.Pose, or (position, quaternion (w, x, y, z))."""
    if isinstance(X, pb.Pose):
        return X
    if isinstance(X, tuple) and len(X) == 2:
        (x, y, z), (w, qx, qy, qz) = X
        return pb.Pose(position=pb.Vector3(x=float(x), y=float(y), z=float(z)),
                       orientation=pb.Quaternion(w=float(w), x=float(qx), y=float(qy), z=float(qz)))
    M = _float_array(X, what)
    if M.shape != (4, 4):
        raise ValueError(f"{what}: expected a 4 × 4 homogeneous matrix, got shape {M.shape}")
    if not np.isfinite(M).all():
        raise ValueError(f"{what}: not finite")
    if not np.allclose(M[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"{what}: the last row must be 0 0 0 1, got {M[3].tolist()}")
    R = M[:3, :3]
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-6) and np.linalg.det(R) > 0.0):
        raise ValueError(f"{what}: the upper-left 3 × 3 block is not a rotation")
    w, qx, qy, qz = quaternion_from_matrix(R)
    return pb.Pose(position=pb.Vector3(x=M[0, 3], y=M[1, 3], z=M[2, 3]),
                   orientation=pb.Quaternion(w=w, x=qx, y=qy, z=qz))


def depth_view(depth, K, X_WC, mask=None, what: str = "views[0]") -> "pb.DepthView":
    """A DepthView: ``depth`` (H, W) in m (0, NaN and +inf: no return), ``K`` the 3 × 3 pinhole
    intrinsics [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (px), ``X_WC`` the camera pose (OpenCV
    axes: x right, y down, z forward), ``mask`` None or (H, W), nonzero = use the pixel."""
    z = np.asarray(depth)
    if z.ndim != 2 or 0 in z.shape:
        raise ValueError(f"{what}.depth: expected an image of shape (H, W), got shape {z.shape}")
    z = z.astype(np.float32)
    height, width = z.shape
    bad = (z < 0.0) | (z > MAX_DEPTH) & np.isfinite(z)
    bad |= np.isneginf(z)
    if bad.any():
        row, column = (int(v) for v in np.argwhere(bad)[0])
        value = float(z[row, column])
        reason = "is negative" if value < 0.0 else f"is beyond {MAX_DEPTH:g} m"
        raise ValueError(f"{what}.depth[{row * width + column}] (row {row}, column {column}): "
                         f"{value!r} m {reason}")
    intrinsics = _float_array(K, f"{what}.K")
    if intrinsics.shape != (3, 3) or not np.isfinite(intrinsics).all():
        raise ValueError(f"{what}.K: expected finite 3 × 3 intrinsics, got shape {intrinsics.shape}")
    if intrinsics[0, 1] != 0.0 or intrinsics[1, 0] != 0.0 or not np.array_equal(
            intrinsics[2], [0.0, 0.0, 1.0]):
        raise ValueError(f"{what}.K: expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew), "
                         f"got {intrinsics.tolist()}")
    fx, fy = float(intrinsics[0, 0]), float(intrinsics[1, 1])
    if not (fx > 0.0 and fy > 0.0):
        raise ValueError(f"{what}.K: the focal lengths fx {fx} and fy {fy} must be > 0")
    view = pb.DepthView(width=width, height=height, depth=z.ravel().tolist(), fx=fx, fy=fy,
                        cx=float(intrinsics[0, 2]), cy=float(intrinsics[1, 2]),
                        camera_pose=pose_from_matrix(X_WC, f"{what}.X_WC"))
    if mask is not None:
        m = np.asarray(mask)
        if m.shape != z.shape:
            raise ValueError(f"{what}.mask: expected shape {z.shape} like the depth image, got "
                             f"{m.shape}")
        view.mask = (m != 0).astype(np.uint8).tobytes()
    return view


def depth_source(depth, K, X_WC, mask=None, crop: Optional[Tuple] = None,
                 options: ReconstructionLike = None) -> "pb.DepthSource":
    """A DepthSource of one view (depth (H, W), K (3, 3), X_WC) or several (a (V, H, W) array
    or a list of images, with as many K, X_WC and masks)."""
    z = depth if isinstance(depth, (list, tuple)) else np.asarray(depth)
    several = isinstance(z, (list, tuple)) or z.ndim == 3
    if several:
        images = list(z)
        count = len(images)
        if not 1 <= count <= MAX_VIEWS:
            raise ValueError(f"views: expected 1 to {MAX_VIEWS} depth images, got {count}")

        def per_view(values, name):
            if values is None:
                return [None] * count
            if isinstance(values, pb.Pose):
                values = [values]
            array = values if isinstance(values, (list, tuple)) else list(np.asarray(values))
            if len(array) != count:
                raise ValueError(f"{name}: expected {count} (one per depth image), got {len(array)}")
            return list(array)

        views = [depth_view(image, k, x, m, f"views[{i}]") for i, (image, k, x, m) in enumerate(
            zip(images, per_view(K, "K"), per_view(X_WC, "X_WC"), per_view(mask, "mask")))]
    else:
        views = [depth_view(z, K, X_WC, mask)]
    source = pb.DepthSource(views=views, options=reconstruction_options(options))
    if crop is not None:
        lower, upper = (_float_array(corner, "crop") for corner in crop)
        if lower.shape != (3,) or upper.shape != (3,) or not (
                np.isfinite(lower).all() and np.isfinite(upper).all() and (lower < upper).all()):
            raise ValueError("crop: expected (min (3,), max (3,)), finite, min < max on each axis")
        source.crop_min.CopyFrom(pb.Vector3(x=lower[0], y=lower[1], z=lower[2]))
        source.crop_max.CopyFrom(pb.Vector3(x=upper[0], y=upper[1], z=upper[2]))
    return source
