"""Open-loop attitude laws of the 3-DoF phases, as CasADi expressions u = law(t, x, p).

Angles are those of the vehicle axis in the launch frame L (north-east-down of the launch site,
frozen in inertial space at lift-off): pitch is the elevation above the L horizontal plane
(90 deg = vertical) and yaw the azimuth from north. The axis in L is
b_L = [cos(pitch) cos(yaw), cos(pitch) sin(yaw), -sin(pitch)], and b_I = C_IL b_L.
Tables are scheduled by mission or phase time, geodetic altitude, or non-gravitational
velocity (reference 000, section 3.3), and held constant past their ends.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from engine.spec import Scenario
from engine.spec.mission import AttitudeTable
from engine.vehicle.model import VehicleModel


def axis_from_angles(c_il, pitch, yaw):
    """b_I from pitch and yaw (rad) in the launch frame."""
    b_l = ca.vertcat(ca.cos(pitch) * ca.cos(yaw), ca.cos(pitch) * ca.sin(yaw), -ca.sin(pitch))
    return c_il @ b_l


def angles_from_axis(c_il, b_I):
    """(pitch, yaw) in rad of the axis b_I in the launch frame."""
    b_l = c_il.T @ b_I
    pitch = ca.atan2(-b_l[2], ca.sqrt(b_l[0] ** 2 + b_l[1] ** 2))
    yaw = ca.atan2(b_l[1], b_l[0])
    return pitch, yaw


def _table_angles(law: AttitudeTable, s, azimuth):
    xs = np.asarray(law.x, dtype=float)
    sc = ca.fmin(ca.fmax(s, xs[0]), xs[-1])
    pitch_t = ca.interpolant("pitch_table", "linear", [xs], np.radians(law.pitch_deg))
    pitch = pitch_t(sc)
    if law.yaw_deg is None:
        return pitch, azimuth
    yaw_t = ca.interpolant("yaw_table", "linear", [xs], np.radians(law.yaw_deg))
    return pitch, yaw_t(sc)


def attitude_law(scn: Scenario, model: VehicleModel, phase_index: int, t, x, p, c_il, v_air_I, alt):
    """u = [b_I (3), throttle] for a phase, given the air-relative velocity and altitude."""
    L = model.layout
    law = scn.mission.phases[phase_index].attitude
    az = p[L.g("launch_azimuth_rad")]
    throttle = p[L.ph("throttle")]
    hold = ca.vertcat(p[L.ph("hold_x")], p[L.ph("hold_y")], p[L.ph("hold_z")])
    kind = law.law
    if kind == "vertical":
        b = axis_from_angles(c_il, math.pi / 2, az)
    elif kind == "kick":
        tau = t - p[L.ph("t_start_s")]
        theta = math.pi / 2 - ca.fmin(p[L.ph("kick_rate_rad_s")] * tau, p[L.ph("kick_rad")])
        b = axis_from_angles(c_il, theta, az)
    elif kind == "gravity_turn":
        b = v_air_I / ca.sqrt(ca.dot(v_air_I, v_air_I) + 1e-9)
    elif kind == "table":
        if law.schedule == "time":
            s = t - p[L.ph("t_start_s")] if law.time_reference == "phase" else t
        elif law.schedule == "altitude":
            s = alt
        else:
            s = x[6]
        pitch, yaw = _table_angles(law, s, az)
        b = axis_from_angles(c_il, pitch + p[L.ph("pitch_bias_rad")], yaw + p[L.ph("yaw_bias_rad")])
    else:  # hold, coast
        b = hold / ca.sqrt(ca.dot(hold, hold) + 1e-30)
    return ca.vertcat(b, throttle)
