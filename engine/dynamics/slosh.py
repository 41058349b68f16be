"""Spring-mass slosh of liquid propellant (reference 001 §2, equations 1-4).

Each tank's slosh mass m_s hangs at the tank point K (station x_s) and moves by lambda =
(lambda_1, lambda_2) along the free surface, spanned by the unit vectors t_1, t_2 (body axes).
With a_j the inertial acceleration of the mass and g gravity, its equation along the surface
(eq. 1, written in three dimensions) is

    lambda_i'' + 2 zeta w_s lambda_i' + w_s^2 lambda_i = -t_i . (a_j - g)_rel

where a_j = a_K + omega' x lambda + omega x (omega x lambda) + 2 omega x lambda' + lambda''
is taken with the vehicle's own angular acceleration (``engine.dynamics.slosh_coupling``
solves the coupled system). The centripetal part omega x (omega x lambda) along the surface
is 001's lambda theta'^2 term (+|omega_perp|^2 lambda on the right).

- vertical model: the surface stays normal to the body axis (t_1 = y_B, t_2 = z_B) and
  w_s^2 = w_1g^2 a_axial / g0 with the sensed axial acceleration at K;
- inclined model: the surface is normal to the averaged sensed acceleration a_s at K (eq. 3:
  the smooth acceleration has no component along the surface), so t_i . a_K is the transient
  part of eq. 4 and drives the slosh; w_s^2 = w_1g^2 |a_s| / g0 (the component normal to the
  surface). t_1, t_2 are y_B, z_B turned by the smallest rotation that takes x_B to the
  surface normal; the surface is held fixed over the averaging time (001 §2.1), so the
  rotation rate of t_i is not carried in lambda'.

The averaging window: 001 §2.1 orients the surface by the acceleration averaged over the last
T = 300 ms (``surface_time_constant_s``), a moving average (1 - exp(-sT)) / (sT), which has no
finite state. Its [0/2] Pade approximant 1 / (1 + sT/2 + s^2 T^2 / 12) is the closest
finite-state form: it keeps the window's mean delay T/2 and spread T^2/12 (a first-order
filter of time constant T doubles the delay), and its poles are well damped (zeta = 0.87). It
costs three states per tank more than a first-order filter.

Either way w_s -> 0 as the sensed acceleration vanishes in free flight, where the slosh is an
undamped, unrestrained mass driven by the transients: its amplitude grows (§2.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.spec.sixdof import SloshTank
from engine.tables import lookup
from engine.vehicle.propulsion import G0


@dataclass
class TankState:
    """One tank at one evaluation (body axes, relative to the full vehicle's CG at rest)."""

    mass: ca.SX  #: slosh mass m_s (kg)
    d_k: ca.SX  #: position of the tank point K (3, m)
    basis: ca.SX  #: (3, 2): t_1, t_2 along the free surface
    lam: ca.SX  #: displacement (2, surface axes, m)
    lam_dot: ca.SX  #: its rate (2, m/s)
    spring: ca.SX  #: -(w_s^2 lambda + 2 zeta w_s lambda') (2, m/s^2)
    frequency_hz: ca.SX

    @property
    def lam_b(self):
        return self.basis @ self.lam

    @property
    def lam_dot_b(self):
        return self.basis @ self.lam_dot


_DATA = ("frequency_1g_hz", "mass_fraction", "station_m", "damping")
_LATERAL = ca.DM([[0, 0], [1, 0], [0, 1]])


def tank_data(tank: SloshTank, fill) -> dict:
    """The tank's tables vs fill level at ``fill``, by one lookup."""
    return dict(zip(_DATA, lookup("slosh_tank", tank.fill,
                                  [getattr(tank, n) for n in _DATA], fill, "ramps"), strict=True))


def slosh_frequency(tank: SloshTank, fill, accel, data: dict | None = None):
    """Slosh frequency (Hz) at a fill fraction and a sensed acceleration (m/s^2) normal to the
    free surface: the 1 g value scaled by sqrt(accel / g0), 0 for accel <= 0."""
    data = data if data is not None else tank_data(tank, fill)
    return data["frequency_1g_hz"] * ca.sqrt(ca.fmax(accel, 0) / G0)


def surface_basis(surface):
    """(t_1, t_2) of a free surface normal to ``surface`` (averaged sensed acceleration):
    y_B, z_B turned by the smallest rotation taking x_B to the normal, oriented forward
    (the plane is the same for +-n). With no acceleration the surface is the body's normal
    plane."""
    n = surface + ca.vertcat(1e-6, 0, 0)
    n = n / ca.norm_2(n)
    n = ca.if_else(n[0] < 0, -n, n)
    # Rodrigues with v = x_B x n, c = n_x >= 0: R = I + [v x] + [v x]^2 / (1 + c)
    c = n[0]
    vx = ca.vertcat(ca.horzcat(0, -n[1], -n[2]), ca.horzcat(n[1], 0, 0), ca.horzcat(n[2], 0, 0))
    rot = ca.DM.eye(3) + vx + vx @ vx / (1 + c)
    return rot @ _LATERAL


def tank_state(tank: SloshTank, fill, prop_mass, x_cg, state, surface, axial_k) -> TankState:
    """The tank's slosh mass, geometry and spring force; ``axial_k`` the sensed axial
    acceleration at K (vertical model), ``surface`` the averaged one (inclined)."""
    data = tank_data(tank, fill)
    if tank.model == "vertical":
        basis, normal = _LATERAL, axial_k
    else:
        basis, normal = surface_basis(surface), ca.norm_2(surface)
    f_hz = slosh_frequency(tank, fill, normal, data)
    w = 2 * math.pi * f_hz
    lam, lam_dot = state[0:2], state[2:4]
    spring = -(w**2 * lam + 2 * data["damping"] * w * lam_dot)
    return TankState(data["mass_fraction"] * prop_mass, ca.vertcat(x_cg - data["station_m"], 0, 0),
                     basis, lam, lam_dot, spring, f_hz)


def window_rates(tank: SloshTank, surface, surface_rate, a_k):
    """(a_s', a_s'') of the averaging window's Pade form (module docstring), input a_K."""
    if tank.model == "vertical":
        return ca.DM.zeros(3), ca.DM.zeros(3)
    win = tank.surface_time_constant_s
    # constants as given (12, 6, T): a folded 12 / T^2 needs 17 digits, which CasADi's C
    # prints with 16, and the SIMD lanes (engine.simulation.lanes) would differ from it
    return surface_rate, ((a_k - surface) * 12.0 - 6.0 * surface_rate * win) / win / win
