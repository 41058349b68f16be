"""6-DoF closed-loop simulation: a batch of trajectories through the mission's phases.

Fixed-step RK4 at the dynamics rate, the autopilot at its own rate, guidance at its own rate
(Python between compiled blocks of periods, DESIGN.md "Speed by design"). The single run is a
batch of one, so single, batched, compiled and interpreted runs share one code path.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from engine.gnc.autopilot import N_GUIDANCE
from engine.gnc.navigation.rotations import dcm_to_quat
from engine.gnc.peg_onboard import peg_phases
from engine.results import SimulationResult
from engine.simulation.conditions import armable
from engine.simulation.run import Simulator as Simulator3
from engine.simulation.run import calm_air_program, release_finder
from engine.simulation.start_point import start_point
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

from .onboard import Onboard
from .phase_loop import LANES_FROM, BatchState, PhaseRunner
from .prepare import Prepared6, build
from .start import initial_frames, set_phase_params, start_frames, start_state6

Progress = Callable[[float, str], None]
Cancel = Callable[[], bool]


@dataclass
class BatchRun:
    """What a batch produced: final accumulated states, events and peaks per sample."""

    state: BatchState
    stats: dict


@dataclass
class Simulator6:
    """Builds the 6-DoF phase functions once (compiled unless told otherwise) and runs them.

    ``lanes``: compiled batches of 3 or more run on SIMD lane blocks (``lane_blocks``); False
    keeps them on the mapped CasADi functions (the baseline of the benchmark).
    """

    scenario: Scenario
    compiled: bool | None = None
    lanes: bool = True
    _prep: Prepared6 | None = field(default=None, init=False, repr=False)

    @property
    def model(self) -> VehicleModel:
        return VehicleModel(self.scenario)

    def prepare(self) -> Prepared6:
        """Build the phase functions of the scenario as flown (``flown_scenario``)."""
        if self._prep is None:
            want = self.scenario.simulation.compiled if self.compiled is None else self.compiled
            self._prep = build(self.flown_scenario(want), want, self.lanes)
        return self._prep

    def flown_scenario(self, compiled: bool) -> Scenario:
        """The scenario, or with gnc.guidance.open_loop = "reference_tables" its vertical
        and gravity-turn phases replaced by tables from its 3-DoF run (``reference``); with
        "laws", a gravity turn that meets moving air flies its calm-air program as in 3-DoF
        (``engine.simulation.program``)."""
        g = self.scenario.gnc.guidance
        if g.open_loop != "reference_tables":
            return calm_air_program(self.scenario, compiled)[0]
        from .reference import steering_tables

        ref = Simulator3(self.scenario, compiled=compiled).run()
        return steering_tables(self.scenario, ref, g.table_node_s)

    def initial_batch(self, params: np.ndarray, record: bool) -> BatchState:
        """At rest on the pad in the lift-off attitude, tanks full; params (n_p, N)."""
        prep = self.prepare()
        scn = prep.scenario
        lay, n = prep.sizes.lay, params.shape[1]
        a = np.zeros((prep.sizes.n_acc, n))
        sim3 = Simulator3(scn)
        params = params.copy()
        release = release_finder(scn)
        starts = [start_point(scn, params[:, s]) for s in range(n)]
        for s in range(n):
            sp = starts[s]
            x3 = sim3.initial_state(params[:, s]) if sp is None else sp.x
            if release is not None and sp is None:
                params[sim3.model.layout.g("release_time_s"), s] = release(params[:, s], x3)
            if sp is None:
                c_ri = initial_frames(scn, params[:, s])
            else:
                c_ri = start_frames(scn, params[:, s], sp.axis_I, sp.roll_rad)
                a[0, s] = sp.t
                for k, t_ign in sp.ignition.items():
                    params[sim3.model.layout.e(k, "t_ignition_s"), s] = t_ign
            a[1:1 + lay.n3, s] = x3
            a[1 + lay.q.start:1 + lay.q.stop, s] = dcm_to_quat(c_ri)
            if sp is not None:  # a 6-DoF record's attitude, rates, actuator (and the rest)
                g0 = np.zeros(N_GUIDANCE)
                rec = start_state6(scn, prep, params[:, s], sp, a[:, s], g0)
                sp.guidance_g = None if rec is None or rec.g is None else g0
        peaks = {"tvc_deflection": np.zeros(n), "tvc_rate": np.zeros(n)}
        return BatchState(a=a, p=params.copy(), g=np.zeros((N_GUIDANCE, n)),
                          finished=np.zeros(n, dtype=bool), peaks=peaks,
                          records=[[] for _ in range(n)] if record else None,
                          outcomes=[[] for _ in range(n)], phase_p=[{} for _ in range(n)],
                          starts=starts)

    def run_batch(self, params: np.ndarray, *, record: bool = False, seed: int = 0,
                  progress: Progress | None = None,
                  should_cancel: Cancel | None = None) -> BatchRun:
        """Fly N trajectories, params (n_p, N) each laid out as ``engine.dynamics.params``.

        ``seed`` seeds the sensors of sample s by SeedSequence(seed, spawn_key=(s,)).
        """
        prep = self.prepare()
        scn = prep.scenario
        model = VehicleModel(scn)
        st = self.initial_batch(np.asarray(params, dtype=float), record)
        if st.a.shape[1] >= LANES_FROM:
            prep.lanes(should_cancel)  # compiled once per machine; beats while it compiles
        onboard = Onboard(scn, prep, st, seed)
        onboard = onboard if onboard.active else None
        if record:
            self._record_start(st)
        t0 = time.perf_counter()
        phases = scn.mission.phases
        first = st.starts[0].phase if st.starts and st.starts[0] is not None else 0
        for i, ph in enumerate(phases):
            if i < first:  # a flight started from mission.start (``start_point``)
                continue
            idx = np.nonzero(~st.finished)[0]
            if not idx.size:
                break
            for s in idx:
                set_phase_params(scn, model, prep, st, int(s), i)
                st.phase_p[s][i] = st.p[:, s].copy()
            runner = PhaseRunner(prep, i, ph.end.condition, prep.rates.per_block(scn, i),
                                 prep.rates.record_stride(scn, i),
                                 armable(ph.end.condition, peg_phases(scn).get(i)))
            runner.run(st, idx, onboard, should_cancel)
            if progress is not None:
                progress((i + 1) / len(phases), f"phase {ph.name} done")
        stats = {"integration_s": time.perf_counter() - t0, "compiled": prep.compiled,
                 "build_s": prep.build_s, "samples": int(st.a.shape[1])}
        return BatchRun(st, stats)

    def _record_start(self, st: BatchState) -> None:
        lay = self.prepare().sizes.lay
        for s in range(st.a.shape[1]):
            a = st.a[:, s]
            st.records[s].append((a[0], a[1:1 + lay.size].copy(), a[1 + lay.size:].copy(),
                                  st.g[:, s].copy(), 0))

    def run(self, params: np.ndarray | None = None, *, seed: int = 0,
            progress: Progress | None = None,
            should_cancel: Cancel | None = None) -> SimulationResult:
        """One trajectory with its time series (a batch of one)."""
        p = self.model.nominal_params() if params is None else np.asarray(params, dtype=float)
        batch = self.run_batch(p[:, None], record=True, seed=seed, progress=progress,
                               should_cancel=should_cancel)
        return self.result(batch, 0)

    def result(self, batch: BatchRun, s: int) -> SimulationResult:
        """The time series of sample s of a recorded batch, with its summary."""
        from .result6 import assemble

        return assemble(self, batch, s)


def simulate6(scenario: Scenario, *, progress: Progress | None = None,
              should_cancel: Cancel | None = None, compiled: bool | None = None,
              seed: int = 0) -> SimulationResult:
    """Simulate a scenario in 6-DoF closed loop from lift-off through its phases."""
    sim = Simulator6(scenario, compiled=compiled)
    return sim.run(seed=seed, progress=progress, should_cancel=should_cancel)
