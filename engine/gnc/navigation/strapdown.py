"""Strapdown inertial navigation in the inertial frame I from angle and velocity increments.

Frame I: Earth-centred, axes fixed at lift-off, the Earth turning about +z; in I the
navigation equations are r' = v, v' = C_IB f_B + g(r) (g: gravitation only, no centrifugal
term). One update per IMU period m of length dt, with alpha_m = dtheta_B and nu_m = dv_B the
(compensated) increments of the period and alpha_{m-1}, nu_{m-1} those of the previous one
(Savage, "Strapdown Inertial Navigation Integration Algorithm Design", JGCD 21(1), 1998,
Part 1 (attitude: rotation-vector update, two-sample coning correction with the previous
period), and JGCD 21(2), 1998, Part 2 (velocity: rotation and sculling compensation); also
Titterton & Weston, "Strapdown Inertial Navigation Technology", 2nd ed., 2004, ch. 11):

    attitude:  phi_m = alpha_m + (1/12) alpha_{m-1} x alpha_m           (coning correction)
               q_IB(m) = q_IB(m-1) q(phi_m)
    velocity:  dv_I = C_IB(m-1) [nu_m + 1/2 alpha_m x nu_m                (rotation)
                                 + 1/12 (alpha_{m-1} x nu_m + nu_{m-1} x alpha_m)]  (sculling)
               v(m) = v(m-1) + dv_I + g(r(m-1) + v(m-1) dt / 2) dt      (gravity at mid-period)
    position:  r(m) = r(m-1) + (v(m-1) + v(m)) dt / 2                 (trapezoidal)

Internal state (all numpy 3- or 4-vectors): r_I [m], v_I [m/s] of the IMU point, q_IB
(scalar-first unit quaternion, inertial from body), and the previous increments.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from engine.environment.gravity import gravity_accel
from engine.simulation.fastcall import FastCall

from .rotations import quat_conj


@dataclass(frozen=True)
class NavState:
    """A navigation solution: r_I [m], v_I [m/s] (frame I), q_BI (body from inertial, [w,x,y,z])."""

    r_I: np.ndarray
    v_I: np.ndarray
    q_BI: np.ndarray


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (cheaper than np.cross on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def dcm_of(q: np.ndarray) -> np.ndarray:
    """C(q) (v -> q v q*) of one unit quaternion [w, x, y, z]."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _qmul_rotvec(q: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """q * q(phi), normalised, for one quaternion and a rotation vector phi [rad]."""
    a = math.sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2])
    c = math.cos(0.5 * a)
    k = 0.5 - a * a / 48.0 if a < 1e-4 else math.sin(0.5 * a) / a
    bx, by, bz = k * phi[0], k * phi[1], k * phi[2]
    w, x, y, z = q
    out = np.array([
        w * c - x * bx - y * by - z * bz,
        w * bx + x * c + y * bz - z * by,
        w * by - x * bz + y * c + z * bx,
        w * bz + x * by - y * bx + z * c,
    ])
    return out / math.sqrt(out @ out)


def gravity_function(planet, model: str) -> Callable[[np.ndarray], np.ndarray]:
    """g_I(r_I) [m/s^2] of ``engine.environment.gravity`` for a Planet spec, as a fast call.

    The CasADi expression of ``gravity_accel`` is wrapped with its constants in a
    ``FastCall``, without the per-call conversions of ``gravity_accel_np`` (it runs once per
    IMU period).
    """
    r = ca.SX.sym("r", 3)
    expr = gravity_accel(r, planet.mu_m3_s2, planet.equatorial_radius_m, planet.j2, planet.j3,
                         planet.j4, model)
    fc = FastCall(ca.Function("nav_gravity", [r], [expr]))
    arg, res = fc.args[0], fc.res[0]

    def g_I(r_I: np.ndarray) -> np.ndarray:
        arg[:] = r_I
        fc()
        return res.copy()

    return g_I


class Strapdown:
    """Strapdown INS in frame I. ``update`` advances one IMU period; ``correct`` applies
    estimated errors (EKF feedback)."""

    def __init__(self, r_I, v_I, q_BI, gravity: Callable[[np.ndarray], np.ndarray]):
        self.r_I = np.array(r_I, float)
        self.v_I = np.array(v_I, float)
        self.q_IB = quat_conj(np.asarray(q_BI, float))
        self.gravity = gravity
        self.prev_dtheta = np.zeros(3)
        self.prev_dv = np.zeros(3)
        self.last_dv_I = np.zeros(3)  # specific-force increment of the last period, frame I
        self.last_C_IB = dcm_of(self.q_IB)  # attitude at the start of the last period

    @property
    def q_BI(self) -> np.ndarray:
        return quat_conj(self.q_IB)

    @property
    def C_IB(self) -> np.ndarray:
        return dcm_of(self.q_IB)

    def state(self) -> NavState:
        return NavState(self.r_I.copy(), self.v_I.copy(), self.q_BI)

    def update(self, dtheta_B: np.ndarray, dv_B: np.ndarray, dt: float) -> None:
        """Advance by one period dt [s] with increments dtheta_B [rad] and dv_B [m/s]."""
        a0, n0 = self.prev_dtheta, self.prev_dv
        c_ib = dcm_of(self.q_IB)
        rot = 0.5 * cross3(dtheta_B, dv_B)
        scul = (cross3(a0, dv_B) + cross3(n0, dtheta_B)) / 12.0
        dv_I = c_ib @ (dv_B + rot + scul)
        g = self.gravity(self.r_I + (0.5 * dt) * self.v_I)
        v_new = self.v_I + dv_I + g * dt
        self.r_I = self.r_I + (0.5 * dt) * (self.v_I + v_new)
        self.v_I = v_new
        self.q_IB = _qmul_rotvec(self.q_IB, dtheta_B + cross3(a0, dtheta_B) / 12.0)
        self.prev_dtheta = dtheta_B
        self.prev_dv = dv_B
        self.last_dv_I = dv_I
        self.last_C_IB = c_ib

    def correct(self, dr_I: np.ndarray, dv_I: np.ndarray, dpsi_I: np.ndarray) -> None:
        """Remove estimated errors (navigated minus true): r -= dr, v -= dv, and turn the body
        frame back by dpsi (C_IB <- exp(-[dpsi x]) C_IB)."""
        self.r_I = self.r_I - dr_I
        self.v_I = self.v_I - dv_I
        q_fix = _qmul_rotvec(np.array([1.0, 0.0, 0.0, 0.0]), -np.asarray(dpsi_I, float))
        w, x, y, z = q_fix
        qw, qx, qy, qz = self.q_IB
        out = np.array([
            w * qw - x * qx - y * qy - z * qz,
            w * qx + x * qw + y * qz - z * qy,
            w * qy - x * qz + y * qw + z * qx,
            w * qz + x * qy - y * qx + z * qw,
        ])
        self.q_IB = out / math.sqrt(out @ out)
