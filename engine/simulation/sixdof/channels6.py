"""Output channels of the 6-DoF simulation: every 3-DoF channel, then the 6-DoF extras.

Attitude angles are a pitch-yaw-roll (2-3-1) sequence from the launch attitude frame A, whose x
axis is the local vertical at lift-off, y the horizontal to the right of the launch azimuth
and z downrange: pitch is the angle of the vehicle axis from the vertical toward downrange,
and the sequence is singular only at 90 deg of yaw, never in a planar ascent.
"""

from __future__ import annotations

import math

import casadi as ca

from engine.dynamics.sixdof import SixDofEval
from engine.dynamics.sixdof_layout import SixDofLayout
from engine.gnc.autopilot import NAV_ATTITUDE, NAV_POSITION, NAV_VELOCITY
from engine.spec import Scenario

RAD = 180.0 / math.pi

_BASE: tuple[tuple[str, str, str], ...] = (
    ("attitude_pitch_deg", "deg", "Pitch from the lift-off vertical toward downrange (2-3-1)"),
    ("attitude_yaw_deg", "deg", "Yaw out of the launch plane (2-3-1)"),
    ("attitude_roll_deg", "deg", "Roll about the vehicle axis (2-3-1)"),
    ("p_deg_s", "deg/s", "Body roll rate"),
    ("q_deg_s", "deg/s", "Body pitch rate"),
    ("r_deg_s", "deg/s", "Body yaw rate"),
    ("alpha_pitch_deg", "deg", "Angle of attack in the body x-z plane"),
    ("beta_deg", "deg", "Sideslip angle"),
    ("tvc_cmd_pitch_deg", "deg", "TVC pitch command"),
    ("tvc_cmd_yaw_deg", "deg", "TVC yaw command"),
    ("tvc_cmd_roll_deg", "deg", "TVC roll (differential) command"),
    ("tvc_pitch_deg", "deg", "TVC pitch deflection"),
    ("tvc_yaw_deg", "deg", "TVC yaw deflection"),
    ("tvc_roll_deg", "deg", "TVC roll (differential) deflection"),
    ("tvc_rate_pitch_deg_s", "deg/s", "TVC pitch deflection rate"),
    ("tvc_rate_yaw_deg_s", "deg/s", "TVC yaw deflection rate"),
    ("tvc_rate_roll_deg_s", "deg/s", "TVC roll deflection rate"),
    ("att_err_pitch_deg", "deg", "Attitude error about the body y axis (as sensed)"),
    ("att_err_yaw_deg", "deg", "Attitude error about the body z axis (as sensed)"),
    ("att_err_roll_deg", "deg", "Attitude error about the body x axis (as sensed)"),
    ("x_cg_m", "m", "Centre-of-gravity station from the nose"),
    ("ixx_kg_m2", "kg*m^2", "Roll inertia"),
    ("iyy_kg_m2", "kg*m^2", "Pitch and yaw inertia"),
    ("nav_err_pos_m", "m", "Navigation position error |navigated - true| (0: ideal navigation)"),
    ("nav_err_vel_m_s", "m/s", "Navigation velocity error |navigated - true|"),
    ("nav_err_att_x_deg", "deg", "Navigation attitude error about body x (navigated - true)"),
    ("nav_err_att_y_deg", "deg", "Navigation attitude error about body y"),
    ("nav_err_att_z_deg", "deg", "Navigation attitude error about body z"),
)


def extra_channels(scn: Scenario, lay: SixDofLayout) -> tuple[tuple[str, str, str], ...]:
    out = list(_BASE)
    for s in range(lay.n_slosh):
        name = scn.vehicle.flexibility.slosh[s].name
        out += [(f"slosh{s}_amplitude_m", "m", f"Slosh displacement amplitude, tank {name}"),
                (f"slosh{s}_frequency_hz", "Hz", f"Slosh frequency, tank {name}")]
    for j in range(lay.n_modes):
        name = scn.vehicle.flexibility.bending[j].name
        out += [(f"bend{j}_pitch", "1", f"Modal coordinate, {name}, pitch plane"),
                (f"bend{j}_yaw", "1", f"Modal coordinate, {name}, yaw plane")]
    return tuple(out)


def attitude_angles(c_bi, c_ai):
    """(pitch, yaw, roll) of B from A in the 2-3-1 sequence (rad)."""
    c = c_bi @ c_ai.T
    pitch = ca.atan2(c[0, 2], c[0, 0])
    yaw = ca.asin(ca.fmin(ca.fmax(c[0, 1], -1), 1))
    roll = ca.atan2(-c[2, 1], c[1, 1])
    return pitch, yaw, roll


def extra_values(ev: SixDofEval, lay: SixDofLayout, x, u, phi, c_ai, g):
    pitch, yaw, roll = attitude_angles(ev.c_bi, c_ai)
    w = x[lay.omega]
    va = ev.v_air_B
    speed = ca.sqrt(ca.dot(va, va) + 1e-12)
    values = [pitch * RAD, yaw * RAD, roll * RAD, w[0] * RAD, w[1] * RAD, w[2] * RAD,
              ca.atan2(va[2], va[0]) * RAD, ca.asin(va[1] / speed) * RAD]
    values += [u[k] * RAD for k in range(3)]
    values += [ev.deflection[k] * RAD for k in range(3)]
    values += [ev.deflection_rate[k] * RAD for k in range(3)]
    values += [phi[1] * RAD, phi[2] * RAD, phi[0] * RAD]
    values += [ev.x_cg, ev.inertia[0], ev.inertia[1]]
    values += [ca.norm_2(g[NAV_POSITION]), ca.norm_2(g[NAV_VELOCITY])]
    values += [g[NAV_ATTITUDE][k] * RAD for k in range(3)]
    for s in range(lay.n_slosh):
        st = x[lay.slosh(s)]
        values += [ca.sqrt(st[0] ** 2 + st[1] ** 2), ev.slosh_hz[s]]
    for j in range(lay.n_modes):
        st = x[lay.mode(j)]
        values += [st[0], st[1]]
    return values
