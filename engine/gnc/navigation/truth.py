"""An ascent-like reference motion with exact IMU increments, for testing the navigation.

The attitude is closed-form, so the body rates are exact:

    C_IB(t) = C_0 R3(psi(t)) R2(theta(t)) R1(phi(t))      (R_i: rotation about axis i)
    omega_B = R1^T R2^T e3 psi' + R1^T e2 theta' + e1 phi'

with C_0 = [up, east, north] at the launch site (body x up at t = 0), psi a slow pitch-over
(P sin(pi t / 2T)) towards east plus a wobble A sin(W t), theta = A (cos(W t) - 1) (in quadrature with the wobble:
coning about body x) and phi a constant roll rate. The specific force in B is a thrust-like
axial profile (two stages) plus lateral components oscillating at W (sculling content).

The increments of each IMU period are integrals of closed-form functions, taken with
Gauss-Legendre quadrature on each period (exact to rounding for these smooth integrands).
Position and velocity come from integrating r' = v, v' = C_IB f_B + g(r) with scipy's DOP853
at rtol 1e-11, read at the period boundaries from its dense output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from engine.environment.frames import geodetic_to_ecef_np
from engine.spec.environment import Planet

from .records import TruthRecord
from .rotations import dcm_to_quat
from .strapdown import gravity_function

G0 = 9.80665


@dataclass(frozen=True)
class AscentProfile:
    """Parameters of the reference motion (SI; angles in rad)."""

    duration_s: float = 600.0
    rate_hz: float = 100.0
    latitude_rad: float = np.radians(28.5)
    pitch_over_rad: float = np.radians(85.0)
    wobble_rad: float = 0.02
    wobble_rad_s: float = 2 * np.pi * 0.4
    roll_rate_rad_s: float = np.radians(1.0)
    stage1_fraction: float = 1.0 / 3.0
    stage1_g: tuple[float, float] = (1.4, 3.5)
    stage2_g: tuple[float, float] = (0.8, 2.2)
    lateral_m_s2: float = 0.5


def _rot(axis: int, a: np.ndarray) -> np.ndarray:
    """Active rotations about a coordinate axis by angles a (...,) -> (..., 3, 3)."""
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    if axis == 0:
        m = [[o, z, z], [z, c, -s], [z, s, c]]
    elif axis == 1:
        m = [[c, z, s], [z, o, z], [-s, z, c]]
    else:
        m = [[c, -s, z], [s, c, z], [z, z, o]]
    return np.moveaxis(np.array(m), (0, 1), (-2, -1))


class AscentTruth:
    """Closed-form attitude, rates and specific force of an ``AscentProfile``."""

    def __init__(self, profile: AscentProfile, planet: Planet | None = None,
                 gravity_model: str = "j2"):
        self.p = profile
        self.planet = planet or Planet()
        self.gravity_model = gravity_model
        lat = profile.latitude_rad
        self.r0_I = geodetic_to_ecef_np(lat, 0.0, 0.0, self.planet.equatorial_radius_m,
                                        self.planet.flattening)[0]
        up = np.array([np.cos(lat), 0.0, np.sin(lat)])
        east = np.array([0.0, 1.0, 0.0])
        self.C0 = np.column_stack([up, east, np.cross(up, east)])
        n_periods = round(profile.duration_s * profile.rate_hz)
        self.t_s = np.arange(n_periods + 1) / profile.rate_hz
        self.t_stage_s = round(profile.stage1_fraction * n_periods) / profile.rate_hz

    def angles(self, t):
        """(psi, theta, phi) and their rates at times t [s]."""
        p, t = self.p, np.asarray(t, float)
        k = 0.5 * np.pi / p.duration_s
        w = p.wobble_rad_s
        psi = p.pitch_over_rad * np.sin(k * t) + p.wobble_rad * np.sin(w * t)
        dpsi = p.pitch_over_rad * k * np.cos(k * t) + p.wobble_rad * w * np.cos(w * t)
        theta = p.wobble_rad * (np.cos(w * t) - 1.0)
        dtheta = -p.wobble_rad * w * np.sin(w * t)
        phi = p.roll_rate_rad_s * t
        dphi = np.full_like(t, p.roll_rate_rad_s)
        return (psi, theta, phi), (dpsi, dtheta, dphi)

    def C_IB(self, t) -> np.ndarray:
        (psi, theta, phi), _ = self.angles(t)
        return self.C0 @ _rot(2, psi) @ _rot(1, theta) @ _rot(0, phi)

    def omega_B(self, t) -> np.ndarray:
        (_, theta, phi), (dpsi, dtheta, dphi) = self.angles(t)
        r1t = np.swapaxes(_rot(0, phi), -1, -2)
        r2t = np.swapaxes(_rot(1, theta), -1, -2)
        e = np.eye(3)
        return ((r1t @ r2t @ e[2]) * dpsi[..., None] + (r1t @ e[1]) * dtheta[..., None]
                + e[0] * dphi[..., None])

    def f_B(self, t) -> np.ndarray:
        """Specific force [m/s^2] in B: axial two-stage ramp plus lateral oscillation."""
        p, t = self.p, np.asarray(t, float)
        ts, te = self.t_stage_s, p.duration_s
        s1 = p.stage1_g[0] + (p.stage1_g[1] - p.stage1_g[0]) * t / ts
        s2 = p.stage2_g[0] + (p.stage2_g[1] - p.stage2_g[0]) * (t - ts) / (te - ts)
        ax = G0 * np.where(t < ts, s1, s2)
        ph = p.wobble_rad_s * t + 0.3
        return np.stack([ax, p.lateral_m_s2 * np.sin(ph), p.lateral_m_s2 * np.cos(ph)], -1)

    def increments(self, n_nodes: int = 6):
        """(dtheta_B, dv_B) (K, 3) of each period by Gauss-Legendre quadrature."""
        x, w = np.polynomial.legendre.leggauss(n_nodes)
        t0, dt = self.t_s[:-1], np.diff(self.t_s)
        nodes = t0[:, None] + 0.5 * dt[:, None] * (x + 1.0)
        # f_B is only piecewise smooth at the staging time, which is a period boundary, and
        # Gauss nodes are interior, so each period sees a single stage.
        weights = 0.5 * dt[:, None, None] * w[None, :, None]
        dth = np.sum(self.omega_B(nodes) * weights, axis=1)
        dv = np.sum(self.f_B(nodes) * weights, axis=1)
        return dth, dv

    def translation(self):
        """(r_I, v_I) at the period boundaries, from DOP853 at rtol 1e-11."""
        g = gravity_function(self.planet, self.gravity_model)

        def rhs(t, y):
            a = self.C_IB(t) @ self.f_B(t) + g(y[:3])
            return np.concatenate([y[3:], a])

        omega = self.planet.rotation_rate_rad_s
        y = np.concatenate([self.r0_I, np.cross([0.0, 0.0, omega], self.r0_I)])
        atol = np.array([1e-6] * 3 + [1e-9] * 3)
        out = []
        for lo, hi in ((0.0, self.t_stage_s), (self.t_stage_s, self.p.duration_s)):
            sel = (self.t_s >= lo) & (self.t_s <= hi) if lo == 0.0 else (self.t_s > lo)
            sol = solve_ivp(rhs, (lo, hi), y, method="DOP853", rtol=1e-11, atol=atol,
                            dense_output=True)
            if not sol.success:
                raise RuntimeError(f"truth integration failed: {sol.message}")
            out.append(sol.sol(self.t_s[sel]).T)
            y = sol.y[:, -1]
        ry = np.concatenate(out)
        return ry[:, :3], ry[:, 3:]

    def omegadot_B(self, t, h: float = 1e-4) -> np.ndarray:
        """Body angular acceleration [rad/s^2] by a central difference of the exact rates."""
        return (self.omega_B(np.asarray(t) + h) - self.omega_B(np.asarray(t) - h)) / (2 * h)

    def record(self, x_cg_m: float | None = None) -> TruthRecord:
        r, v = self.translation()
        dth, dv = self.increments()
        mid = 0.5 * (self.t_s[:-1] + self.t_s[1:])
        q_BI = dcm_to_quat(np.swapaxes(self.C_IB(self.t_s), -1, -2))
        x_cg = None if x_cg_m is None else np.full(len(self.t_s), float(x_cg_m))
        return TruthRecord(self.t_s, r, v, q_BI, dth, dv, self.omega_B(mid),
                           self.omegadot_B(mid), x_cg)


def ascent_truth(profile: AscentProfile | None = None, planet: Planet | None = None,
                 gravity_model: str = "j2", x_cg_m: float | None = None) -> TruthRecord:
    """The truth record of ``profile`` (default: a 600 s ascent at 100 Hz)."""
    return AscentTruth(profile or AscentProfile(), planet, gravity_model).record(x_cg_m)
