"""The first phase's pad segments: held on the pad until release, then on the rail until exit.

Phase 0 is flown in up to three integrations, each ending exactly on its event (the
right-hand side switches there, ``engine.dynamics.pad``, and a Runge-Kutta step across the
switch is only first-order): held until the release (found as the first root of the release
margin for "thrust_exceeds_weight", at ``time_s`` for "time"), then on the rail until the
travel reaches the rail's length, then free until the phase's own end. The phase's end
condition is armed from the phase's start (ignition), as if it were one run, and it cannot
end the phase before the vehicle is free.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.dynamics.pad import RELEASE_PENDING_S, rail_axis_E, rail_length, site_E
from engine.spec import Scenario
from engine.spec.mission import Condition

from .brent import brentq
from .fastcall import FastCall
from .integrate import PhaseFunctions, PhaseIntegrator, Tolerances
from .limits import SimulationError, StepBudget, phase_path, phase_stop

_LEAF = Condition(kind="time", value=0.0)  # the segments' one leaf (its kind is unused)


@dataclass
class PadRun:
    """What the pad segments flew: samples, and the state where the vehicle is free."""

    t: float
    x: np.ndarray
    release_s: float
    exit_s: float | None = None
    exit_speed_m_s: float | None = None
    samples_t: list[float] = field(default_factory=list)
    samples_x: list[np.ndarray] = field(default_factory=list)
    steps: int = 0
    rejected: int = 0


def fly_pad(scn: Scenario, step: FastCall, release: FastCall, exit_: FastCall,
            p: np.ndarray, i_release: int, tol: Tolerances, t0: float, x0: np.ndarray,
            t_stop: float, kinks, should_cancel, budget: StepBudget, rail: bool = True
            ) -> PadRun:
    """Fly the pad segments from ignition (t0, x0); p's release entry ``i_release`` receives
    the release time. ``release`` and ``exit_`` are the phase's ``pad_function`` pair."""
    hold = scn.mission.launch_site.hold_down
    out = PadRun(t0, np.array(x0, dtype=float), t0)
    if hold is not None:
        t_release = float(p[i_release])  # release "time": time_s, or its dispersed value
        p[i_release] = RELEASE_PENDING_S
        if hold.release == "time":
            _segment(out, step, release, p, tol, min(t_release, t_stop), kinks, should_cancel,
                     budget, event=False)
        elif _value(release, p, out.t, out.x) < 0:
            _segment(out, step, release, p, tol, t_stop, kinks, should_cancel, budget)
        if out.t >= t_stop - 1e-12:
            raise SimulationError(
                f"mission.launch_site.hold_down: the vehicle is still held at t = {out.t:.6g} "
                "s, the end of the first phase (its thrust never exceeds its weight)")
        out.release_s = out.t
    p[i_release] = out.release_s
    if rail and rail_length(scn) > 0:
        _segment(out, step, exit_, p, tol, t_stop, kinks, should_cancel, budget)
        if out.t >= t_stop - 1e-12:
            raise SimulationError(f"mission.launch_site.rail: the vehicle is still on the "
                                  f"rail at t = {out.t:.6g} s, the end of the first phase")
        exit_.args[0][0] = out.t
        exit_.args[1][:] = out.x
        exit_()
        out.exit_s, out.exit_speed_m_s = out.t, float(exit_.res[0][3])
    return out


def _value(fn: FastCall, p: np.ndarray, t: float, x: np.ndarray) -> float:
    fn.args[0][0] = t
    fn.args[1][:] = x
    fn.args[2][:] = p
    fn()
    return float(fn.res[0][0])


def _segment(out: PadRun, step: FastCall, cond: FastCall, p: np.ndarray, tol: Tolerances,
             t_max: float, kinks, should_cancel, budget, event: bool = True) -> None:
    """Integrate from out's state until cond's value turns >= 0 (or t_max without
    ``event``); out moves to the segment's end."""
    fn = PhaseFunctions(step, cond, _LEAF, 1)
    t_from = out.t
    integ = PhaseIntegrator(fn, p.copy(), tol, armable=[event, False, False, False])
    run = integ.run(out.t, out.x, t_max, 0.05, should_cancel, kinks, budget=budget)
    out.samples_t += run.samples_t
    out.samples_x += run.samples_x
    out.steps += run.steps
    out.rejected += run.rejected
    out.t, out.x = run.t_end, run.x_end
    if out.t > t_from and (not out.samples_t or out.samples_t[-1] < out.t):  # the event's row
        out.samples_t.append(out.t)
        out.samples_x.append(out.x.copy())


class ReleaseFinder:
    """The release time of a "thrust_exceeds_weight" hold-down from (p, x0), by the held
    segment alone (interpreted phase-0 functions, built on first use): the 6-DoF's, whose
    held vehicle is the 3-DoF's (the pad bears every moment; its TVC deflects no thrust while
    the autopilot is at rest on the pad's attitude)."""

    def __init__(self, scn: Scenario, tol: Tolerances):
        self.scn, self.tol, self._fns = scn, tol, None

    def __call__(self, p: np.ndarray, x0: np.ndarray) -> float:
        from engine.vehicle.model import VehicleModel

        from .kinks import thrust_kinks
        from .phase_functions import release_functions

        model = VehicleModel(self.scn)
        if self._fns is None:
            self._fns = tuple(FastCall(f) for f in release_functions(self.scn, model))
        step, rel = self._fns
        p = np.array(p, dtype=float)
        L = model.layout
        t_stop = phase_stop(self.scn, 0, 0.0)[0]
        budget = StepBudget(phase_path(self.scn, 0), 0.0, self.scn.simulation.max_steps_per_s, 0)
        run = fly_pad(self.scn, step, rel, rel, p, L.g("release_time_s"), self.tol, 0.0, x0,
                      t_stop, thrust_kinks(model, 0, p), None, budget, rail=False)
        return run.release_s


def rail_travel(scn: Scenario, p: np.ndarray, t: np.ndarray, x: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Travel s (m) and speed s' (m/s) along the rail at samples (t (N,), x (N, >= 6)), as
    ``engine.dynamics.pad.pad_state`` defines them."""
    from engine.vehicle.model import VehicleModel

    L = VehicleModel(scn).layout
    w = scn.environment.planet.rotation_rate_rad_s
    u_E = np.array(rail_axis_E(scn, p, L), dtype=float).ravel()
    site = np.array(site_E(scn, p, L), dtype=float).ravel()
    c, s = np.cos(w * t), np.sin(w * t)
    # r and v in E components of the rail's axes: u_I . y = u_E . (C_EI y)
    r, v = x[:, 0:3], x[:, 3:6]
    r_E = np.column_stack([c * r[:, 0] + s * r[:, 1], -s * r[:, 0] + c * r[:, 1], r[:, 2]])
    v_rel = v - np.cross([0.0, 0.0, w], r)
    v_E = np.column_stack([c * v_rel[:, 0] + s * v_rel[:, 1],
                           -s * v_rel[:, 0] + c * v_rel[:, 1], v_rel[:, 2]])
    return (r_E - site) @ u_E, v_E @ u_E


def pad_events(scn: Scenario, p: np.ndarray, t: np.ndarray, x: np.ndarray,
               phase: str) -> list[dict]:
    """Ignition, lift-off (the release) and rail exit of a recorded run whose integration did
    not locate them (the 6-DoF's fixed steps): the rail exit interpolated linearly in the
    travel between the two recorded samples around it, its speed likewise."""
    from engine.vehicle.model import VehicleModel

    L = VehicleModel(scn).layout
    out = [{"name": "ignition", "time_s": 0.0, "phase": phase, "kind": "ignition",
            "reason": ""},
           {"name": "lift-off", "time_s": float(p[L.g("release_time_s")]), "phase": phase,
            "kind": "liftoff", "reason": ""}]
    length = rail_length(scn)
    if length <= 0:
        return out
    s, s_dot = rail_travel(scn, p, t, x)
    past = np.nonzero(s >= length)[0]
    if not past.size or past[0] == 0:
        return out
    j = past[0]
    t_exit, v_exit = _hermite_crossing(t[j - 1:j + 1], s[j - 1:j + 1], s_dot[j - 1:j + 1], length)
    out.append({"name": "rail exit", "time_s": t_exit, "phase": phase, "kind": "rail_exit",
                "reason": "travel along the rail reaches its length (interpolated)",
                "speed_m_s": v_exit})
    return out


def _hermite_crossing(t, s, v, level: float) -> tuple[float, float]:
    """Where the cubic Hermite interpolant of (s, s') between two samples reaches ``level``:
    (time, speed). Its error is fourth order in the sample spacing (exact for a cubic s)."""
    h = t[1] - t[0]

    def basis(u: float) -> tuple[float, float]:
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        value = h00 * s[0] + h10 * h * v[0] + h01 * s[1] + h11 * h * v[1]
        d00, d10, d01, d11 = 6 * u**2 - 6 * u, 3 * u**2 - 4 * u + 1, -6 * u**2 + 6 * u, 3 * u**2 - 2 * u
        rate = (d00 * s[0] + d01 * s[1]) / h + d10 * v[0] + d11 * v[1]
        return value, rate

    u = brentq(lambda u: basis(u)[0] - level, 0.0, 1.0, xtol=1e-12)
    return float(t[0] + u * h), float(basis(u)[1])
