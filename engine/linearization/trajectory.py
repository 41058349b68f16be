"""A recorded 6-DoF trajectory for linearization: states, controller states, phase parameters.

``fly(scenario)`` runs the closed-loop 6-DoF simulation (``Simulator6``) and keeps, at every
output sample, the full state x (``engine.dynamics.sixdof_layout``), the controller state z,
the guidance command g and the phase, plus the parameter vector p of every phase (the
simulator sets the phase entries of p at each phase start and keeps them in
``BatchState.phase_p``). ``reference_command`` evaluates the
autopilot at a sample: the TVC command the reference vehicle holds over the next period.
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
    """The autopilot's TVC command (pitch, yaw, roll; rad, 6-DoF sign) at sample k."""
    prep = traj.simulator.prepare()
    ctrl = prep.phases[int(traj.phase[k])].ctrl
    out = ctrl(traj.time_s[k], traj.x[k], traj.z[k], traj.g[k], traj.p_at(k))
    return np.array(out[1], dtype=float).ravel()
