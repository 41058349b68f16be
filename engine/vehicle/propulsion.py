"""Propulsion: liquid engines (constant vacuum thrust, throttled) and solid motor thrust tables.

Delivered thrust of an element: F = F_vac - p_a * A_e (back-pressure loss), floored at 0.
Mass flow: mdot = F_vac / (Isp_vac * g0), since Isp_vac relates vacuum thrust to mass flow.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.spec.vehicle import Element
from engine.tables import lookup

G0 = 9.80665  # standard gravity, m/s^2 (CGPM 1901)


def nominal_element_params(el: Element) -> tuple[float, float, float]:
    """(thrust multiplier, vacuum Isp in s, total exit area in m^2) of an element.

    Liquid: multiplier is the total vacuum thrust (N) of all engines of all units, and the Isp
    is the thrust-weighted effective value. Solid: multiplier is the unit count.
    """
    if el.solid_motor is not None:
        m = el.solid_motor
        return float(el.count), m.isp_vac_s, m.exit_area_m2 * el.count
    if not el.engines:
        return 0.0, 1.0, 0.0
    thrust = sum(e.thrust_vac_N * e.count for e in el.engines) * el.count
    mdot = sum(e.thrust_vac_N * e.count / (e.isp_vac_s * G0) for e in el.engines) * el.count
    area = sum(e.exit_area_m2 * e.count for e in el.engines) * el.count
    return thrust, thrust / (mdot * G0), area


def thrust_shape(el: Element, tau: ca.SX | ca.MX) -> ca.SX | ca.MX:
    """Vacuum thrust per unit multiplier at time ``tau`` since ignition.

    Liquid engines: 1 (the multiplier is the thrust). Solid motor: the unit's table, zero
    before ignition and after the last point.
    """
    if el.solid_motor is None:
        return 1.0
    t = np.asarray(el.solid_motor.time_s, dtype=float)
    f = np.asarray(el.solid_motor.thrust_vac_N, dtype=float)
    thrust = lookup(f"thrust_{_ident(el.name)}", t, [f], tau)[0]
    return ca.if_else(ca.logic_and(tau >= 0, tau <= t[-1]), thrust, 0.0)


def burn_time(el: Element) -> float | None:
    """Burn duration of a solid motor table (s); None for liquids."""
    return None if el.solid_motor is None else float(el.solid_motor.time_s[-1])


def _ident(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)
