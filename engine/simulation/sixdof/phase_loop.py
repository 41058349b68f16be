"""One phase of a batch of 6-DoF trajectories: blocks of control periods until each ends.

Every sample carries its own time, state, controller state, guidance command and parameters.
After each block, the periods whose RK4 sub-steps straddle a known kink of the right-hand side
are flown again with their sub-steps ending on it (``kink_steps``). Then the end conditions of
all samples are evaluated at every period boundary (vectorized); a sample whose condition fires
in period k is stepped again from the start of that period by partial RK4 steps (ending on the
kinks too), their length found by Brent's method, as in 3-DoF.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import repeat
from typing import Protocol

import numpy as np

from engine.simulation.brent import brentq
from engine.simulation.conditions import flatten
from engine.simulation.fastcall import FastCall
from engine.simulation.limits import STOPS, phase_stop
from engine.vehicle.model import VehicleModel

from .batch import Mapped, columns, totals
from .functions import N_PERIOD_OUT, phase_fraction
from .kink_steps import KinkSteps, mode_kinks, rhs_kinks
from .prepare import PhaseSet, Prepared6

REASONS = ("condition", "backup", "impact", "guidance")
EVENT_TOL_S = 1e-7
LANES_FROM = 3  # samples from which a block runs on SIMD lanes (a padded group costs more)


@dataclass
class PhaseOutcome:
    t_end: float
    reason: str


@dataclass
class BatchState:
    """a: (n_acc, N) accumulated [t; x; z]; p: (n_p, N); g: (8, N) guidance commands."""

    a: np.ndarray
    p: np.ndarray
    g: np.ndarray
    finished: np.ndarray  # bool (N,)
    peaks: dict[str, np.ndarray]
    records: list[list[tuple]] | None = None  # per sample: (t, x, z, g, phase)
    outcomes: list[list[PhaseOutcome]] = field(default_factory=list)
    phase_p: list[dict[int, np.ndarray]] = field(default_factory=list)  # p of each phase
    starts: list = field(default_factory=list)  # per sample: its StartPoint, or None (pad)


class Onboard(Protocol):
    """Flight software between blocks (``onboard.Onboard``)."""

    def before_block(self, i: int, active: np.ndarray, st: BatchState) -> np.ndarray: ...

    def after_block(self, i: int, samples: np.ndarray, a_start: np.ndarray,
                    a_cols: np.ndarray, periods: np.ndarray, st: BatchState) -> None: ...


class PhaseRunner:
    def __init__(self, prep: Prepared6, i: int, tree, per_block: int, stride: int,
                 armable: list[bool] | None = None):
        self.prep, self.i, self.tree = prep, i, tree
        # leaves that may arm (``conditions.armable``), a column over the batch
        self.armable = np.ones((len(flatten(tree)) + 2, 1), dtype=bool) if armable is None \
            else np.asarray(armable, dtype=bool)[:, None]
        self.K, self.stride = per_block, stride
        fs: PhaseSet = prep.phases[i]
        self.mapped, self.cond, self.summ = Mapped(fs.block), Mapped(fs.cond), Mapped(fs.summ)
        self.step, self.ctrl = FastCall(fs.step), FastCall(fs.ctrl)
        self.n_leaves = len(flatten(tree))
        self.n_y = N_PERIOD_OUT + self.n_leaves + 2  # y of a period: outputs, then leaves
        self.lay = prep.sizes.lay
        scn = prep.scenario
        dt, n_sub = prep.rates.phase_step(scn, i)
        self.dt = dt
        self.kinks = KinkSteps(self.step, self.ctrl, self.lay.size, dt, n_sub, self.lay.delta,
                               self.lay.delta_dot, math.radians(scn.gnc.actuator.rate_limit_deg_s),
                               phase_fraction(scn, i), prep.sizes.ctl.early)

    def _x(self, a):
        return a[1:1 + self.lay.size]

    def _g(self, a: np.ndarray, p: np.ndarray) -> np.ndarray:
        """Leaf values (n_leaves + 2, M) at accumulated states a (n_acc, M)."""
        m = a.shape[1]
        res = self.cond(m, a[0:1], a[1:1 + self.lay.n3], p)
        return columns(res[0], self.n_leaves + 2)

    def run(self, st: BatchState, idx: np.ndarray, onboard: Onboard | None,
            should_cancel: Callable[[], bool] | None, progress=None) -> None:
        K = self.K
        self._set_kinks(st, idx)
        self.t_start = st.a[0].copy()  # per sample: where this phase's output grid starts
        # per sample: where the phase stops at the latest, and why (``limits.phase_stop``)
        stops = [phase_stop(self.prep.scenario, self.i, float(t)) for t in self.t_start]
        self.t_stop = np.array([t for t, _ in stops])
        self.stop_reason = [why for _, why in stops]
        armed = (self._g(st.a[:, idx], st.p[:, idx]) < 0) & self.armable
        active = idx.copy()
        blocks = 0
        while active.size:
            n = active.size
            cutoff = onboard.before_block(self.i, active, st) if onboard else np.full(n, np.inf)
            a0, p, g = st.a[:, active], st.p[:, active], st.g[:, active]
            a_all, y_all, gv = self._block(n, a0, g, p)
            self.kinks.repair(active, a0, a_all, y_all, gv, g, p, self._block, self._g)
            t_all = a_all[0]
            neg = np.cumsum(gv < 0, axis=2) > 0
            arm_k = (armed[:, :, None] | np.concatenate(
                [np.zeros_like(neg[:, :, :1]), neg[:, :, :-1]], axis=2)) & self.armable[:, :, None]
            total, why = totals(self.tree, self.n_leaves, gv, arm_k)
            guided = t_all >= cutoff[:, None] - 1e-12
            fired = (total >= 0) | guided | (t_all >= self.t_stop[active][:, None] - 1e-9)
            keep = np.ones(n, dtype=bool)
            fired_any = fired.any(axis=1)
            if onboard is not None:
                periods = np.where(fired_any, np.argmax(fired, axis=1), K)
                onboard.after_block(self.i, active, a0, a_all, periods, st)
            for j in np.nonzero(fired_any)[0]:
                k = int(np.argmax(fired[j]))
                self._record_block(st, active[j:j + 1], a_all[:, j:j + 1, :k])
                self._finish(st, active[j], a0[:, j], a_all[:, j], y_all[:, j], k, armed[:, j],
                             cutoff[j], bool(total[j, k] >= 0), guided[j, k])
                if onboard is not None:  # the partial period up to the event
                    prev = a0[:, j] if k == 0 else a_all[:, j, k - 1]
                    s = active[j]
                    onboard.after_block(self.i, active[j:j + 1], prev[:, None],
                                        st.a[:, s][:, None, None], np.array([1]), st)
                keep[j] = False
            self._peaks(st, active, y_all, fired, bool(fired_any.any()))
            cont = np.nonzero(keep)[0]
            st.a[:, active[cont]] = a_all[:, cont, K - 1]
            armed = ((armed | neg[:, :, K - 1]) & self.armable)[:, keep]
            self._record_block(st, active[cont], a_all[:, cont])
            active = active[keep]
            blocks += 1
            if should_cancel is not None and blocks % 50 == 0 and should_cancel():
                raise InterruptedError("cancelled")

    def _set_kinks(self, st: BatchState, idx: np.ndarray) -> None:
        scn = self.prep.scenario
        model = VehicleModel(scn)
        fixed = mode_kinks(scn, model, self.i, self.lay.n_modes)
        for s in idx:
            times = rhs_kinks(model, self.i, st.p[:, s], fixed)
            self.kinks.set(int(s), times, float(st.a[0, s]))

    def _block(self, n, a0, g, p):
        """a after each period (n_acc, n, K), outputs (9, n, K) and end-condition leaves
        (n_leaves + 2, n, K) of K periods from a0 (one call: the blocks evaluate the leaves
        at each period's end, ``functions.period_with_conditions``)."""
        K = self.K
        lanes = self.prep.lanes()[self.i] if n >= LANES_FROM else None  # None: not compiled
        if lanes is not None:
            a_all, y_all = lanes(n, a0, g, p)
        else:
            a_res, y_res = self.mapped(n, a0, g, p)
            a_all = columns(a_res, a0.shape[0]).reshape(a0.shape[0], n, K)
            y_all = columns(y_res, self.n_y).reshape(self.n_y, n, K)
        return a_all, y_all[:N_PERIOD_OUT], y_all[N_PERIOD_OUT:]

    def _peaks(self, st, active, y_all, fired, any_fired):
        """Largest |deflection| and |rate| over the periods before each sample's event
        (every period of a block where nothing fired: one reduction)."""
        valid = None if not any_fired else ~(np.cumsum(fired, axis=1) > 0)
        for name, rows in (("tvc_deflection", slice(3, 6)), ("tvc_rate", slice(6, 9))):
            v = np.abs(y_all[rows])
            v = v.max(axis=(0, 2)) if valid is None else np.where(valid, v.max(axis=0), 0).max(axis=1)
            st.peaks[name][active] = np.maximum(st.peaks[name][active], v)

    def _record_block(self, st, samples, a_cols):
        """Record the periods of a block that fall on the phase's output grid: every stride
        periods from the phase's start (an event's time is off any absolute grid)."""
        if st.records is None:
            return
        dt = self.dt * self.stride
        t = (a_cols[0] - self.t_start[samples][:, None]) / dt
        hits = np.abs(t - np.round(t)) < 1e-6 * max(1.0, 1 / dt)
        n_x = self.lay.size
        for c, s in enumerate(samples):
            ks = np.nonzero(hits[c])[0]
            if not ks.size:
                continue
            rows = a_cols[:, c, ks].T.copy()  # one copy per sample and block; rows are views
            g = st.g[:, s].copy()
            st.records[s].extend(zip(rows[:, 0], rows[:, 1:1 + n_x], rows[:, 1 + n_x:],
                                     repeat(g), repeat(self.i)))

    def _record(self, st, samples, a_end):
        if st.records is None:
            return
        lay = self.lay
        for c, s in enumerate(samples):
            a = a_end[:, c]
            st.records[s].append((a[0], a[1:1 + lay.size].copy(), a[1 + lay.size:].copy(),
                                  st.g[:, s].copy(), self.i))

    def _finish(self, st, s, a_start, a_cols, y_cols, k, armed, cut, cond_fired, guided):
        """Locate the event of sample s inside period k and store its state."""
        prev = a_start if k == 0 else a_cols[:, k - 1]
        t0, x0, z_after = prev[0], self._x(prev), a_cols[1 + self.lay.size:, k]
        u = y_cols[0:3, k]
        u_early = self.kinks.early_command(prev, u)
        h_full = a_cols[0, k] - t0
        p = st.p[:, s]

        def state(tau: float) -> np.ndarray:
            return self.kinks.advance(int(s), t0, x0, u, p, tau, u_early)

        if guided and not np.isfinite(cut):
            guided = False
        if guided:
            tau, reason = min(max(cut - t0, 0.0), h_full), "guidance"
        elif not cond_fired:
            tau, reason = min(max(self.t_stop[s] - t0, 0.0), h_full), self.stop_reason[s]
        else:
            def f(tau: float) -> float:
                xa = np.concatenate([[t0 + tau], state(tau), z_after])[:, None]
                gv = self._g(xa, p[:, None])
                return float(totals(self.tree, self.n_leaves, gv, armed[:, None])[0][0])

            tau = 0.0 if f(0.0) >= 0 else brentq(f, 0.0, h_full, xtol=EVENT_TOL_S)
            xa = np.concatenate([[t0 + tau], state(tau), z_after])[:, None]
            gv = self._g(xa, p[:, None])
            reason = REASONS[int(totals(self.tree, self.n_leaves, gv, armed[:, None])[1][0])]
        x_end = state(tau)
        st.a[:, s] = np.concatenate([[t0 + tau], x_end, z_after])
        st.outcomes[s].append(PhaseOutcome(t0 + tau, reason))
        if reason in STOPS:
            st.finished[s] = True
        self._record(st, [s], st.a[:, s:s + 1])
