"""Rotation vectors, the parameterization of a floating base in q.

A floating-base robot's q starts with p_WB (base_x, base_y, base_z, m) and the rotation vector
ω = θ·axis of R_WB (base_rx, base_ry, base_rz, rad), R_WB = exp([ω]×). A learning pipeline that
samples hand poses as rotation matrices converts them with these two functions.
"""

import numpy as np


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def matrix_from_rotation_vector(omega) -> np.ndarray:
    """R = exp([ω]×) (Rodrigues), for a rotation vector ω (3,) in rad."""
    omega = np.asarray(omega, dtype=np.float64).reshape(3)
    theta = float(np.linalg.norm(omega))
    K = _skew(omega)
    if theta < 1e-8:  # second-order series: exact to double precision here
        return np.eye(3) + K + 0.5 * K @ K
    return (np.eye(3) + (np.sin(theta) / theta) * K
            + ((1.0 - np.cos(theta)) / theta ** 2) * K @ K)


def rotation_vector_from_matrix(R) -> np.ndarray:
    """ω with exp([ω]×) = R and |ω| in [0, π], for a rotation matrix R (3, 3)."""
    R = np.asarray(R, dtype=np.float64).reshape(3, 3)
    axial = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])  # 2 sinθ axis
    sin_theta = 0.5 * float(np.linalg.norm(axial))
    cos_theta = 0.5 * (float(np.trace(R)) - 1.0)
    theta = float(np.arctan2(sin_theta, cos_theta))  # well conditioned, unlike arccos near 0, π
    if theta < 1e-6:
        return 0.5 * axial  # sinθ ≈ θ
    if cos_theta > 0.0:
        return theta / (2.0 * sin_theta) * axial
    # Beyond π/2 the axial part shrinks to 0 at π: take the axis from the symmetric part,
    # (R + Rᵀ)/2 = cosθ I + (1 − cosθ) axis axisᵀ, using its largest column, with the sign that
    # agrees with the axial part.
    outer = (0.5 * (R + R.T) - cos_theta * np.eye(3)) / (1.0 - cos_theta)
    column = int(np.argmax(np.diag(outer)))
    axis = outer[:, column] / np.sqrt(outer[column, column])
    if axial @ axis < 0.0:
        axis = -axis
    return theta * axis


def rotation_vectors(rotations) -> np.ndarray:
    """Rotation vectors ω (3,) or (B, 3) of a scipy.spatial.transform.Rotation (one or a batch,
    through its as_rotvec) or of rotation matrices (3, 3) / (B, 3, 3): what a sampler that
    works with scipy or matrices writes into q[3:6] of a floating base."""
    if hasattr(rotations, "as_rotvec"):  # scipy.spatial.transform.Rotation, without importing scipy
        return np.asarray(rotations.as_rotvec(), dtype=np.float64)
    matrices = np.asarray(rotations, dtype=np.float64)
    if matrices.shape == (3, 3):
        return rotation_vector_from_matrix(matrices)
    if matrices.ndim != 3 or matrices.shape[1:] != (3, 3):
        raise ValueError(f"rotations: expected a scipy Rotation or matrices of shape (3, 3) or "
                         f"(B, 3, 3), got shape {matrices.shape}")
    return np.stack([rotation_vector_from_matrix(R) for R in matrices])


def quaternion_from_matrix(R) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix R (3, 3) (Shepperd's
    method: the largest of the four squared components is taken from the diagonal)."""
    R = np.asarray(R, dtype=np.float64).reshape(3, 3)
    trace = float(np.trace(R))
    squares = np.array([1.0 + trace, 1.0 + 2.0 * R[0, 0] - trace, 1.0 + 2.0 * R[1, 1] - trace,
                        1.0 + 2.0 * R[2, 2] - trace])  # 4 w², 4 x², 4 y², 4 z²
    largest = int(np.argmax(squares))
    s = 2.0 * np.sqrt(max(squares[largest], 0.0))  # 4 × that component
    if largest == 0:
        q = np.array([0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s,
                      (R[1, 0] - R[0, 1]) / s])
    elif largest == 1:
        q = np.array([(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s,
                      (R[0, 2] + R[2, 0]) / s])
    elif largest == 2:
        q = np.array([(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s,
                      (R[1, 2] + R[2, 1]) / s])
    else:
        q = np.array([(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s,
                      0.25 * s])
    q /= np.linalg.norm(q)
    return -q if q[0] < 0.0 else q
