"""PlantPoints and AutopilotPoints at the points of interest of a 6-DoF trajectory.

The coefficients come from the same CasADi expressions the 6-DoF model integrates
(``engine.dynamics``): mass properties (``vehicle_mass_state``), thrust, dynamic pressure,
airspeed and Mach (``sixdof_eval``), C_A and C_N_alpha (``engine.vehicle.aerodynamics``
at alpha = 0), the centre of pressure and damping derivatives (``aerodynamics[].moments``),
slosh mass, station, frequency and damping (``engine.dynamics.slosh``) and the bending data
(``engine.dynamics.bending.mode_data``), each evaluated at the recorded state of the point.

Mapping choices (the 6-DoF data and the analytic model differ in what they describe):

- ``pitch_damping_n_m_s`` collects every moment proportional to the pitch rate that the
  6-DoF model has besides jet damping: the aerodynamic C_mq term ``q S L^2 C_mq / (2 V)``
  (block ``aero_damping``) and, with the ``inertia_rate`` block on, ``-dI_yy/dt`` of Euler's
  equations. The ``l_CP theta'/V`` angle-of-attack term of eq. (3) is the analytic effect
  ``aero_damping``, on where the 6-DoF block ``rate_alpha`` is.
- Bending modes: the 6-DoF gives, per mode, the shape and slope at the hinge, the shape at
  the centre of pressure and the slope at the rate sensor. They become a three-station table
  (centre of pressure, a virtual sensor station half-way to the hinge, hinge; in station
  order, the CP fore or aft of the hinge); the slope at the centre of pressure and the shape
  at the sensor are interpolated. The 6-DoF modal force
  includes the normal force at the centre of pressure, which the analytic model has only
  with ``distributed_aero`` (left off: the 6-DoF aerodynamics are not distributed).
- Slosh frequency: the vertical model's ``w_1g sqrt(a / g0)`` with the sensed axial
  acceleration; the inclined model's with the smoothed acceleration state.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import casadi as ca
import numpy as np

from engine.spec import Scenario

from .autopilot import AutopilotPoint, AxisAutopilot, AxisGains, DiscreteFilter
from .effects import Effects
from .point import Actuator, BendingMode, PlantPoint, SloshMass, TvcEngine
from .trajectory import Trajectory6

_RIGID = ("mass", "iyy", "ixx", "x_cg", "thrust", "q", "speed", "mach", "cn_alpha", "c_a",
          "x_cp", "damp", "mdot", "iyy_rate", "a_axial", "roll_rate", "gamma", "gravity",
          "tvc_thrust")


CP_AT_HINGE_M = 1e-6  #: a CP this close to the hinge is moved 1 m forward (``_mode``)

def effects_for(scenario: Scenario) -> Effects:
    """The analytic effects that mirror the scenario's 6-DoF blocks."""
    b = scenario.gnc.sixdof.blocks
    flex = scenario.vehicle.flexibility
    bending = b.bending and bool(flex.bending)
    return Effects(bending=bending, slosh=b.slosh and bool(flex.slosh), tail_wags_dog=
                   b.tail_wags_dog and b.actuator, jet_damping=b.jet_damping, sensor=bending,
                   actuator=b.actuator, aero_damping=b.rate_alpha)


def _plant_function(scn: Scenario, i: int) -> ca.Function:
    """(t, x, p) -> the rigid coefficients (``_RIGID``), then 4 per tank, 7 per mode."""
    from engine.dynamics.bending import mode_data
    from engine.dynamics.sixdof import (
        centre_of_pressure,
        damping_moment,
        sixdof_eval,
        sixdof_layout,
    )
    from engine.dynamics.slosh import slosh_frequency, tank_data
    from engine.vehicle.aerodynamics import coefficients, outer_scales
    from engine.vehicle.mass_properties import vehicle_mass_state
    from engine.vehicle.model import N_KINEMATIC, VehicleModel

    model, lay = VehicleModel(scn), sixdof_layout(scn)
    ph, L = model.phase(i), model.layout
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", lay.size), ca.SX.sym("p", L.size)
    ev = sixdof_eval(scn, model, lay, i, t, x, ca.DM.zeros(3), p)
    fr, x3 = ev.fr, x[0:lay.n3]
    ms = vehicle_mass_state(model, ph, x3, p)
    mdot = -fr.xdot[N_KINEMATIC:]
    iyy_rate = ca.jacobian(ms.iyy, x3[N_KINEMATIC:]) @ (-mdot)
    speed = ca.norm_2(fr.v_air_I)
    zero = ca.SX(0)
    if ph.aero is not None:
        scales = p[L.g("ca_scale")], p[L.g("cn_scale")]
        c_a, cna = coefficients(ph.aero, fr.mach, zero, ca.SX(1), zero, "auto", *scales)
        s_a, s_n = outer_scales(ph.aero, *scales)
        c_a, cna = c_a * s_a, cna * s_n
        x_cp = centre_of_pressure(scn, ph.aero, fr.mach)
        damp = damping_moment(ph.aero, fr.mach, fr.q, speed, ca.DM([0, 1, 0]),
                              scn.gnc.sixdof.blocks.aero_damping)[1]
        area = ph.aero.reference_area_m2
    else:
        c_a = cna = damp = zero
        x_cp, area = ms.x_cg, 0.0
    r, v = x3[0:3], x3[3:6]
    if scn.environment.planet.flat:  # up is z (``engine.environment.flat``)
        gamma = ca.asin(v[2] / (ca.norm_2(v) + 1e-9))
    else:
        gamma = ca.asin(ca.dot(r, v) / (ca.norm_2(r) * ca.norm_2(v) + 1e-9))
    vals = [ms.mass, ms.iyy, ms.ixx, ms.x_cg, fr.thrust, fr.q, speed, fr.mach, cna, c_a * area,
            x_cp, damp, ca.sum1(mdot), iyy_rate, ev.a_ng_B[0], x[lay.omega][0], gamma,
            ca.norm_2(fr.gravity_I), _tvc_thrust(model, ph, fr)]
    for s, tank in enumerate(scn.vehicle.flexibility.slosh[:lay.n_slosh]):
        k = model.index(tank.element)
        prop = ca.fmax(x3[N_KINEMATIC + k], 0) if k in ph.attached else zero
        full = max(model.elements[k].propellant_mass_kg * model.elements[k].count, 1e-9)
        fill = prop / full
        accel = ev.a_ng_B[0] if tank.model == "vertical" else ca.norm_2(x[lay.surface(s)])
        data = tank_data(tank, fill)
        vals += [data["mass_fraction"] * prop, data["station_m"],
                 2 * math.pi * slosh_frequency(tank, fill, accel, data), data["damping"]]
    for mode in scn.vehicle.flexibility.bending[:lay.n_modes]:
        md = mode_data(mode, t)
        vals += [md.omega, md.zeta, md.mass, md.shape_engine, md.slope_engine, md.shape_cp,
                 md.slope_sensor]
    return ca.Function(f"plant_{i}", [t, x, p], [ca.vertcat(*vals)])


def _tvc_thrust(model, ph, fr):
    """Thrust of the gimballed engine sets (``engine.dynamics.tvc``)."""
    from engine.dynamics.tvc import phase_tvc

    tvc = phase_tvc(model, ph)
    sets = tvc.sets if tvc is not None else ()
    return sum((s.thrust(fr.thrust_by_element[s.element]) for s in sets), ca.SX(0))


class PointBuilder:
    """Builds PlantPoints from a trajectory; one CasADi function per phase, made on demand."""

    def __init__(self, traj: Trajectory6):
        self.traj = traj
        self._functions: dict[int, ca.Function] = {}

    def values(self, k: int) -> np.ndarray:
        i = int(self.traj.phase[k])
        if i not in self._functions:
            self._functions[i] = _plant_function(self.traj.scenario, i)
        f = self._functions[i]
        return np.array(f(self.traj.time_s[k], self.traj.x[k], self.traj.p_at(k))).ravel()

    def point(self, k: int) -> PlantPoint:
        """The PlantPoint at sample k (see the module docstring for the mapping)."""
        from engine.dynamics.tvc import phase_tvc
        from engine.vehicle.model import VehicleModel

        scn, traj = self.traj.scenario, self.traj
        vals = self.values(k)
        r = {n: float(v) for n, v in zip(_RIGID, vals[:len(_RIGID)], strict=True)}
        model = VehicleModel(scn)
        tvc = phase_tvc(model, model.phase(int(traj.phase[k])))
        blocks = scn.gnc.sixdof.blocks
        hinge = tvc.hinge_m if tvc is not None else r["x_cg"]
        rate_damping = r["damp"] - (r["iyy_rate"] if blocks.inertia_rate else 0.0)
        pt = PlantPoint(
            time_s=float(traj.time_s[k]), mass_kg=r["mass"], pitch_inertia_kg_m2=r["iyy"],
            yaw_inertia_kg_m2=r["iyy"], cg_station_m=r["x_cg"], thrust_n=r["thrust"],
            hinge_station_m=hinge, dynamic_pressure_pa=r["q"], speed_m_s=max(r["speed"], 1e-3),
            reference_area_m2=1.0, cn_alpha_per_rad=r["cn_alpha"] * _area(scn, model, traj, k),
            cp_station_m=r["x_cp"], axial_force_n=r["q"] * r["c_a"],
            pitch_damping_n_m_s=rate_damping, roll_inertia_kg_m2=r["ixx"],
            roll_rate_rad_s=r["roll_rate"], axial_acceleration_m_s2=r["a_axial"],
            flight_path_angle_rad=r["gamma"], gravity_m_s2=r["gravity"],
            mass_flow_kg_s=max(r["mdot"], 0.0),
            tvc_thrust_n=min(r["tvc_thrust"], r["thrust"]),
            actuator=Actuator(scn.gnc.actuator.natural_frequency_rad_s, scn.gnc.actuator.damping),
        )
        if tvc is not None:
            n = tvc.n_engines
            se, ie = tvc.first_moment_kg_m / n, tvc.inertia_kg_m2 / n
            mass_e = se * se / ie if se > 0 and ie > 0 else 1.0  # only S_e, I_e enter
            engine = TvcEngine(mass_e, se, max(ie, se * se / mass_e), n)
            pt = replace(pt, engine=engine, nozzle_exit_station_m=tvc.nozzle_exit_m)
        return self._flexible(pt, vals[len(_RIGID):], hinge)

    def _flexible(self, pt: PlantPoint, rest: np.ndarray, hinge: float) -> PlantPoint:
        from engine.dynamics.sixdof import sixdof_layout  # layout: 4 per tank, 7 per mode

        lay = sixdof_layout(self.traj.scenario)
        tanks = rest[:4 * lay.n_slosh].reshape(-1, 4)
        modes = rest[4 * lay.n_slosh:].reshape(-1, 7)
        slosh = tuple(SloshMass(float(m), float(st), max(float(w), 1e-6),
                                min(max(float(z), 0.0), 0.99), tank_index=j)
                      for j, (m, st, w, z) in enumerate(tanks) if m > 1e-9)
        x_cp = pt.cp_station_m if abs(pt.cp_station_m - hinge) > CP_AT_HINGE_M else hinge - 1.0
        sensor = 0.5 * (x_cp + hinge)
        bending = tuple(_mode(row, x_cp, sensor, hinge) for row in modes)
        return replace(pt, slosh=slosh, bending=bending, sensor_station_m=sensor)


def _area(scn, model, traj, k) -> float:
    aero = model.phase(int(traj.phase[k])).aero
    return aero.reference_area_m2 if aero is not None else 0.0


def _mode(row: np.ndarray, x_cp: float, x_sensor: float, x_hinge: float) -> BendingMode:
    """Three-station table (module docstring), held constant out to the nose and 5 m aft of
    the aftmost station so every station the model asks for (slosh tanks) lies inside it.

    The table holds the 6-DoF's values at their own stations whatever their order: shape
    and slope at the hinge, shape at the CP, slope at the sensor (the shape at the sensor
    interpolated and the slope at the CP extrapolated, linearly in station). An upper stage
    can have its CP aft of the hinge; a table that then put the hinge's shape elsewhere gave
    the engine the wrong modal force (the mode's loop gain of the wrong sign). The three
    stations must differ (``PointBuilder`` moves a CP at the hinge 1 m forward)."""
    omega, zeta, mass, phi_e, sig_e, phi_cp, sig_s = (float(v) for v in row)
    if not (x_cp < x_sensor < x_hinge or x_hinge < x_sensor < x_cp):
        raise ValueError(f"bending: the sensor station {x_sensor} m must lie between the CP "
                         f"({x_cp} m) and the hinge ({x_hinge} m)")
    xs = np.array([x_cp, x_sensor, x_hinge])
    frac = (xs[1] - xs[0]) / (xs[2] - xs[0])
    phi = np.array([phi_cp, phi_cp + frac * (phi_e - phi_cp), phi_e])
    sigma = np.array([sig_s - (sig_e - sig_s) * (xs[1] - xs[0]) / (xs[2] - xs[1]), sig_s, sig_e])
    order = np.argsort(xs)
    xs, phi, sigma = xs[order].tolist(), phi[order].tolist(), sigma[order].tolist()
    lo, hi = min(0.0, xs[0] - 1.0), xs[2] + 5.0
    return BendingMode(omega, min(max(zeta, 0.0), 0.99), mass, (lo, *xs, hi),
                       (phi[0], *phi, phi[-1]), (sigma[0], *sigma, sigma[-1]))


def _filter(f) -> DiscreteFilter | None:
    """Spec filter (powers of z^-1) -> analytic filter (descending powers of z)."""
    if f is None:
        return None
    n = max(len(f.num), len(f.den))
    num = list(f.num) + [0.0] * (n - len(f.num))
    den = list(f.den) + [0.0] * (n - len(f.den))
    return DiscreteFilter(tuple(num), tuple(den))


def _gain(values, gains, t: float, q: float) -> float:
    if values is None:
        return 0.0
    if gains.schedule == "constant":
        return float(values[0])
    s = t if gains.schedule == "time" else q
    return float(np.interp(s, gains.x, values))


def autopilot_point(scenario: Scenario, time_s: float, dynamic_pressure_pa: float,
                    sample_time_s: float | None = None) -> AutopilotPoint:
    """The autopilot of ``scenario.gnc.autopilot`` at one point (gains from their schedules).

    Sign: the 6-DoF law ``u = kp e + ki int(e) - kd rate`` with e the attitude error (minus
    the attitude) and u the 6-DoF deflection, which is minus the analytic deflection, is the
    analytic law ``delta = kp theta + kd theta'`` with the same positive gains. The 6-DoF
    integral uses the errors before the current sample (1/(z-1)); the analytic one includes
    it (z/(z-1)): an O(Ts) difference on ki only.

    The latency ``gnc.autopilot.delay_s`` is that of the burning phases' autopilot rate; at
    another ``sample_time_s`` (a coast's rate) the point has none, as the 6-DoF, which delays
    only the commands of its burning phases (``engine.gnc.autopilot``).
    """
    ap = scenario.gnc.autopilot

    def axis(g) -> AxisAutopilot:
        gains = AxisGains(_gain(g.kp, g, time_s, dynamic_pressure_pa),
                          _gain(g.kd, g, time_s, dynamic_pressure_pa),
                          _gain(g.ki, g, time_s, dynamic_pressure_pa))
        return AxisAutopilot(gains, _filter(g.rate_filter), _filter(g.bending_filter))

    dt = 1.0 / ap.rate_hz if sample_time_s is None else sample_time_s
    delay = ap.delay_s if sample_time_s is None else 0.0
    return AutopilotPoint(dt, axis(ap.pitch), axis(ap.yaw), delay)


def poi_indices(traj: Trajectory6, times: Sequence[float] | None = None, step_s: float = 5.0,
                events: bool = False, burning_only: bool = True) -> list[int]:
    """Recorded samples nearest the points of interest: every ``step_s`` (or the given
    ``times``), plus the event times when ``events``; with ``burning_only`` only where a TVC
    engine burns. For checks on recorded samples; ``linearize`` takes exact times
    (``poi_requests`` and ``trajectory.states_at``), never the nearest sample."""
    from .poi import points_of_interest

    grid = list(points_of_interest(traj.time_s, step_s, times))
    if events:
        grid += [t for t in traj.event_times().values() if traj.time_s[0] <= t <= traj.time_s[-1]]
    out: list[int] = []
    for t in sorted(set(float(v) for v in grid)):
        k = traj.index_at(t)
        if burning_only and not gimballed_at(traj, k):
            continue
        if k not in out:
            out.append(k)
    return out


MIN_TIME_S = 0.5  #: no point before: on the pad the airspeed is ~0 and 1/V unbounded


def gimballed(scn: Scenario, i: int) -> bool:
    """Whether a gimballed (TVC) engine burns in phase i: the analytic model and the
    autopilot's margins exist only there."""
    from engine.dynamics.tvc import phase_tvc
    from engine.vehicle.model import VehicleModel

    model = VehicleModel(scn)
    return phase_tvc(model, model.phase(i)) is not None


def poi_requests(traj: Trajectory6, times: Sequence[float] | None = None,
                 step_s: float = 5.0, events: bool = True) -> tuple[list[tuple[float, int]],
                                                                     list[str]]:
    """The points of interest as exact ``(time_s, phase)`` and notes on what was left out.

    The grid runs every ``step_s`` from lift-off to the end of the last phase where a
    gimballed engine burns (or the given ``times``), plus, with ``events``, every event
    inside those phases. A time belongs to the gimballed phase with start <= t < end: at an
    event that ends one phase and starts the next, the point is the vehicle after it (the
    stage that ignites), never a stage at its burnout. Only the end of a gimballed burn that
    no gimballed phase follows (the last burn's end) is taken in the phase that ends there.
    A coast between two gimballed burns is linearized too when reaction control holds the
    attitude there (``gnc.rcs``): its loop is the autopilot on the RCS torque. Times in burns
    without a gimbal, or in coasts outside the gimballed flight, are left out with a note.
    """
    from .poi import points_of_interest

    spans = traj.spans()
    tvc = {i: sp for i, sp in spans.items() if gimballed(traj.scenario, i)}
    notes = [f"phase '{traj.scenario.mission.phases[i].name}' ({a:.1f}-{b:.1f} s) burns "
             "without a gimballed engine: not linearized (no TVC loop)"
             for i, (a, b) in spans.items()
             if i not in tvc and traj.scenario.mission.phases[i].burning and b > a]
    if not tvc:
        return [], notes + ["no phase with a gimballed engine burning: nothing to linearize"]
    t_end = max(b for _, b in tvc.values())
    tvc |= _coasts(traj, spans, tvc, t_end)
    span = [float(traj.time_s[0]), t_end if times is None else float(traj.time_s[-1])]
    grid = list(points_of_interest(span, step_s, times))
    if times is not None and len(grid) < len(set(times)):
        notes.append(f"{len(set(times)) - len(grid)} requested time(s) outside the flight "
                     "left out")
    if events:
        grid += [t for t in traj.event_times().values() if t <= t_end]
    out: list[tuple[float, int]] = []
    skipped = []
    for t in sorted(float(v) for v in grid):
        if t < MIN_TIME_S or (out and t - out[-1][0] < _SAME_S):
            continue
        at = _phase_of(t, tvc)
        if at is None:
            skipped.append(t)
        else:
            out.append(at)
    if skipped and times is not None:
        notes.append(f"{len(skipped)} requested time(s) outside the gimballed burns left out: "
                     + ", ".join(f"{t:.1f}" for t in skipped[:10]))
    return out, notes


def _coasts(traj: Trajectory6, spans, tvc, t_end: float) -> dict[int, tuple[float, float]]:
    """Coasts between the first and the last gimballed burn, where reaction control holds
    the attitude (``gnc.rcs``): they are linearized too (``is_coast``)."""
    if traj.scenario.gnc.rcs.torque_max_Nm <= 0:
        return {}
    t0 = min(a for a, _ in tvc.values())
    return {i: (a, b) for i, (a, b) in spans.items()
            if is_coast(traj.scenario, i) and a >= t0 and b <= t_end + _SAME_S and b > a}


def is_coast(scn: Scenario, i: int) -> bool:
    """Phase i burns nothing: the autopilot's commands drive the reaction control."""
    return not scn.mission.phases[i].burning


_SAME_S = 1e-6  #: times closer than this are one point (an event on the grid, a phase start)


def _phase_of(t: float, tvc: dict[int, tuple[float, float]]) -> tuple[float, int] | None:
    """(time, phase) of a point at t (``poi_requests``), the time moved onto the phase's
    start when it lies within ``_SAME_S`` before it; None outside the gimballed burns."""
    for i, (a, b) in tvc.items():
        if a - _SAME_S <= t < b - _SAME_S:
            return max(t, a), i
    for i, (a, b) in tvc.items():  # the end of a burn that no gimballed phase continues
        if abs(t - b) < _SAME_S and b > a and not any(abs(a2 - b) < _SAME_S
                                                      for a2, _ in tvc.values()):
            return min(t, b), i
    return None


def effects_at(effects: Effects, pt: PlantPoint) -> tuple[Effects, list[str]]:
    """The effects the point can have, and a note for each one that drops out there: slosh
    with no tank holding propellant, tail-wags-dog without a gimballed engine, bending
    without modes."""
    drop, notes = {}, []
    if effects.slosh and not pt.slosh:
        drop["slosh"] = False
        notes.append("slosh off: no tank with propellant in this configuration")
    if effects.tail_wags_dog and pt.engine is None:
        drop["tail_wags_dog"] = False
        notes.append("tail_wags_dog off: no gimballed engine")
    if effects.bending and not pt.bending:
        drop["bending"] = drop["sensor"] = False
        notes.append("bending off: no bending mode at this point")
    return (replace(effects, **drop) if drop else effects), notes


def gimballed_at(traj: Trajectory6, k: int) -> bool:
    """Whether recorded sample ``k`` flies a ``gimballed`` phase, past ``MIN_TIME_S``."""
    return gimballed(traj.scenario, int(traj.phase[k])) and traj.time_s[k] > MIN_TIME_S
