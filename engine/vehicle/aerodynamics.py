"""Aerodynamic coefficients as CasADi interpolants of Mach and total angle of attack.

Axial force along -body axis: F_A = q S C_A. Normal force perpendicular to the body axis, in the
plane of body axis and air-relative velocity, on the side away from the velocity:
F_N = q S C_N. Tables are held constant beyond their ends.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.spec.vehicle import Aerodynamics


def _clamp(v, lo: float, hi: float):
    return ca.fmin(ca.fmax(v, lo), hi)


def _ident(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)


def coefficients(model: Aerodynamics, mach, alpha):
    """(C_A, C_N / sin(alpha)) at Mach ``mach`` and total angle of attack ``alpha`` (rad).

    Returning C_N / sin(alpha) keeps the normal force smooth through alpha = 0, where the
    normal-force direction is undefined but its magnitude vanishes.
    """
    tag = _ident(model.name)
    if model.slope is not None:
        s = model.slope
        mg = np.asarray(s.mach, dtype=float)
        m = _clamp(mach, mg[0], mg[-1])
        ca_t = ca.interpolant(f"ca_{tag}", "linear", [mg], np.asarray(s.ca, dtype=float))
        cna = ca.interpolant(f"cna_{tag}", "linear", [mg], np.asarray(s.cn_alpha_per_rad, dtype=float))
        ratio = cna(m) * _alpha_over_sin(alpha)
        return ca_t(m), ratio
    t = model.tables
    mg = np.asarray(t.mach, dtype=float)
    ag = np.radians(np.asarray(t.alpha_deg, dtype=float))
    m = _clamp(mach, mg[0], mg[-1])
    a = _clamp(alpha, ag[0], ag[-1])
    ca_vals = np.asarray(t.ca, dtype=float).ravel(order="F")
    cn_vals = np.asarray(t.cn, dtype=float).ravel(order="F")
    ca_t = ca.interpolant(f"ca_{tag}", "linear", [mg, ag], ca_vals)
    cn_t = ca.interpolant(f"cn_{tag}", "linear", [mg, ag], cn_vals)
    cn = cn_t(ca.vertcat(m, a))
    # slope at alpha -> 0 from the first alpha interval, for the 0/0 limit
    cn1 = cn_t(ca.vertcat(m, ag[1]))
    slope0 = (cn1 - cn_t(ca.vertcat(m, ag[0]))) / ag[1]
    small = alpha < 1e-6
    ratio = ca.if_else(small, slope0, cn / ca.sin(ca.fmax(alpha, 1e-6)))
    return ca_t(ca.vertcat(m, a)), ratio


def _alpha_over_sin(alpha):
    """alpha / sin(alpha), with its series near 0."""
    return ca.if_else(alpha < 1e-4, 1 + alpha**2 / 6, alpha / ca.sin(ca.fmax(alpha, 1e-4)))
