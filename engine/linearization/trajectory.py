"""A recorded 6-DoF trajectory for linearization: states, controller states, phase parameters.

``fly(scenario)`` runs the closed-loop 6-DoF simulation (``Simulator6``) and keeps, at every
output sample, the full state x (``engine.dynamics.sixdof_layout``), the controller state z,
the guidance command g and the phase, plus the parameter vector p of every phase (the
simulator sets the phase entries of p at each phase start and keeps them in
``BatchState.phase_p``). ``reference_command`` evaluates the
autopilot at a sample: the TVC command the reference vehicle holds over the next period.

``states_at`` gives the state at exact times (points of interest, events), never the nearest
sample: from the last sample of the phase at or before the time it flies the phase's own
control periods (the simulator's controller, then its RK4 steps with the command held, the
last step cut at the time), with the guidance command in force over that output interval.
The result is a ``Trajectory6`` of those points that also holds the command of the period
each point lies in (``u``), which the reference vehicle holds there.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from engine.spec import Scenario


@dataclass(frozen=True, eq=False)
class Trajectory6:
    """Samples of one 6-DoF trajectory (row k: time_s[k], phase[k], x[k], z[k], g[k])."""

    scenario: Scenario
    time_s: np.ndarray
    phase: np.ndarray
    x: np.ndarray
    z: np.ndarray
    g: np.ndarray
    params: dict[int, np.ndarray]  #: phase index -> p of that phase
    events: list[dict] = field(default_factory=list)
    result: object | None = None  #: the SimulationResult (channels, summary), if kept
    simulator: object | None = field(default=None, repr=False)
    u: np.ndarray | None = None  #: the TVC command held at each sample (None: evaluate it)

    def index_at(self, time_s: float) -> int:
        """The sample nearest ``time_s``; at a phase boundary (two samples at one time) the
        one of the phase that ends there."""
        k = int(np.argmin(np.abs(self.time_s - time_s)))
        while k > 0 and abs(self.time_s[k - 1] - self.time_s[k]) < 1e-9:
            k -= 1
        return k

    def p_at(self, k: int) -> np.ndarray:
        return self.params[int(self.phase[k])]

    def phase_span(self, i: int) -> tuple[float, float]:
        t = self.time_s[self.phase == i]
        return float(t.min()), float(t.max())

    def event_times(self) -> dict[str, float]:
        return {e["name"]: float(e["time_s"]) for e in self.events}

    def start_index(self, i: int) -> int:
        """The sample whose state starts phase i: the last sample of the phase before (the
        event that ends it), or the first sample of phase i for the first phase."""
        ks = np.nonzero(self.phase == i)[0]
        if not ks.size:
            raise ValueError(f"phase {i}: not flown")
        k = int(ks[0])
        return k - 1 if k > 0 and int(self.phase[k - 1]) != i else k

    def spans(self) -> dict[int, tuple[float, float]]:
        """Phase -> (start time, end time) of every flown phase."""
        return {int(i): (float(self.time_s[self.start_index(int(i))]),
                         float(self.time_s[self.phase == i].max()))
                for i in np.unique(self.phase)}


Progress = Callable[[float, str], None]


def fly(scenario: Scenario, *, compiled: bool | None = None, progress: Progress | None = None,
        should_cancel: Callable[[], bool] | None = None, keep_result: bool = True) -> Trajectory6:
    """Run the scenario's 6-DoF closed loop and record what the linearization needs."""
    from engine.simulation.sixdof.run import Simulator6

    sim = Simulator6(scenario, compiled=compiled)
    batch = sim.run_batch(sim.model.nominal_params()[:, None], record=True, progress=progress,
                          should_cancel=should_cancel)
    params = {int(i): np.asarray(v, float).copy() for i, v in batch.state.phase_p[0].items()}
    rec = batch.state.records[0]
    res = sim.result(batch, 0) if keep_result else None
    return Trajectory6(
        scenario=scenario,
        time_s=np.array([r[0] for r in rec], dtype=float),
        phase=np.array([r[4] for r in rec], dtype=int),
        x=np.array([r[1] for r in rec]), z=np.array([r[2] for r in rec]),
        g=np.array([r[3] for r in rec]), params=params,
        events=list(res.events) if res is not None else [], result=res, simulator=sim,
    )


def load_trajectory(scenario: Scenario, directory) -> Trajectory6:
    """A recorded 6-DoF run from its files (``states6.npz`` and ``summary.json`` that
    ``ascent simulate --dof 6`` writes), for the scenario it flew."""
    import json
    from pathlib import Path

    from engine.simulation.sixdof.run import Simulator6

    d = Path(directory)
    path = d / "states6.npz"
    if not path.is_file():
        raise ValueError(f"trajectory: {d} holds no states6.npz (run ascent simulate --dof 6)")
    data = np.load(path)
    sim = Simulator6(scenario)
    n_x = sim.prepare().sizes.lay.size
    if data["x"].shape[1] != n_x:
        raise ValueError(f"trajectory: its states have {data['x'].shape[1]} entries, the "
                         f"scenario's 6-DoF model {n_x}: not a run of this scenario")
    summary = d / "summary.json"
    events = json.loads(summary.read_text()).get("events", []) if summary.is_file() else []
    params = {int(i): data["phase_params"][j].copy()
              for j, i in enumerate(data["phase_params_index"])}
    return Trajectory6(scenario=scenario, time_s=data["time_s"], phase=data["phase"].astype(int),
                       x=data["x"], z=data["z"], g=data["g"], params=params, events=events,
                       result=None, simulator=sim)


def reference_command(traj: Trajectory6, k: int) -> np.ndarray:
    """The autopilot's TVC command (pitch, yaw, roll; rad, 6-DoF sign) at sample k: the one
    held there (``u``) if known, else the one the autopilot computes from the sample."""
    if traj.u is not None:
        return np.asarray(traj.u[k], float).copy()
    prep = traj.simulator.prepare()
    ctrl = prep.phases[int(traj.phase[k])].ctrl
    out = ctrl(traj.time_s[k], traj.x[k], traj.z[k], traj.g[k], traj.p_at(k))
    return np.array(out[1], dtype=float).ravel()


def states_at(traj: Trajectory6, requests) -> Trajectory6:
    """The trajectory at exact ``(time_s, phase)`` requests (module docstring): a
    ``Trajectory6`` with one sample per request, in the given order."""
    from engine.simulation.fastcall import FastCall
    from engine.simulation.sixdof.functions import phase_fraction

    prep = traj.simulator.prepare()
    fast: dict[int, tuple[FastCall, FastCall]] = {}
    rows = []
    for t, i in requests:
        i = int(i)
        if i not in fast:
            fast[i] = (FastCall(prep.phases[i].ctrl), FastCall(prep.phases[i].step))
        dt, n_sub = prep.rates.phase_step(prep.scenario, i)
        latency = (phase_fraction(prep.scenario, i), prep.sizes.ctl.early)
        rows.append(_fly_to(traj, float(t), i, fast[i], dt, n_sub, latency))
    return Trajectory6(
        scenario=traj.scenario, time_s=np.array([float(t) for t, _ in requests]),
        phase=np.array([int(i) for _, i in requests], dtype=int),
        x=np.array([r[0] for r in rows]), z=np.array([r[1] for r in rows]),
        g=np.array([r[2] for r in rows]), params=traj.params, events=traj.events,
        result=None, simulator=traj.simulator, u=np.array([r[3] for r in rows]))


def _fly_to(traj: Trajectory6, t_goal: float, i: int, fast, dt: float, n_sub: int,
            latency: tuple[float, slice] = (0.0, slice(0, 0))):
    """(x, z, g, u) at t_goal in phase i, flown from the last sample at or before it, as the
    6-DoF flies its periods (``latency``: the fraction eps of a period and where z holds the
    command acting before it, ``engine.simulation.sixdof.functions.substeps``); u is the
    command acting at t_goal."""
    from engine.simulation.sixdof.functions import substeps

    ctrl, step = fast
    eps, early = latency
    ks = np.nonzero(traj.phase == i)[0]
    cands = np.r_[traj.start_index(i), ks]
    before = cands[traj.time_s[cands] <= t_goal + 1e-9]
    if not before.size or t_goal > traj.time_s[ks[-1]] + 1e-9:
        t0, t1 = traj.spans()[i]
        raise ValueError(f"time {t_goal:.6g} s: outside phase {i} ({t0:.6g}-{t1:.6g} s)")
    k = int(before[-1])
    later = ks[ks > k]
    g = traj.g[later[0]] if later.size else traj.g[k]  # in force until the next sample
    t, x, z, p = float(traj.time_s[k]), traj.x[k].copy(), traj.z[k].copy(), traj.params[i]
    h = dt / n_sub
    while True:
        ctrl.args[0][0], ctrl.args[1][:], ctrl.args[2][:] = t, x, z
        ctrl.args[3][:], ctrl.args[4][:] = g, p
        ctrl()
        z_next, u = ctrl.res[0].copy(), ctrl.res[1].copy()
        u_early = z[early] if eps else u
        left = t_goal - t
        if left < dt - 1e-9:
            break
        period = [(s, h_s, u_early if e else u) for s, h_s, _, e in substeps(dt, n_sub, eps)] \
            if eps else [(None, h, u)] * n_sub
        x = _steps(step, t, x, p, period)
        t, z = t + dt, z_next
    if not eps:
        n_full = int(np.floor(left / h + 1e-9))
        part = left - n_full * h
        x = _steps(step, t, x, p, [(None, h, u)] * n_full + ([(None, part, u)]
                                                           if part > 1e-12 else []))
        return x, z, g, u
    steps = []
    for s, _, end, e in substeps(dt, n_sub, eps):
        if s >= left - 1e-12:
            break
        steps.append((s, min(end, left) - s, u_early if e else u))
    x = _steps(step, t, x, p, steps)
    return x, z, g, (u_early if left < eps - 1e-9 else u)


def _steps(step, t: float, x: np.ndarray, p: np.ndarray, hs) -> np.ndarray:
    """RK4 steps (start from t or None: where the last ended, length, command)."""
    t0 = t
    for start, h, u in hs:
        t = t if start is None else t0 + start
        step.args[0][0], step.args[1][:], step.args[2][:] = t, x, u
        step.args[3][:], step.args[4][0] = p, h
        step()
        x, t = step.res[0].copy(), t + h
    return x
