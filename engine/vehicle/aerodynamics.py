"""Aerodynamic coefficients as CasADi interpolants of Mach and total angle of attack.

Axial force along -body axis: F_A = q S C_A. Normal force perpendicular to the body axis, in the
plane of body axis and air-relative velocity, on the side away from the velocity:
F_N = q S C_N. Tables are held constant beyond their ends.

Smoothness at alpha = 0. A gravity turn flies at alpha = 0 exactly, where alpha itself (an
arccos of the axis-velocity angle) has unbounded curvature. The coefficients are therefore
written in sin^2(alpha) near 0: C_N / sin(alpha) through alpha / sin(alpha) (even, smooth), and
in the first table interval C_N linear in alpha (as tabulated) and C_A quadratic in alpha
(C_A is even in alpha), which is the table's linear interpolation except that C_A's first
interval is interpolated in alpha^2 instead of alpha.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.spec.vehicle import Aerodynamics
from engine.tables import lookup


def _clamp(v, lo: float, hi: float):
    return ca.fmin(ca.fmax(v, lo), hi)


def _ident(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)


def alpha_over_sin(s2, cos_a, alpha):
    """alpha / sin(alpha) from s2 = sin^2(alpha): its series below 30 deg, exact above."""
    series = 1 + s2 / 6 + 3 * s2**2 / 40 + 5 * s2**3 / 112 + 35 * s2**4 / 1152
    exact = alpha / ca.sqrt(ca.fmax(s2, 1e-12))
    return ca.if_else(ca.logic_and(s2 < 0.25, cos_a > 0), series, exact)


def coefficients(model: Aerodynamics, mach, s2, cos_a, alpha, form: str = "auto"):
    """(C_A, C_N / sin(alpha)) at Mach ``mach``; s2 = sin^2(alpha), cos_a = cos(alpha),
    alpha the total angle of attack (rad); ``form`` of the slope tables' lookup."""
    tag = _ident(model.name)
    g = alpha_over_sin(s2, cos_a, alpha)
    if model.slope is not None:
        s = model.slope
        ca_m, cna_m = lookup(f"aero_{tag}", s.mach, [s.ca, s.cn_alpha_per_rad], mach, form)
        return ca_m, cna_m * g
    t = model.tables
    mg = np.asarray(t.mach, dtype=float)
    ag = np.radians(np.asarray(t.alpha_deg, dtype=float))
    m = _clamp(mach, mg[0], mg[-1])
    a = _clamp(alpha, ag[0], ag[-1])
    ca_t = ca.interpolant(f"ca_{tag}", "linear", [mg, ag], np.asarray(t.ca, dtype=float).ravel(order="F"))
    cn_t = ca.interpolant(f"cn_{tag}", "linear", [mg, ag], np.asarray(t.cn, dtype=float).ravel(order="F"))
    a1 = float(ag[1])
    cn1 = cn_t(ca.vertcat(m, a1))
    ca0, ca1 = ca_t(ca.vertcat(m, 0.0)), ca_t(ca.vertcat(m, a1))
    alpha2 = s2 * g**2
    first = alpha2 < a1**2
    ratio = ca.if_else(first, cn1 / a1 * g, cn_t(ca.vertcat(m, a)) / ca.sqrt(ca.fmax(s2, 1e-12)))
    c_axial = ca.if_else(first, ca0 + (ca1 - ca0) * alpha2 / a1**2, ca_t(ca.vertcat(m, a)))
    return c_axial, ratio
