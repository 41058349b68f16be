"""Small rotation helpers for the navigation (numpy, one attitude at a time or vectorised).

Quaternion convention (used throughout ``engine.gnc.navigation``): ``q = [w, x, y, z]``,
scalar first, Hamilton product. ``q_BI`` is *body from inertial*: a vector resolves as
``v_B = C(q_BI) v_I`` with ``C(q)`` the matrix of ``v -> q v q*``, and ``q_IB = conj(q_BI)``
gives ``v_I = C(q_IB) v_B`` (Kuipers, "Quaternions and Rotation Sequences", 1999, ch. 5).

Small-angle attitude error (Groves, "Principles of GNSS, Inertial, and Multisensor Integrated
Navigation Systems", 2nd ed., 2013, sec. 5.6.2 / 14.2): the navigated body-to-inertial matrix
is ``C_IB_nav = (I + [dpsi_I x]) C_IB_true``, i.e. the navigated body frame is the true one
turned by the small rotation vector ``dpsi_I`` resolved in I.
"""

from __future__ import annotations

import numpy as np


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix [v x] of a 3-vector."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def quat_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p q of quaternions [..., 4] (scalar first); broadcasts."""
    pw, px, py, pz = np.moveaxis(np.asarray(p, float), -1, 0)
    qw, qx, qy, qz = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_conj(q: np.ndarray) -> np.ndarray:
    """Conjugate (inverse of a unit quaternion), [..., 4]."""
    q = np.asarray(q, float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_from_rotvec(phi: np.ndarray) -> np.ndarray:
    """Unit quaternion of the rotation vector phi [rad] (..., 3); exact, series near zero."""
    phi = np.asarray(phi, float)
    angle = np.linalg.norm(phi, axis=-1)
    half = 0.5 * angle
    small = angle < 1e-4
    safe = np.where(small, 1.0, angle)
    # sin(a/2)/a: series 1/2 - a^2/48 + a^4/3840 below 1e-4 rad (error < 1e-21)
    k = np.where(small, 0.5 - angle**2 / 48.0, np.sin(half) / safe)
    return np.concatenate([np.cos(half)[..., None], k[..., None] * phi], axis=-1)


def quat_to_dcm(q: np.ndarray) -> np.ndarray:
    """Matrix C(q) of v -> q v q* for quaternions [..., 4] -> [..., 3, 3]."""
    w, x, y, z = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def dcm_to_quat(c: np.ndarray) -> np.ndarray:
    """Unit quaternion (w >= 0) of a rotation matrix [..., 3, 3] (Shepperd's method)."""
    c = np.asarray(c, float)
    tr = np.trace(c, axis1=-2, axis2=-1)
    cand = np.stack(
        [
            np.stack([1 + tr, c[..., 2, 1] - c[..., 1, 2], c[..., 0, 2] - c[..., 2, 0],
                      c[..., 1, 0] - c[..., 0, 1]], -1),
            np.stack([c[..., 2, 1] - c[..., 1, 2], 1 + 2 * c[..., 0, 0] - tr,
                      c[..., 0, 1] + c[..., 1, 0], c[..., 0, 2] + c[..., 2, 0]], -1),
            np.stack([c[..., 0, 2] - c[..., 2, 0], c[..., 0, 1] + c[..., 1, 0],
                      1 + 2 * c[..., 1, 1] - tr, c[..., 1, 2] + c[..., 2, 1]], -1),
            np.stack([c[..., 1, 0] - c[..., 0, 1], c[..., 0, 2] + c[..., 2, 0],
                      c[..., 1, 2] + c[..., 2, 1], 1 + 2 * c[..., 2, 2] - tr], -1),
        ],
        axis=-2,
    )
    pick = np.argmax(np.stack([tr, c[..., 0, 0], c[..., 1, 1], c[..., 2, 2]], -1), axis=-1)
    q = np.take_along_axis(cand, pick[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def rotvec_from_quat(q: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] (..., 3) of unit quaternions [..., 4] (shortest rotation)."""
    q = np.asarray(q, float)
    q = np.where(q[..., :1] < 0, -q, q)
    s = np.linalg.norm(q[..., 1:], axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    k = np.where(s < 1e-12, 2.0, angle / np.where(s < 1e-12, 1.0, s))
    return k[..., None] * q[..., 1:]


def attitude_error_I(q_BI_nav: np.ndarray, q_BI_true: np.ndarray) -> np.ndarray:
    """Attitude error dpsi_I [rad] (..., 3): C_IB_nav = exp([dpsi_I x]) C_IB_true.

    With q_IB = conj(q_BI): exp([dpsi x]) = C_IB_nav C_BI_true, i.e. the quaternion
    q_IB_nav q_BI_true.
    """
    return rotvec_from_quat(quat_mul(quat_conj(q_BI_nav), q_BI_true))
