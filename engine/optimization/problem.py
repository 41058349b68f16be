"""Build the multi-phase optimal control problem of a scenario's ascent.

The phases up to injection (the end of the last powered phase) become OCP phases, flown by the
same CasADi dynamics as the simulator. Free quantities: the attitude history of phases with
free control, kick angles, durations not fixed by the mission, the payload mass and the launch
azimuth. Scaling is canonical (planet radius, circular speed, sqrt(R^3/mu), element masses).
The initial guess is a simulation of the scenario's own program.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from engine.gnc.attitude_laws import kick_onset_s, kick_rate_to_reach
from engine.results import SimulationResult
from engine.simulation.channels import NAMES
from engine.simulation.phase_functions import channels_function, controlled_rhs_function
from engine.simulation.run import Simulator
from engine.simulation.start_point import StartPoint, start_point
from engine.spec import Scenario
from engine.spec.optimization import Optimization, PhaseFreedom
from engine.vehicle.model import N_KINEMATIC, VehicleModel

from . import air
from .endings import phase_ending, single_channel, solid_burnout
from .mesh import kick_kinks, phase_mesh, thrust_kinks
from .ocp import OCP, FreeParameter, Guess, PathConstraint, Phase
from .pad import release_start, without_pad
from .screening import SCREEN_FRACTION, Screened, screen
from .targets import objective, terminal_constraints


@dataclass
class LauncherProblem:
    """The OCP of a scenario with what is needed to read its solution back."""

    scenario: Scenario
    ocp: OCP
    phase_index: list[int]
    controlled: list[bool]
    channels: list[ca.Function]
    kick_slot: dict[int, int]
    guess: SimulationResult
    n_layout: int
    notes: list[str] = field(default_factory=list)
    screened: list[Screened] = field(default_factory=list)
    elapsed0: float = 0.0  # how long the first phase has run at the OCP's start (``pad``)


def injection_phase(scn: Scenario) -> int:
    powered = [i for i, ph in enumerate(scn.mission.phases) if ph.burning]
    if not powered:
        raise ValueError("mission.phases: nothing burns, so there is nothing to optimize")
    return powered[-1]


def _freedom(opt: Optimization, name: str) -> PhaseFreedom:
    return next((f for f in opt.phases if f.phase == name), PhaseFreedom(phase=name))


def _is_controlled(scn: Scenario, i: int, fr: PhaseFreedom) -> bool:
    law = scn.mission.phases[i].attitude.law
    if fr.control is not None:
        return fr.control == "attitude" and law != "coast"
    return law == "table"


def _scales(scn: Scenario, model: VehicleModel) -> tuple[np.ndarray, float]:
    pl = scn.environment.planet
    R, mu = pl.equatorial_radius_m, pl.mu_m3_s2
    V = math.sqrt(mu / R)
    prop = np.maximum(model.initial_propellant(), 1.0)
    return np.concatenate([np.full(3, R), np.full(3, V), [V], prop]), math.sqrt(R**3 / mu)


def _guess(res: SimulationResult, i: int, controlled: bool, azimuth: float) -> Guess:
    sel = res.phase_index == i
    t, x = res.time_s[sel], res.states[sel]
    if not controlled:
        return Guess(t, x, np.zeros((len(t), 0)))
    pitch = np.radians(res.channel("pitch_deg")[sel])
    yaw = np.radians(res.channel("yaw_deg")[sel])
    yaw = azimuth + np.angle(np.exp(1j * (yaw - azimuth)))
    return Guess(t, x, np.column_stack([pitch, yaw]))


def _path(scn: Scenario, opt: Optimization, ch, i: int) -> list[tuple[PathConstraint, str]]:
    """The path constraints of mission phase i, each with the channel it bounds (their
    functions are built when first used: a screened-out one never is)."""
    limits = [("q_Pa", opt.path.max_q_Pa, "max_q", 1e4), ("qalpha_Pa_deg", opt.path.max_qalpha_Pa_deg,
               "max_qalpha", 1e5), ("n_axial_g", opt.path.max_axial_g, "max_axial_g", 1.0)]
    out = []
    for chan, bound, name, scale in limits:
        if bound is not None:
            out.append((PathConstraint(name, _Lazy(lambda n=name, c=chan: single_channel(ch, n, c)),
                                       np.array([-np.inf]), np.array([bound]),
                                       np.array([scale])), chan))
    if opt.path.min_altitude_m is not None and i > 0:
        fn = _Lazy(lambda: single_channel(ch, "min_alt", "alt_m"))
        out.append((PathConstraint("min_altitude", fn, np.array([opt.path.min_altitude_m]),
                                   np.array([np.inf]), np.array([1e4])), "alt_m"))
    return out


def _no_aero_path(scn: Scenario, opt: Optimization, ch, i: int) -> list[PathConstraint]:
    """q <= optimization.path.max_q_no_aero_Pa in a phase flown without aerodynamics (``air``),
    imposed as ln(q / limit) <= 0 (``air.log_q_function``, ``air.LOG_Q_SCALE``)."""
    if air.has_aero(scn, i):
        return []
    return [PathConstraint("max_q_no_aero",
                           _Lazy(lambda: air.log_q_function(ch, opt.path.max_q_no_aero_Pa)),
                           np.array([-np.inf]), np.array([0.0]), np.array([air.LOG_Q_SCALE]))]


def _phase_params_hook(scn: Scenario, model: VehicleModel, phase_index, hold, kick_slot,
                       start: StartPoint | None = None):
    """p of each OCP phase: throttle, start time, held axis, kick, ignition times; the first
    phase's start and ignition times those of ``start`` when the flight starts from
    ``mission.start`` (``engine.simulation.start_point``)."""
    L = model.layout
    first_burn: dict[int, int] = {}
    for j, mi in enumerate(phase_index):
        for k in model.phase(mi).burning:
            first_burn.setdefault(k, j)
    fixed = {} if start is None else start.ignition
    armed = _event_failures(scn, phase_index)

    def hook(j: int, p_ext: ca.MX, starts: list) -> ca.MX:
        mi = phase_index[j]
        ph = scn.mission.phases[mi]
        p = p_ext[: L.size]
        p[L.ph("throttle")] = ph.throttle
        p[L.ph("t_start_s")] = starts[j] if start is None or j else start.t_phase_start
        for c, name in enumerate(("hold_x", "hold_y", "hold_z")):
            p[L.ph(name)] = hold[j][c]
        if ph.attitude.law == "kick":
            kick = p_ext[kick_slot[mi]] if mi in kick_slot else math.radians(ph.attitude.kick_deg)
            p[L.ph("kick_rad")] = _kick_cap(ph, kick, mi in kick_slot)
            p[L.ph("kick_rate_rad_s")] = _kick_rate(ph, kick, mi in kick_slot)
        for k, jb in first_burn.items():
            if jb <= j:
                p[L.e(k, "t_ignition_s")] = fixed[k] if k in fixed else starts[jb]
        for f, jb in armed.items():
            if jb <= j:
                p[L.f(f, "t_s")] = starts[jb]
        return p

    return hook


def _event_failures(scn: Scenario, phase_index) -> dict[int, int]:
    """Failure index -> the OCP phase whose start is its time: an event failure fails at the
    start of the phase after its event (``engine.vehicle.failures``), as in the simulator."""
    ends = {ph.event.name: i for i, ph in enumerate(scn.mission.phases) if ph.event}
    return {f: list(phase_index).index(ends[x.at.event] + 1)
            for f, x in enumerate(scn.mission.failures)
            if x.at.event is not None and ends[x.at.event] + 1 in list(phase_index)}


def _hold_axes(res: SimulationResult, phase_index: list[int]) -> list[np.ndarray]:
    cols = [NAMES.index(c) for c in ("b_I_x", "b_I_y", "b_I_z")]
    out = []
    for mi in phase_index:
        prev = np.nonzero(res.phase_index == mi - 1)[0]
        out.append(res.outputs[prev[-1], cols] if mi > 0 and len(prev) else np.array([1.0, 0, 0]))
    return out


def _state_lower_bounds(model: VehicleModel, mi: int) -> np.ndarray:
    """Propellant >= 0 for burning elements only, with a small margin so that a burnout
    equality (propellant = 0) is not also an active bound (a degenerate pair for IPOPT)."""
    lb = np.full(model.n_states, -np.inf)
    prop = model.initial_propellant()
    for k in model.phase(mi).burning:
        lb[N_KINEMATIC + k] = -1e-6 * max(prop[k], 1.0)
    return lb


def _kick_rate(ph, kick, free: bool):
    """A free kick in a time-ended phase pitches over at the rate that reaches the kick angle
    exactly at the phase end (``attitude_laws.kick_rate_to_reach``), so the law stays smooth in
    the kick angle."""
    if free and getattr(ph.end.condition, "kind", None) == "time":
        return kick_rate_to_reach(kick, ph.end.condition.value, kick_onset_s(ph))
    return math.radians(ph.attitude.rate_deg_s)


def _kick_cap(ph, kick, free: bool):
    """The kick angle of the law. A free kick in a time-ended phase reaches its angle exactly at
    the phase end (``_kick_rate``). With a rate that steps (onset 0) the law is
    min(rate * tau, cap), whose kink sat on the last collocation node: IPOPT's dual
    infeasibility stalled there (5.8e-5) until the step computation failed (two-stage at
    degree 4); its cap is then set beyond reach, the law being the same on the phase. With an
    onset the rate falls smoothly to 0 at the phase end, and the cap is the angle itself."""
    if free and getattr(ph.end.condition, "kind", None) == "time" and kick_onset_s(ph) <= 0:
        return 2 * kick
    return kick


def _kick_limit(mph, guess: SimulationResult, mi: int) -> float:
    """Upper bound of a free kick: 45 deg, or the angle reached at the law's rate over the
    phase's duration (less its onset) when the phase does not end by time (the law holds the
    kick angle once reached)."""
    if getattr(mph.end.condition, "kind", None) == "time":
        return math.radians(45)
    sel = guess.time_s[guess.phase_index == mi]
    T = float(sel[-1] - sel[0]) if len(sel) else 0.0
    cap = math.radians(mph.attitude.rate_deg_s) * (T - kick_onset_s(mph))
    return min(math.radians(45), cap) if cap > 0 else math.radians(45)


def build_problem(scn: Scenario, guess: SimulationResult | None = None,
                  screen_paths: bool = True) -> LauncherProblem:
    """The OCP of ``scn.optimization`` (defaults apply when the section is absent). With
    ``screen_paths``, path constraints the guess keeps far inside are left out (``screening``)."""
    opt = scn.optimization or Optimization()
    if not opt.terminal and scn.mission.target_orbit is None:
        raise ValueError("mission.target_orbit: required to optimize (or give "
                         "optimization.terminal targets)")
    model = VehicleModel(scn)
    L = model.layout
    guess = guess if guess is not None else Simulator(scn, compiled=False, guidance=False).run()
    if guess.status != "completed":
        raise ValueError(f"mission: the nominal program does not complete ({guess.status}); "
                         "the initial guess needs a trajectory through every phase")
    air.check_nominal(scn, guess)
    inj = injection_phase(scn)
    # from mission.start: the phases from the one it starts in, its state fixed; held on
    # the pad, from the release (``pad``)
    start = start_point(scn, guess.params)
    released = release_start(scn, model, guess) if start is None else None
    start = start or released
    scn_ocp = scn if released is None else without_pad(scn)  # free past the start
    phase_index = list(range(0 if start is None else start.phase, inj + 1))
    x_scale, t_scale = _scales(scn, model)
    p_nom = guess.params.copy()
    free, kick_slot, extra = [], {}, []
    phases, controlled, chans, boundary, screened = [], [], [], [], []
    for j, mi in enumerate(phase_index):
        mph = scn.mission.phases[mi]
        fr = _freedom(opt, mph.name)
        if mph.attitude.law == "kick" and fr.free_kick:
            kick_slot[mi] = L.size + len(extra)
            ub = _kick_limit(mph, guess, mi)
            extra.append(min(math.radians(mph.attitude.kick_deg), ub))
            free.append(FreeParameter(f"{mph.name}.kick_rad", kick_slot[mi], math.radians(0.05),
                                      ub, extra[-1], 0.1))
        phase, ch, ctrl, cons, left_out = _ocp_phase(scn_ocp, model, opt, fr, guess, mi, j,
                                                     mi == inj, screen_paths, start)
        phases.append(phase)
        controlled.append(ctrl)
        chans.append(ch)
        boundary += cons
        screened += left_out
    p_ext = np.concatenate([p_nom, extra])
    free += _global_free(scn, opt, model)
    boundary += terminal_constraints(scn, opt, model, chans[-1], len(phases) - 1)
    obj, obj_scale = objective(scn, opt, model)
    hold = _hold_axes(guess, phase_index)
    if start is not None and start.hold_axis_I is not None:
        hold[0] = start.hold_axis_I
    x0, t0 = ((released.x, released.t) if released is not None
              else (guess.states[0], float(guess.time_s[0])))
    ocp = OCP(phases=phases, x_scale=x_scale, t_scale=t_scale, p_nominal=p_ext, objective=obj,
              objective_scale=obj_scale, free=free, x_initial=x0, t_initial=t0,
              boundary=boundary,
              phase_params=_phase_params_hook(scn, model, phase_index, hold, kick_slot, start))
    return LauncherProblem(scn, ocp, phase_index, controlled, chans, kick_slot, guess, L.size,
                           notes=_guess_notes(guess, set(phase_index), scn), screened=screened,
                           elapsed0=0.0 if start is None else start.t - start.t_phase_start)


def _guess_notes(guess: SimulationResult, phases: set[int], scn: Scenario) -> list[str]:
    """What makes the initial guess a poor one: a phase that its back-up timer ended, so its
    end condition, which the optimum must meet, does not hold along the guess."""
    names = {scn.mission.phases[i].name for i in phases}
    return [f"initial guess: '{e['phase']}' ended on its back-up timer at {e['time_s']:.1f} s, "
            "before its end condition held; the optimizer has to find a program that meets it, "
            "which takes more iterations (a nominal program that meets it is a better guess)"
            for e in guess.events
            if e.get("kind") == "phase_end" and e.get("reason") == "back-up timer"
            and e["phase"] in names]


def _ocp_phase(scn: Scenario, model: VehicleModel, opt: Optimization, fr: PhaseFreedom,
               guess: SimulationResult, mi: int, j: int, injection: bool, screen_paths: bool,
               start: StartPoint | None = None):
    """OCP phase j of mission phase mi: (Phase, channels function, controlled, end-point
    constraints, screened path limits). The first phase starts at ``start`` when given (its
    guess from there on)."""
    mph = scn.mission.phases[mi]
    az = math.radians(scn.mission.launch_azimuth_deg)
    ctrl = _is_controlled(scn, mi, fr)
    f = controlled_rhs_function(scn, model, mi, ctrl)
    ch = _Lazy(lambda: channels_function(scn, model, mi, ctrl))
    g = _guess(guess, mi, ctrl, az)
    elapsed = 0.0
    if j == 0 and start is not None:
        elapsed = start.t - start.t_phase_start
        keep = g.t >= start.t - 1e-9 * max(1.0, abs(start.t))
        g = Guess(g.t[keep], g.x[keep], g.u[keep])
    bounds, cons = phase_ending(scn, model, opt, fr, mi, j, injection, g, ch, elapsed)
    sel = guess.phase_index == mi
    if fr.intervals:
        mesh = np.linspace(0.0, 1.0, fr.intervals + 1)
    else:
        mesh = phase_mesh(opt.transcription, float(g.t[0]), float(g.t[-1]), bool(mph.burning),
                          float(np.max(guess.channel("q_Pa")[sel])),
                          thrust_kinks(scn, guess, mi) + kick_kinks(scn, guess, mi, fr.free_kick),
                          opt.transcription.intervals if ctrl else 2)
    rate = None
    if ctrl and fr.pitch_rate_max_deg_s:
        rate = np.full(2, math.radians(fr.pitch_rate_max_deg_s))
    u_lb = np.array([-math.pi / 2, az - math.pi]) if ctrl else np.zeros(0)
    u_ub = np.array([math.pi / 2, az + math.pi]) if ctrl else np.zeros(0)
    path, left_out = screen(_path(scn, opt, ch, mi),
                            (lambda c: guess.channel(c)[sel]) if screen_paths else None, j)
    no_aero = _no_aero_path(scn, opt, ch, mi)
    limit = opt.path.max_q_no_aero_Pa
    if no_aero and screen_paths and float(np.max(guess.channel("q_Pa")[sel])) < SCREEN_FRACTION * limit:
        left_out.append(Screened(j, "max_q_no_aero", "q_Pa", limit))
    else:
        path += no_aero
    phase = Phase(mph.name, f, len(mesh) - 1, bounds, g, _state_lower_bounds(model, mi),
                  np.full(model.n_states, np.inf), u_lb, u_ub, np.ones(2 if ctrl else 0), rate,
                  path, mesh, ctrl and _thrust_ends_at_zero(model, mph))
    return phase, ch, ctrl, cons, left_out


def _thrust_ends_at_zero(model: VehicleModel, mph) -> bool:
    """The phase ends at the burnout of a solid motor whose table ends at zero thrust: steering
    at its last instant moves nothing (a free last control is a direction IPOPT wanders along
    for nothing)."""
    c = mph.end.condition
    if not solid_burnout(model, c):
        return False
    return model.elements[model.index(c.element)].solid_motor.thrust_vac_N[-1] == 0


class _Lazy:
    """A CasADi function built on first use: most phases' channels are never read (their end
    conditions are times or burnouts, and no path limit applies), and each costs a build of
    the phase's closed-loop model."""

    def __init__(self, build):
        self._build, self._fn = build, None

    @property
    def function(self) -> ca.Function:
        if self._fn is None:
            self._fn = self._build()
        return self._fn

    def __call__(self, *args):
        return self.function(*args)

    def __getattr__(self, name):
        return getattr(self.function, name)


def _global_free(scn: Scenario, opt: Optimization, model: VehicleModel) -> list[FreeParameter]:
    """The launch azimuth and the payload mass, when free."""
    L, out = model.layout, []
    az = math.radians(scn.mission.launch_azimuth_deg)
    if opt.free_launch_azimuth:
        out.append(FreeParameter("launch_azimuth_rad", L.g("launch_azimuth_rad"), az - 0.5,
                                 az + 0.5, az, 0.1))
    if opt.objective == "max_payload":
        k = model.index(opt.payload_element)
        m = scn.vehicle.elements[k].dry_mass_kg
        out.append(FreeParameter("payload_mass_kg", L.e(k, "dry_mass_kg"), opt.payload_min_kg,
                                 opt.payload_max_kg, m, max(m, 1.0)))
    return out
