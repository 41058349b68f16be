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
from engine.spec.mission import AttitudeTable, Phase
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


def _ramp_integral(tau, rate, onset: float):
    """Integral from 0 to tau of rate S(tau'), S the cosine ramp (1 - cos(pi tau'/onset)) / 2
    from 0 to 1 over [0, onset] (0 before, 1 after): rate (c/2 - onset/(2 pi) sin(pi c/onset)
    + max(tau - onset, 0)) with c = tau clipped to [0, onset]; rate max(tau, 0) at onset 0."""
    if onset <= 0:
        return rate * ca.fmax(tau, 0)
    c = ca.fmin(ca.fmax(tau, 0), onset)
    return rate * (c / 2 - onset / (2 * math.pi) * ca.sin(math.pi * c / onset)
                   + ca.fmax(tau - onset, 0))


def kick_angle(tau, kick, rate, onset: float):
    """Pitch-over angle from the vertical tau after the kick's start. The pitch rate is
    rate (S(tau) - S(tau - kick/rate)): it rises from 0 over ``onset`` s along a cosine (zero
    angular acceleration at both ends of the ramp), holds at ``rate``, and falls back to 0 over
    ``onset`` s, so the angle, the integral of that rate, reaches ``kick`` exactly at
    ``kick_duration`` and holds it. At onset 0 this is min(rate tau, kick), the rate stepping."""
    return _ramp_integral(tau, rate, onset) - _ramp_integral(tau - kick / rate, rate, onset)


def kick_duration(kick: float, rate: float, onset: float) -> float:
    """Time from the kick's start to the end of its pitch-over (rate back at 0)."""
    return kick / rate + onset


def kick_onset_s(phase: Phase) -> float:
    """The time a kick phase's rate ramps over: its ``attitude.onset_s``, at most half the
    phase's duration when it ends by time (a shorter kick then ramps up and straight back
    down), so every time-ended kick can still reach its angle at its end."""
    onset = phase.attitude.onset_s
    cond = phase.end.condition
    if getattr(cond, "kind", None) == "time":
        return min(onset, 0.5 * cond.value)
    return onset


def kick_rate_to_reach(kick, duration: float, onset: float):
    """The rate after the onset at which the kick angle is reached ``duration`` s after the
    kick's start (the inverse of ``kick_duration``; onset < duration, ``kick_onset_s``)."""
    return kick / (duration - onset)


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
        theta = math.pi / 2 - kick_angle(t - p[L.ph("t_start_s")], p[L.ph("kick_rad")],
                                         p[L.ph("kick_rate_rad_s")],
                                         kick_onset_s(scn.mission.phases[phase_index]))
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
