"""Lateral bending modes in modal coordinates, forced by thrust, aerodynamics and slosh.

For mode j in the pitch plane (the same data serve the yaw plane):

    M_j (eta'' + 2 zeta_j w_j eta' + w_j^2 eta) = F_z,hinge phi_j(x_e) + N_z phi_j(x_cp)

with the lateral forces at the gimbal hinge (TVC side force and the engine inertia reaction)
and the aerodynamic normal force at the centre of pressure (Bisplinghoff, Ashley & Halfman,
"Aeroelasticity", 1955, ch. 9; reference 000 §3.4, linearized flexible dynamics). The engine
turns with the structure (slope sigma_e at the hinge), and the rate sensor sees the section
rotation sigma_s eta' on top of the rigid rate. Mode data are interpolated in flight time.

The yaw-plane mode is the pitch-plane mode turned +90 deg about the body x axis, with its
displacement taken along +y: its section rotation about +z is then -sigma per unit eta_yaw
(the tilt of the engine and the sensed rotation use that sign).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.spec.sixdof import BendingMode
from engine.tables import lookup

_FIELDS = ("frequency_hz", "damping", "generalized_mass_kg", "shape_engine",
           "slope_engine_rad", "shape_cp", "slope_sensor_rad")


@dataclass
class ModeData:
    omega: ca.SX
    zeta: ca.SX
    mass: ca.SX
    shape_engine: ca.SX
    slope_engine: ca.SX
    shape_cp: ca.SX
    slope_sensor: ca.SX


def mode_data(mode: BendingMode, t) -> ModeData:
    v = dict(zip(_FIELDS, lookup("bend_mode", mode.time_s,
                                 [getattr(mode, name) for name in _FIELDS], t,
                                 "ramps"), strict=True))
    return ModeData(2 * math.pi * v["frequency_hz"], v["damping"], v["generalized_mass_kg"],
                    v["shape_engine"], v["slope_engine_rad"], v["shape_cp"],
                    v["slope_sensor_rad"])


def modal_accelerations(d: ModeData, state, hinge_force_B, aero_force_B):
    """eta'' for (pitch, yaw) of one mode; state = (eta_p, eta_y, eta_p', eta_y').

    Pitch-plane displacements are along +z, yaw-plane ones along +y.
    """
    eta, eta_dot = state[0:2], state[2:4]
    gen = ca.vertcat(hinge_force_B[2] * d.shape_engine + aero_force_B[2] * d.shape_cp,
                     hinge_force_B[1] * d.shape_engine + aero_force_B[1] * d.shape_cp)
    return gen / d.mass - 2 * d.zeta * d.omega * eta_dot - d.omega**2 * eta
