"""CasADi functions of one phase: closed-loop right-hand side, step, end conditions, outputs.

Every function of a phase takes (t, x, p) with x and p laid out as in
``engine.vehicle.model`` and ``engine.dynamics.params``.
"""

from __future__ import annotations

import math

import casadi as ca

from engine.dynamics.pad import has_pad, pad_state, rail_length, release_margin
from engine.dynamics.translation import air_state, forces, launch_frame
from engine.environment.epoch import epoch_offset_deg
from engine.environment.frames import great_circle_distance, ned_rotation
from engine.environment.orbit import orbital_elements
from engine.gnc.attitude_laws import angles_from_axis, attitude_law, axis_from_angles
from engine.gnc.peg_onboard import peg_phases
from engine.spec import Scenario
from engine.spec.mission import Condition
from engine.vehicle.model import N_KINEMATIC, VehicleModel
from engine.vehicle.propulsion import G0, burn_time

from .conditions import flatten

# Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6.
_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
    (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84),
)
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_B5 = _A[6] + (0.0,)
_B4 = (5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40)

RAD = 180.0 / math.pi


def _symbols(model: VehicleModel):
    return ca.SX.sym("t"), ca.SX.sym("x", model.n_states), ca.SX.sym("p", model.layout.size)


def _closed_loop(scn: Scenario, model: VehicleModel, i: int, t, x, p, angles=None,
                 smooth: bool = False):
    """Forces with the phase's attitude law, or with commanded (pitch, yaw) when given."""
    ph = model.phase(i)
    air = air_state(scn, model, t, x, p)
    c_il = launch_frame(scn, p, model)
    if angles is None:
        u = attitude_law(scn, model, i, t, x, p, c_il, air.v_air_I, air.alt)
        if i in peg_phases(scn):
            u = _guided(model, t, p, u)
    else:
        b = axis_from_angles(c_il, angles[0], angles[1])
        u = ca.vertcat(b, p[model.layout.ph("throttle")])
    if has_pad(scn):  # held or on the rail, the vehicle's axis is the rail's
        ps = pad_state(scn, model.layout, t, x, p)
        u = ca.vertcat(ca.if_else(ps.on, ps.u_I, u[0:3]), u[3])
    return forces(scn, model, ph, t, x, u, p, air, smooth=smooth), u, c_il


def _guided(model: VehicleModel, t, p, u_law):
    """The attitude of a phase PEG may fly: with p's ``peg_on`` set, the linear-tangent
    command unit(lambda + lambda_dot (t - t_ref)) of its last guidance update (the 6-DoF's
    guidance vector g, ``engine.gnc.autopilot``), else the phase's own law. Off, the
    expression equals the law's exactly (an open-loop replay of the phase)."""
    L = model.layout
    lam = ca.vertcat(*(p[L.ph(f"peg_lambda_{c}")] for c in "xyz"))
    lam_dot = ca.vertcat(*(p[L.ph(f"peg_lambda_dot_{c}")] for c in "xyz"))
    w = lam + lam_dot * (t - p[L.ph("peg_t_ref_s")])
    b = w / ca.sqrt(ca.dot(w, w) + 1e-30)
    return ca.vertcat(ca.if_else(p[L.ph("peg_on")] > 0.5, b, u_law[0:3]), u_law[3])


def _phase_loop(scn: Scenario, model: VehicleModel, i: int) -> tuple:
    """(t, x, p, (forces, u, c_il)): the symbols of phase i and its closed-loop model, built
    once and shared by the phase's right-hand side, end conditions and outputs."""
    t, x, p = _symbols(model)
    return t, x, p, _closed_loop(scn, model, i, t, x, p)


def rhs_function(scn: Scenario, model: VehicleModel, i: int, loop=None) -> ca.Function:
    """xdot = f(t, x, p) of phase i with its attitude law closed. ``loop`` is the phase's
    ``_phase_loop`` already built, to share."""
    t, x, p, (fr, _, _) = loop or _phase_loop(scn, model, i)
    return ca.Function(f"rhs_{i}", [t, x, p], [ca.cse(fr.xdot)], ["t", "x", "p"], ["xdot"])


def phase_functions(scn: Scenario, model: VehicleModel, i: int) -> tuple[ca.Function, ...]:
    """(rhs, conditions, outputs) of phase i from one build of its closed-loop model, and in
    phase 0 with a hold-down or a rail its two ``pad_functions``."""
    loop = _phase_loop(scn, model, i)
    pad = pad_functions(scn, model, i, loop) if i == 0 and has_pad(scn) else ()
    return (rhs_function(scn, model, i, loop), conditions_function(scn, model, i, loop),
            outputs_function(scn, model, i, loop), *pad)


def controlled_rhs_function(scn: Scenario, model: VehicleModel, i: int,
                            controlled: bool) -> ca.Function:
    """f(t, x, u, p) of phase i: u = (pitch, yaw) in rad when controlled, else empty."""
    t, x, p = _symbols(model)
    u = ca.SX.sym("u", 2 if controlled else 0)
    fr, _, _ = _closed_loop(scn, model, i, t, x, p, u if controlled else None, smooth=True)
    return ca.Function(f"frhs_{i}", [t, x, u, p], [ca.cse(fr.xdot)], ["t", "x", "u", "p"], ["xdot"])


def channels_function(scn: Scenario, model: VehicleModel, i: int, controlled: bool) -> ca.Function:
    """All output channels of phase i at (t, x, u, p), u as in ``controlled_rhs_function``."""
    t, x, p = _symbols(model)
    u = ca.SX.sym("u", 2 if controlled else 0)
    values = _channel_values(scn, model, i, t, x, p, u if controlled else None, smooth=True)
    # no cse (as in ``outputs_function``): read at a solution's nodes and at phase ends only
    return ca.Function(f"ch_{i}", [t, x, u, p], [values], ["t", "x", "u", "p"], ["y"])


def step_function(rhs: ca.Function, n_states: int, n_params: int, i: int) -> ca.Function:
    """One Dormand-Prince 5(4) step: (t, x, h, p, rtol, atol) -> (x_next, error ratio).

    The error ratio is Hairer's RMS norm of the embedded error estimate; a step is accepted
    when it is <= 1.
    """
    t, h = ca.MX.sym("t"), ca.MX.sym("h")
    x, p = ca.MX.sym("x", n_states), ca.MX.sym("p", n_params)
    rtol, atol = ca.MX.sym("rtol"), ca.MX.sym("atol", n_states)
    # the stages as matrix products of the slopes so far (a third fewer Python-level
    # operations to build than one sum per coefficient, which the build's time is made of)
    k = []
    for s in range(7):
        xs = x if s == 0 else x + ca.mtimes(ca.horzcat(*k), h * ca.DM(list(_A[s][:s])))
        k.append(rhs(t + _C[s] * h, xs, p))
    slopes = ca.horzcat(*k)
    x5 = x + ca.mtimes(slopes, h * ca.DM(list(_B5)))
    err = ca.mtimes(slopes, h * ca.DM([b5 - b4 for b5, b4 in zip(_B5, _B4, strict=True)]))
    scale = atol + rtol * ca.fmax(ca.fabs(x), ca.fabs(x5))
    ratio = ca.sqrt(ca.sumsqr(err / scale) / n_states)
    return ca.Function(
        f"step_{i}", [t, x, h, p, rtol, atol], [x5, ratio],
        ["t", "x", "h", "p", "rtol", "atol"], ["x_next", "err"],
    )


def _leaf(scn: Scenario, model: VehicleModel, c: Condition, t, x, p, fr, t_start):
    """g >= 0 once the condition holds."""
    pl = scn.environment.planet
    r, v = x[0:3], x[3:6]
    sign = 1.0 if c.direction == "above" else -1.0
    kind = c.kind
    if kind == "time":
        return (t - t_start) - (c.value + p[model.layout.ph("time_shift_s")])
    if kind == "mission_time":
        return t - c.value
    if kind == "burnout":
        k = model.index(c.element)
        bt = burn_time(model.elements[k])
        if bt is not None:
            return (t - p[model.layout.e(k, "t_ignition_s")]) - bt
        return -x[N_KINEMATIC + k]
    if kind == "apoapsis":  # radial velocity turns negative (vertical velocity when flat)
        return -v[2] if pl.flat else -ca.dot(r, v) / ca.norm_2(r)
    if kind == "altitude":
        q = fr.alt
    elif kind == "velocity_inertial":
        q = ca.norm_2(v)
    elif kind == "velocity_relative":
        q = ca.norm_2(v - ca.cross(ca.vertcat(0, 0, pl.rotation_rate_rad_s), r))
    elif kind == "dynamic_pressure":
        q = fr.q
    elif kind == "semi_major_axis":  # vis-viva; rises monotonically in a prograde burn
        q = 1.0 / (2.0 / ca.norm_2(r) - ca.dot(v, v) / pl.mu_m3_s2)
    else:
        rp, ra = _apsides(r, v, pl.mu_m3_s2)
        q = (ra if kind == "apogee_altitude" else rp) - pl.equatorial_radius_m
    return sign * (q - c.value)


def _apsides(r, v, mu):
    """Perigee and apogee radii of the osculating orbit (apogee 1e12 m when unbound)."""
    rn = ca.norm_2(r)
    hv = ca.cross(r, v)
    ev = ((ca.dot(v, v) - mu / rn) * r - ca.dot(r, v) * v) / mu
    e = ca.sqrt(ca.dot(ev, ev) + 1e-30)
    semi_latus = ca.dot(hv, hv) / mu
    ra = ca.if_else(e < 1 - 1e-9, semi_latus / ca.fmax(1 - e, 1e-9), 1e12)
    return semi_latus / (1 + e), ra


def conditions_function(scn: Scenario, model: VehicleModel, i: int, loop=None) -> ca.Function:
    """Leaf values g(t, x, p) of phase i's end condition, then its back-up timer and impact."""
    t, x, p, (fr, _, _) = loop or _phase_loop(scn, model, i)
    end = scn.mission.phases[i].end
    t_start = p[model.layout.ph("t_start_s")]
    leaves = [_leaf(scn, model, c, t, x, p, fr, t_start) for c in flatten(end.condition)]
    backup = (t - t_start) - end.backup_time_s if end.backup_time_s else -1.0 + 0 * t
    impact = -(fr.alt + 100.0)
    g = ca.vertcat(*leaves, backup, impact)
    return ca.Function(f"cond_{i}", [t, x, p], [ca.cse(g)], ["t", "x", "p"], ["g"])


def pad_functions(scn: Scenario, model: VehicleModel, i: int, loop=None
                  ) -> tuple[ca.Function, ca.Function]:
    """The pad events of phase i at (t, x, p), each [value, -1, -1, speed along the rail
    (m/s)] as the integrator reads a condition (a leaf, no back-up timer, no impact):
    ``padrel_i`` the release margin (m/s^2, >= 0 once the thrust exceeds the weight,
    ``engine.dynamics.pad``), ``padexit_i`` the travel past the rail's top (m)."""
    t, x, p, (fr, _, _) = loop or _phase_loop(scn, model, i)
    ps = fr.pad
    values = {"padrel": release_margin(ps, x[0:3], fr.accel_free_I),
              "padexit": ps.s - rail_length(scn)}
    return tuple(ca.Function(f"{k}_{i}", [t, x, p], [ca.cse(ca.vertcat(v, -1.0, -1.0, ps.s_dot))],
                             ["t", "x", "p"], ["g"]) for k, v in values.items())


def release_functions(scn: Scenario, model: VehicleModel) -> tuple[ca.Function, ca.Function]:
    """Phase 0's step function and its release margin (``pad_functions``), alone."""
    loop = _phase_loop(scn, model, 0)
    step = step_function(rhs_function(scn, model, 0, loop), model.n_states, model.layout.size, 0)
    return step, pad_functions(scn, model, 0, loop)[0]


def outputs_function(scn: Scenario, model: VehicleModel, i: int, loop=None) -> ca.Function:
    """All output channels (``channels.NAMES`` order) of phase i at (t, x, p)."""
    t, x, p, built = loop or _phase_loop(scn, model, i)
    values = _channel_values(scn, model, i, t, x, p, None, built=built)
    # no cse: the channels are evaluated at samples only, and eliminating their common
    # subexpressions lengthens a simulator's build for no measurable gain in a run
    return ca.Function(f"out_{i}", [t, x, p], [values], ["t", "x", "p"], ["y"])


def _channel_values(scn: Scenario, model: VehicleModel, i: int, t, x, p, angles,
                    smooth: bool = False, built=None):
    fr, u, c_il = built or _closed_loop(scn, model, i, t, x, p, angles, smooth)
    L = model.layout
    r, v, b = x[0:3], x[3:6], u[0:3]
    kin = _kinematic_channels(scn, model)(t, r, v, fr.lat, fr.lon, p[L.g("launch_lat_rad")],
                                          p[L.g("launch_lon_rad")])
    f_s = fr.a_ng_I if fr.a_sensed_I is None else fr.a_sensed_I  # with the pad's reaction
    n_ax = ca.dot(f_s, b)
    n_no = ca.sqrt(ca.fmax(ca.dot(f_s, f_s) - n_ax**2, 0) + 1e-30)
    pitch, yaw = angles_from_axis(c_il, b)
    values = [
        fr.alt, fr.lat * RAD, fr.lon * RAD, *(kin[k] for k in range(13)),
        fr.mach, fr.q, fr.alpha * RAD, fr.q * fr.alpha * RAD, n_ax / G0, n_no / G0,
        fr.mass, fr.thrust, fr.drag, pitch * RAD, yaw * RAD, x[6],
        *(kin[k] for k in range(13, 20)),
        fr.density, fr.pressure, b[0], b[1], b[2], 0.5 * fr.density * ca.norm_2(fr.v_air_I) ** 3,
    ]
    return ca.vertcat(*values)


def _kinematic_channels(scn: Scenario, model: VehicleModel) -> ca.Function:
    """The channels of position and velocity alone (t, r_I, v_I, lat, lon, launch lat and
    lon) -> [downrange, r_I, v_I, |v_I|, |v_E|, flight-path angle and heading (E), inertial
    flight-path angle, radial speed, a, e, i, RAAN, argument of perigee, perigee and apogee
    altitudes], in ``channels.NAMES`` order: built once per vehicle model and inlined into
    each phase (``VehicleModel.shared``)."""
    pl = scn.environment.planet
    if pl.flat:
        return model.shared(("kinematic_channels_flat",), _flat_kinematic_channels)
    raan_offset = epoch_offset_deg(scn.mission.epoch_utc)  # RAAN in the epoch's frame

    def build() -> ca.Function:
        t, r, v = ca.SX.sym("t"), ca.SX.sym("r", 3), ca.SX.sym("v", 3)
        lat, lon, lat0, lon0 = (ca.SX.sym(n) for n in ("lat", "lon", "lat0", "lon0"))
        el = orbital_elements(r, v, pl.mu_m3_s2)
        rp, ra = _apsides(r, v, pl.mu_m3_s2)
        omega = ca.vertcat(0, 0, pl.rotation_rate_rad_s)
        v_rel = v - ca.cross(omega, r)
        c, s = ca.cos(pl.rotation_rate_rad_s * t), ca.sin(pl.rotation_rate_rad_s * t)
        c_ie = ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))
        ned_I = c_ie @ ned_rotation(lat, lon).T  # columns: north, east, down in I
        vn, ve, vd = (ca.dot(v_rel, ned_I[:, k]) for k in range(3))
        speed_e = ca.sqrt(vn**2 + ve**2 + vd**2 + 1e-12)
        vr = ca.dot(r, v) / ca.norm_2(r)
        out = [
            great_circle_distance(lat0, lon0, lat, lon, pl.equatorial_radius_m),
            r[0], r[1], r[2], v[0], v[1], v[2], ca.norm_2(v), speed_e,
            ca.asin(-vd / speed_e) * RAD, ca.atan2(ve, vn) * RAD,
            ca.asin(ca.fmin(ca.fmax(vr / ca.norm_2(v), -1), 1)) * RAD, vr,
            _el(el, "a"), _el(el, "e"), _el(el, "i") * RAD,
            ca.fmod(_el(el, "raan") * RAD + raan_offset, 360.0),
            _el(el, "argp") * RAD, rp - pl.equatorial_radius_m, ra - pl.equatorial_radius_m,
        ]
        return ca.Function("kinematic_channels", [t, r, v, lat, lon, lat0, lon0],
                           [ca.vertcat(*out)])

    return model.shared(("kinematic_channels", scn.environment.model_dump_json(), raan_offset),
                        build)


def _flat_kinematic_channels() -> ca.Function:
    """``_kinematic_channels`` on a flat planet (x east, y north, z up, no rotation): the
    downrange is the horizontal distance, the radial speed the vertical one, and the orbital
    elements (a, e, i, RAAN, argument of perigee, apsides) do not exist: NaN in the
    channels, null in the summary (``engine.audit.orbit``)."""
    t, r, v = ca.SX.sym("t"), ca.SX.sym("r", 3), ca.SX.sym("v", 3)
    lat, lon, lat0, lon0 = (ca.SX.sym(n) for n in ("lat", "lon", "lat0", "lon0"))
    speed = ca.sqrt(ca.sumsqr(v) + 1e-12)
    gamma = ca.asin(ca.fmin(ca.fmax(v[2] / speed, -1), 1)) * RAD
    out = [ca.sqrt(r[0] ** 2 + r[1] ** 2), r[0], r[1], r[2], v[0], v[1], v[2], ca.norm_2(v),
           speed, gamma, ca.atan2(v[0], v[1]) * RAD, gamma, v[2], *([ca.DM(float("nan"))] * 7)]
    return ca.Function("kinematic_channels", [t, r, v, lat, lon, lat0, lon0],
                       [ca.vertcat(*out)])


def _el(el, key):
    return el[key] if isinstance(el, dict) else getattr(el, key)
