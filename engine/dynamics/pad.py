"""Pad hold-down and launch rail: the vehicle constrained to a line fixed to the Earth.

Mission time 0 is ignition. With ``mission.launch_site.hold_down`` the vehicle sits on the
pad, burning, until the release time ``p[release_time_s]``; with ``mission.launch_site.rail``
it then moves along the rail only, its axis that of the rail, until it has travelled the
rail's length (its aft end, at the rail's foot at release, leaves the rail's top). Without a
rail the hold-down holds along the local vertical, a rail of length 0.

The rail is a unit vector u fixed in the Earth frame E: elevation and azimuth in the launch
site's north-east-down frame. Its travel is s = u . (r - r_site) and its speed
s' = u . v_rel, with v_rel = v - w x r (w the Earth's rotation). In the rotating frame the
free relative acceleration is a_free - 2 w x v_rel - w x (w x r) (a_free = specific force
+ gravity, in I); the rail's reaction cancels its components normal to u, without friction
(a lubricated rail; no friction model is assumed), so

    s'' = u . (a_free - w x (w x r))            (u . (w x v_rel) = 0 since v_rel || u)
    v_I' = s'' u + 2 w x v_rel + w x (w x r)    (the transport theorem, twice)

(Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., sec. 3.7, for the
rotating-frame acceleration). Held (t < release), s'' = 0: the vehicle turns with the Earth.
At the rail's foot (s <= 0) the reaction bears compression only, s'' = max(s'', 0), so a
vehicle whose thrust is below its weight at release stays on the pad instead of sinking
through it. The 6-DoF holds its body rates while constrained (no rotation on the rail).

The sensed acceleration (the specific force an accelerometer measures, the channels
``n_axial_g`` and ``n_normal_g``) is the total non-gravitational force over the mass, so it
counts the reaction of the pad or the rail: R/m = v_I' - a_free, the constrained acceleration
less the free one (``sensed_acceleration``; Titterton & Weston, Strapdown Inertial Navigation
Technology, 2nd ed., sec. 3.2: f = a - g). Held on a pad that does not turn it reads g up; on
a rail it reads (T - D)/m along the rail and the weight's component normal to it. ``a_ng``
(hence v_ng, the schedule of ``velocity_ng`` attitude tables, and the slosh and gimbal
dynamics, idle while constrained) counts the thrust and the aerodynamic force only.

Release "thrust_exceeds_weight" is found by the simulator before flight: the first root of
``release_margin`` = s'' of the held vehicle (the thrust's component along u less the weight's
and the drag's), flown with the release pending (``RELEASE_PENDING_S``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.environment.flat import C_IL_FLAT, flat_position
from engine.environment.frames import geodetic_to_ecef, ned_rotation
from engine.spec import Scenario

RAIL_RADIUS_M = 1.0
"""The constraint holds within this distance of the rail's line (the vehicle on it stays
within the integration's error, 1e-6 m): a vehicle elsewhere is free."""

RELEASE_PENDING_S = 1e9
"""The release time while a thrust_exceeds_weight release is being found: held throughout."""


def has_pad(scn: Scenario) -> bool:
    """A hold-down or a rail: the dynamics carry the constraint (none: free from t = 0)."""
    site = scn.mission.launch_site
    return site.hold_down is not None or site.rail is not None


def rail_length(scn: Scenario) -> float:
    """Travel until the vehicle is free (m): the rail's length, 0 without a rail."""
    rail = scn.mission.launch_site.rail
    return 0.0 if rail is None else rail.length_m


@dataclass
class PadState:
    """The constraint's geometry at (t, x, p), in I."""

    u_I: ca.SX  # rail direction (unit)
    s: ca.SX  # travel along the rail from the site (m)
    s_dot: ca.SX  # speed along the rail relative to the Earth (m/s)
    held: ca.SX  # 1 before release
    on: ca.SX  # 1 while held or on the rail
    omega_I: ca.DM


def rail_axis_E(scn: Scenario, p, layout):
    """u in E (unit): the rail's elevation and azimuth at the launch site (vertical without a
    rail; azimuth default the launch azimuth)."""
    rail = scn.mission.launch_site.rail
    el = math.radians(rail.elevation_deg) if rail is not None else math.pi / 2
    az = p[layout.g("launch_azimuth_rad")]
    if rail is not None and rail.azimuth_deg is not None:
        az = math.radians(rail.azimuth_deg)
    if scn.environment.planet.flat:  # north, east, down are the same everywhere on it
        c_en = C_IL_FLAT
    else:
        c_en = ned_rotation(p[layout.g("launch_lat_rad")], p[layout.g("launch_lon_rad")]).T
    return c_en @ ca.vertcat(math.cos(el) * ca.cos(az), math.cos(el) * ca.sin(az),
                             -math.sin(el))


def site_E(scn: Scenario, p, layout):
    """The launch site in E (m): on the ellipsoid, or the flat frame's point above its origin
    (``engine.environment.flat``)."""
    pl = scn.environment.planet
    if pl.flat:
        return flat_position(p[layout.g("launch_alt_m")])
    return geodetic_to_ecef(p[layout.g("launch_lat_rad")], p[layout.g("launch_lon_rad")],
                            p[layout.g("launch_alt_m")], pl.equatorial_radius_m, pl.flattening)


def pad_state(scn: Scenario, layout, t, x, p) -> PadState:
    """The rail's direction, travel and speed, and whether the vehicle is held or on it."""
    pl = scn.environment.planet
    w = pl.rotation_rate_rad_s
    c, s_ = ca.cos(w * t), ca.sin(w * t)
    c_ie = ca.vertcat(ca.horzcat(c, -s_, 0), ca.horzcat(s_, c, 0), ca.horzcat(0, 0, 1))
    u_I = c_ie @ rail_axis_E(scn, p, layout)
    r, v = x[0:3], x[3:6]
    omega = ca.DM([0.0, 0.0, w])
    d = r - c_ie @ site_E(scn, p, layout)
    s = ca.dot(u_I, d)
    s_dot = ca.dot(u_I, v - ca.cross(omega, r))
    held = t < p[layout.g("release_time_s")]
    # on the rail: within its length and within RAIL_RADIUS_M of its line, so that a flight
    # whose projection on the rail's axis falls below its top (past the horizon, or started
    # from a state elsewhere) is free
    near = ca.sumsqr(d - s * u_I) < RAIL_RADIUS_M**2
    on = ca.logic_or(held, ca.logic_and(ca.logic_and(s < rail_length(scn), s > -RAIL_RADIUS_M),
                                        near))
    return PadState(u_I, s, s_dot, held, on, omega)


def release_margin(ps: PadState, r, a_free):
    """s'' of the free vehicle along the rail (m/s^2): > 0 once the thrust's component along
    the rail exceeds the weight's and the drag's."""
    w = ps.omega_I
    return ca.dot(ps.u_I, a_free - ca.cross(w, ca.cross(w, r)))


def constrained_acceleration(ps: PadState, x, a_free):
    """v_I' with the constraint: ``a_free`` where the vehicle is free, else along the rail
    (module docstring)."""
    r, v = x[0:3], x[3:6]
    w = ps.omega_I
    centripetal = ca.cross(w, ca.cross(w, r))
    v_rel = v - ca.cross(w, r)
    s_dd = release_margin(ps, r, a_free)
    s_dd = ca.if_else(ps.held, 0.0, ca.if_else(ps.s <= 0, ca.fmax(s_dd, 0.0), s_dd))
    a_rail = s_dd * ps.u_I + 2.0 * ca.cross(w, v_rel) + centripetal
    return ca.if_else(ps.on, a_rail, a_free)


def sensed_acceleration(a_ng, accel, accel_free):
    """The specific force with the constraint's reaction: a_ng + (v_I' - a_free) (module
    docstring); ``a_ng`` where the vehicle is free, since there v_I' = a_free."""
    return a_ng + (accel - accel_free)
