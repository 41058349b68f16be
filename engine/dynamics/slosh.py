"""Spring-mass slosh of liquid propellant (reference 001 §2, equations 1-4).

Each tank's slosh mass m_s sits at station x_s and moves laterally by lambda = (lambda_y,
lambda_z) in body axes. With a_K the sensed (non-gravitational) acceleration of the tank point
K, the slosh equation is

    lambda'' + 2 zeta w_s lambda' + w_s^2 lambda = -a_drive

- vertical model: slosh stays in the plane normal to the body axis, a_drive is the lateral part
  of a_K and w_s^2 = w_1g^2 a_axial / g0;
- inclined model: the free surface is set by the smoothed acceleration a_s (a first-order
  average over ``surface_time_constant_s``, 300 ms in reference 001 §2.1), only the transient
  part a_K - a_s drives the slosh (eq. 4), and w_s^2 = w_1g^2 |a_s| / g0.

Either way w_s -> 0 as the sensed acceleration vanishes in free flight, where the slosh is an
undamped, unrestrained mass driven by the transients: its amplitude grows (§2.2). The spring and
damper force m_s (w_s^2 lambda + 2 zeta w_s lambda') acts on the tank at K. The translational
state stays the composite CG, which internal slosh forces do not move.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.spec.sixdof import SloshTank
from engine.tables import lookup
from engine.vehicle.propulsion import G0


@dataclass
class SloshOut:
    lambda_dd: ca.SX
    surface_dot: ca.SX
    force_B: ca.SX
    moment_B: ca.SX
    frequency_hz: ca.SX
    mass: ca.SX


_DATA = ("frequency_1g_hz", "mass_fraction", "station_m", "damping")


def tank_data(tank: SloshTank, fill) -> dict:
    """The tank's tables vs fill level at ``fill``, by one lookup."""
    return dict(zip(_DATA, lookup("slosh_tank", tank.fill,
                                  [getattr(tank, n) for n in _DATA], fill, "ramps"), strict=True))


def slosh_frequency(tank: SloshTank, fill, accel, data: dict | None = None):
    """Slosh frequency (Hz) at a fill fraction and a sensed acceleration (m/s^2) normal to the
    free surface: the 1 g value scaled by sqrt(accel / g0), 0 for accel <= 0."""
    data = data if data is not None else tank_data(tank, fill)
    return data["frequency_1g_hz"] * ca.sqrt(ca.fmax(accel, 0) / G0)


def slosh_block(tank: SloshTank, fill, prop_mass, x_cg, state, surface, a_cg_B, omega,
                omega_dot) -> SloshOut:
    """Slosh accelerations, surface-filter rate, and the force and moment on the vehicle.

    ``state`` = (lambda_y, lambda_z, lambda_y', lambda_z'); ``a_cg_B`` the sensed
    acceleration at the CG; ``omega_dot`` the body angular acceleration of the rigid body.
    """
    data = tank_data(tank, fill)
    m_s = data["mass_fraction"] * prop_mass
    r_k = ca.vertcat(x_cg - data["station_m"], 0, 0)
    a_k = a_cg_B + ca.cross(omega_dot, r_k) + ca.cross(omega, ca.cross(omega, r_k))
    zeta = data["damping"]
    lam, lam_dot = state[0:2], state[2:4]
    if tank.model == "vertical":
        normal = a_k[0]
        drive = a_k[1:3]
        surface_dot = ca.DM.zeros(3)
    else:
        normal = ca.norm_2(surface)
        drive = a_k[1:3] - surface[1:3]
        surface_dot = (a_k - surface) / tank.surface_time_constant_s
    f_hz = slosh_frequency(tank, fill, normal, data)
    w = 2 * math.pi * f_hz
    lam_dd = -drive - 2 * zeta * w * lam_dot - w**2 * lam
    spring = m_s * (w**2 * lam + 2 * zeta * w * lam_dot)
    force = ca.vertcat(0, spring[0], spring[1])
    return SloshOut(lam_dd, surface_dot, force, ca.cross(r_k, force), f_hz, m_s)
