"""3-DoF translational dynamics: a point mass over the rotating, oblate Earth, in frame I
(or over a flat, non-rotating one: ``engine.environment.flat``).

State (see ``engine.vehicle.model``):
    x = [ r_I (3, m) | v_I (3, m/s) | v_ng (1, m/s) | m_prop[0..E-1] (E, kg) ]
Input:
    u = [ b_I (3, unit vector of the vehicle axis in I) | throttle (1) ]
Parameters ``p``: see ``engine.dynamics.params``.

Forces: thrust along b_I, reduced by ambient pressure times nozzle exit area; aerodynamic axial
and normal force from the tables, with the angle of attack between b_I and the air-relative
velocity (Earth rotation and wind included); gravity from the chosen zonal model.

The same expressions serve the simulator's step functions, the optimizer's transcription and
the linearizer's Jacobians: nothing here is duplicated in numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from engine.dynamics.pad import (
    PadState,
    constrained_acceleration,
    has_pad,
    pad_state,
    sensed_acceleration,
)
from engine.environment.atmosphere import atmosphere_symbolic
from engine.environment.flat import (
    C_IL_FLAT,
    constant_gravity,
    flat_geodetic,
    flat_position,
)
from engine.environment.frames import (
    ecef_to_geodetic,
    geodetic_to_ecef,
    inertial_to_ecef,
    ned_rotation,
)
from engine.environment.gravity import gravity_accel
from engine.environment.wind import wind_from_spec
from engine.spec import Scenario
from engine.vehicle.aerodynamics import coefficients, outer_scales
from engine.vehicle.failures import active_losses
from engine.vehicle.model import N_KINEMATIC, PhaseStructure, VehicleModel
from engine.vehicle.propulsion import G0, thrust_shape

# an empty liquid element's flow stops this far past empty (``_propulsion``): 1 g, a window of
# 1e-3 s at 1 kg/s and 1e-6 s at 1 t/s, against the event locator's 1e-7 s
BURNOUT_OVERRUN_KG = 1e-3


@dataclass
class Forces:
    """Intermediate quantities of one evaluation, kept for the output channels."""

    xdot: ca.SX
    lat: ca.SX
    lon: ca.SX
    alt: ca.SX
    v_air_I: ca.SX
    mach: ca.SX
    q: ca.SX
    alpha: ca.SX
    mass: ca.SX
    thrust: ca.SX
    drag: ca.SX
    a_ng_I: ca.SX
    density: ca.SX
    pressure: ca.SX
    gravity_I: ca.SX
    thrust_by_element: list | None = None  #: delivered thrust of each element (N; 0 unburnt)
    pad: PadState | None = None  #: the hold-down and rail constraint (``pad``), if any
    accel_free_I: ca.SX | None = None  #: specific force + gravity before the constraint
    a_sensed_I: ca.SX | None = None  #: specific force with the pad's reaction (``pad``)


def rotation_IE(t, omega):
    """Matrix C_IE taking Earth-fixed components to inertial ones at mission time t."""
    c, s = ca.cos(omega * t), ca.sin(omega * t)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def launch_frame(scn: Scenario, p, model: VehicleModel):
    """C_IL: columns are north, east, down of the launch site at lift-off, in I."""
    L = model.layout
    if scn.environment.planet.flat:
        return C_IL_FLAT
    c_ne = ned_rotation(p[L.g("launch_lat_rad")], p[L.g("launch_lon_rad")])
    return c_ne.T


def launch_position(scn: Scenario, p, model: VehicleModel):
    """r_I of the launch site at lift-off (I = E at t = 0)."""
    L, pl = model.layout, scn.environment.planet
    if pl.flat:
        return flat_position(p[L.g("launch_alt_m")])
    return geodetic_to_ecef(
        p[L.g("launch_lat_rad")], p[L.g("launch_lon_rad")], p[L.g("launch_alt_m")],
        pl.equatorial_radius_m, pl.flattening,
    )


def _propulsion(model: VehicleModel, ph: PhaseStructure, t, x, throttle, p, p_amb,
                guard: bool = True):
    """Total delivered thrust (N), per-element propellant flow (kg/s, list of E) and
    per-element delivered thrust (N, list of E). An engine failure takes its losses off the
    element's thrust, flow and exit area from its time on (``engine.vehicle.failures``).

    With ``guard``, an empty element stops thrusting (the simulator's safety net), once it is
    ``BURNOUT_OVERRUN_KG`` past empty: its propellant crosses zero at full flow, so a burnout
    event (propellant <= 0) has a root the event locator converges on. Cut at zero, the
    propellant stayed at exactly 0 past the burnout and the locator took any point of that
    plateau, up to the end of the step (3e-6 to 1.5e-5 s late on the two-stage example).
    Without ``guard`` the expressions stay smooth for the optimizer, which bounds propellant
    >= 0 instead.
    """
    L = model.layout
    thrust = 0
    mdot = [0] * model.n_elements
    by_element = [0] * model.n_elements
    for k in ph.burning:
        el = model.elements[k]
        tau = t - p[L.e(k, "t_ignition_s")]
        f_vac = p[L.e(k, "thrust_mult")] * thrust_shape(el, tau)
        if el.solid_motor is None:
            f_vac = f_vac * throttle
        if guard:
            f_vac = ca.if_else(x[N_KINEMATIC + k] > -BURNOUT_OVERRUN_KG, f_vac, 0)
        area = p[L.e(k, "exit_area_m2")]
        f_flow = f_vac
        if any(f.element == el.name for f in model.scenario.mission.failures):
            lost = active_losses(model, k, t, p, _clip)
            f_vac, f_flow, area = f_vac * (1 - lost[0]), f_vac * (1 - lost[1]), area * (1 - lost[2])
        mdot[k] = f_flow / (p[L.e(k, "isp_vac_s")] * G0)
        by_element[k] = ca.fmax(f_vac - p_amb * area, 0)
        thrust = thrust + by_element[k]
    return thrust, mdot, by_element


def _clip(v):
    """v clipped to [0, 1] (the ramp of an engine failure, ``engine.vehicle.failures``)."""
    return ca.fmin(ca.fmax(v, 0), 1)


@dataclass
class AirState:
    """Where the vehicle is and how it moves through the air; independent of the controls."""

    lat: ca.SX
    lon: ca.SX
    alt: ca.SX
    temperature: ca.SX
    pressure: ca.SX
    density: ca.SX
    sound_speed: ca.SX
    v_air_I: ca.SX


def air_state(scn: Scenario, model: VehicleModel, t, x, p, tables: str = "auto"
              ) -> AirState:
    """Geodetic position, atmosphere and air-relative velocity (Earth rotation and wind);
    ``tables``: the form of the wind table's lookup (``engine.tables``). Built once per
    vehicle model and inlined into each phase (``VehicleModel.shared``)."""
    L = model.layout
    key = ("air_state", tables, scn.environment.model_dump_json())  # the model's own, usually
    fn = model.shared(key, lambda: _air_function(scn, tables))
    scales = ca.vertcat(p[L.g("density_scale")], p[L.g("temperature_scale")],
                        p[L.g("wind_scale")])
    out = fn(t, x[0:3], x[3:6], scales)
    return AirState(*out[:7], out[7])


def _air_function(scn: Scenario, tables: str) -> ca.Function:
    """(t, r_I, v_I, [density, temperature, wind scales]) -> the AirState fields in order."""
    env = scn.environment
    pl = env.planet
    t, r, v, s = ca.SX.sym("t"), ca.SX.sym("r", 3), ca.SX.sym("v", 3), ca.SX.sym("s", 3)
    if pl.flat:
        return _flat_air_function(scn, tables, t, r, v, s)
    r_E = inertial_to_ecef(r, t, pl.rotation_rate_rad_s)
    lat, lon, alt = ecef_to_geodetic(r_E, pl.equatorial_radius_m, pl.flattening)
    atm = atmosphere_symbolic(alt, env.atmosphere, s[0], s[1])
    wind_N = wind_from_spec(alt, env.wind, s[2], tables)
    wind_I = rotation_IE(t, pl.rotation_rate_rad_s) @ (ned_rotation(lat, lon).T @ wind_N)
    omega_I = ca.vertcat(0, 0, pl.rotation_rate_rad_s)
    v_air = v - ca.cross(omega_I, r) - wind_I
    return ca.Function("air_state", [t, r, v, s],
                       [lat, lon, alt, atm[0], atm[1], atm[2], atm[3], v_air])


def _flat_air_function(scn: Scenario, tables: str, t, r, v, s) -> ca.Function:
    """``_air_function`` on a flat planet (``engine.environment.flat``): altitude z, the
    launch site's north-east-down everywhere, no rotation."""
    env, site = scn.environment, scn.mission.launch_site
    lat, lon, alt = flat_geodetic(r, site.latitude_deg, site.longitude_deg,
                                  env.planet.equatorial_radius_m)
    atm = atmosphere_symbolic(alt, env.atmosphere, s[0], s[1])
    v_air = v - C_IL_FLAT @ wind_from_spec(alt, env.wind, s[2], tables)
    return ca.Function("air_state", [t, r, v, s],
                       [lat, lon, alt, atm[0], atm[1], atm[2], atm[3], v_air])


def _gravity(scn: Scenario, model: VehicleModel) -> ca.Function:
    """g(r_I) of the scenario's gravity model, built once per vehicle model and inlined into
    each phase (``VehicleModel.shared``; one call instead of a hundred Python-level
    operations per phase)."""
    env = scn.environment
    pl = env.planet

    def build() -> ca.Function:
        r = ca.SX.sym("r", 3)
        if env.gravity.model == "constant":
            return ca.Function("gravity", [r], [constant_gravity(r, env.gravity.g_m_s2,
                                                                 pl.flat)])
        return ca.Function("gravity", [r], [gravity_accel(
            r, pl.mu_m3_s2, pl.equatorial_radius_m, pl.j2, pl.j3, pl.j4, env.gravity.model)])

    return model.shared(("gravity", env.model_dump_json()), build)


def forces(scn: Scenario, model: VehicleModel, ph: PhaseStructure, t, x, u, p,
           air: AirState | None = None, smooth: bool = False,
           tables: str = "auto", v_aero_I=None) -> Forces:
    """Evaluate the translational dynamics and their intermediate quantities; ``tables``: the
    form of the aerodynamic tables' lookup (``engine.tables``).

    ``v_aero_I``: the air-relative velocity the aerodynamic force sees (the 6-DoF passes that
    of the structure at the centre of pressure, ``engine.dynamics.sixdof``); default the
    state's. Mach and q stay those of the state's air velocity; ``alpha`` is the one the
    aerodynamics see."""
    L = model.layout
    air = air if air is not None else air_state(scn, model, t, x, p)
    r, v = x[0:3], x[3:6]
    b, throttle = u[0:3], u[3]
    speed = ca.sqrt(ca.dot(air.v_air_I, air.v_air_I) + 1e-12)
    v_aero = air.v_air_I if v_aero_I is None else v_aero_I
    v_hat = v_aero / (speed if v_aero_I is None else ca.sqrt(ca.dot(v_aero, v_aero) + 1e-12))
    cos_a = ca.dot(b, v_hat)
    s2 = ca.sumsqr(ca.cross(b, v_hat))  # sin^2(alpha), smooth everywhere
    alpha = ca.atan2(ca.sqrt(s2 + 1e-24), cos_a)
    mach = speed / air.sound_speed
    q = 0.5 * air.density * speed**2
    mass = 0
    for k in ph.attached:
        prop = x[N_KINEMATIC + k]
        mass = mass + p[L.e(k, "dry_mass_kg")] + (prop if smooth else ca.fmax(prop, 0))
    thrust, mdot, by_element = _propulsion(model, ph, t, x, throttle, p, air.pressure,
                                           guard=not smooth)
    f_aero = ca.DM.zeros(3)
    if ph.aero is not None:
        scales = p[L.g("ca_scale")], p[L.g("cn_scale")]
        c_a, cn_over_sin = coefficients(ph.aero, mach, s2, cos_a, alpha, tables, *scales)
        s_a, s_n = outer_scales(ph.aero, *scales)
        qs = q * ph.aero.reference_area_m2
        f_axial = -qs * c_a * s_a * b
        f_normal = -qs * cn_over_sin * s_n * (v_hat - cos_a * b)
        f_aero = f_axial + f_normal
    a_ng = (thrust * b + f_aero) / mass
    g_I = _gravity(scn, model)(r)
    accel = a_ng + g_I
    pad = pad_state(scn, L, t, x, p) if has_pad(scn) else None
    a_sensed = a_ng
    if pad is not None:
        accel = constrained_acceleration(pad, x, accel)
        a_sensed = sensed_acceleration(a_ng, accel, a_ng + g_I)
    # |a_ng|; its curvature at a_ng = 0 (coasting in vacuum) is bounded by 1/eps
    eps = 1e-3 if smooth else 1e-6
    v_ng_rate = ca.sqrt(ca.dot(a_ng, a_ng) + eps**2) - eps
    xdot = ca.vertcat(v, accel, v_ng_rate, -ca.vertcat(*mdot))
    return Forces(
        xdot=xdot, lat=air.lat, lon=air.lon, alt=air.alt, v_air_I=air.v_air_I, mach=mach, q=q,
        alpha=alpha, mass=mass, thrust=thrust, drag=-ca.dot(f_aero, v_hat), a_ng_I=a_ng,
        density=air.density, pressure=air.pressure, gravity_I=g_I, thrust_by_element=by_element,
        pad=pad, accel_free_I=a_ng + g_I, a_sensed_I=a_sensed,
    )


def translation_function(scn: Scenario, model: VehicleModel, ph: PhaseStructure) -> ca.Function:
    """f(t, x, u, p) -> xdot for one phase's structure, as a CasADi Function."""
    t = ca.SX.sym("t")
    x = ca.SX.sym("x", model.n_states)
    u = ca.SX.sym("u", 4)
    p = ca.SX.sym("p", model.layout.size)
    fr = forces(scn, model, ph, t, x, u, p)
    return ca.Function(
        f"f_{ph.index}", [t, x, u, p], [fr.xdot], ["t", "x", "u", "p"], ["xdot"]
    )
