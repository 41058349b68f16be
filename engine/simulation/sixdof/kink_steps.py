"""Control periods whose RK4 sub-steps end on the right-hand side's known kinks.

A fixed RK4 step across a kink of the right-hand side (a solid motor's thrust-table corner) is
only first-order accurate there. With the kinks' times known before a phase is flown
(``engine.simulation.kinks``), every sub-step that would straddle one is split at it, so a
piecewise-linear thrust table is integrated exactly (RK4 is exact for a flow linear in time).

Kinks are few (a handful per motor) against tens of thousands of periods, so the compiled
block still flies K periods at once. After it, the period of a sample whose sub-step straddles
a kink is flown again here with that sub-step split (the same controller call and held
commands as the block's period), and the rest of its block is flown again from the corrected
state by one more (batched) call of the block. The attitude law enters the 6-DoF only through
the controller, sampled at each period's start, so its table corners are not kinks here.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from engine.simulation.fastcall import FastCall
from engine.simulation.kinks import thrust_kinks
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

from .functions import substeps

KINK_TOL_S = 1e-9  # a kink this close to a sub-step's end is on it

Block = Callable[[int, np.ndarray, np.ndarray, np.ndarray],
                 tuple[np.ndarray, np.ndarray, np.ndarray]]
Leaves = Callable[[np.ndarray, np.ndarray], np.ndarray]


def mode_kinks(scn: Scenario, model: VehicleModel, i: int, n_modes: int) -> list[float]:
    """Mission times of the bending-mode tables' breakpoints where phase i flies its modes (a
    gimballed phase; elsewhere they are held)."""
    from engine.dynamics.tvc import phase_tvc

    if not n_modes or phase_tvc(model, model.phase(i)) is None:
        return []
    return [float(t) for mode in scn.vehicle.flexibility.bending[:n_modes] for t in mode.time_s]


def rhs_kinks(model: VehicleModel, i: int, p: np.ndarray, fixed: list[float]) -> np.ndarray:
    """Sorted mission times of phase i's known kinks in the 6-DoF right-hand side: the
    thrust-table breakpoints of its burning solid motors (from their ignitions in p) and the
    ``fixed`` ones (``mode_kinks``), and the hold-down's release (``engine.dynamics.pad``;
    0 without one, before any phase's start)."""
    release = [float(p[model.layout.g("release_time_s")])]
    return np.unique(np.asarray(thrust_kinks(model, i, p) + fixed + release, dtype=float))


class KinkSteps:
    """Per sample the kinks of one phase; periods and partial steps that end on them."""

    def __init__(self, step: FastCall, ctrl: FastCall, n_x: int, dt: float, n_sub: int,
                 delta: slice, delta_dot: slice, rate_limit: float, eps: float = 0.0,
                 early: slice | None = None):
        self.step, self.ctrl = step, ctrl
        self.n_x, self.dt, self.n_sub, self.h = n_x, dt, n_sub, dt / n_sub
        self.delta, self.delta_dot, self.rate = delta, delta_dot, rate_limit
        # the latency's fraction of a period and where z holds the command acting before it
        # (``functions.substeps``, ``engine.gnc.autopilot``)
        self.eps, self.early = eps, early
        self.times: dict[int, np.ndarray] = {}

    def early_command(self, a: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The command acting before eps in the period that starts at a = [t; x; z]."""
        return a[1 + self.n_x:][self.early] if self.eps else u

    def set(self, s: int, times: np.ndarray, t_start: float) -> None:
        later = times[times > t_start + KINK_TOL_S]
        if later.size:
            self.times[s] = later
        else:
            self.times.pop(s, None)

    def _rk4(self, t: float, x: np.ndarray, h: float, u: np.ndarray | None = None) -> np.ndarray:
        a = self.step.args
        a[0][0], a[4][0] = t, h
        a[1][:] = x
        if u is not None:
            a[2][:] = u
        self.step()
        return self.step.res[0].copy()

    def advance(self, s: int, t0: float, x0: np.ndarray, u: np.ndarray, p: np.ndarray,
                tau: float, u_early: np.ndarray | None = None) -> np.ndarray:
        """The state tau after t0 (a period's start), commands u held (``u_early`` before
        the latency's fraction eps, ``early_command``): RK4 sub-steps of at most the
        period's, each ending on the kinks it would straddle and on eps."""
        if tau <= 0:
            return x0.copy()
        a = self.step.args
        a[2][:], a[3][:] = u, p
        ks = self.times.get(s, np.empty(0))
        ends = [t0 + m * self.h for m in range(1, math.ceil(tau / self.h - 1e-12))]
        ends += [float(k) for k in ks if t0 + KINK_TOL_S < k < t0 + tau - KINK_TOL_S]
        switch = t0 + self.eps if self.eps and u_early is not None else None
        if switch is not None and switch < t0 + tau - KINK_TOL_S:
            ends.append(switch)
        t, x = t0, x0
        for t_end in sorted(ends) + [t0 + tau]:
            if t_end - t > KINK_TOL_S:
                cmd = None if switch is None else (u_early if t < switch - KINK_TOL_S else u)
                x = self._rk4(t, x, t_end - t, cmd)
                t = t_end
        return x

    def period(self, s: int, a: np.ndarray, g: np.ndarray, p: np.ndarray):
        """(a_next, y) of one period from a = [t; x; z], as ``functions.period_function``
        computes it, with the sub-steps split at the kinks."""
        c = self.ctrl.args
        t, x, z = a[0], a[1:1 + self.n_x], a[1 + self.n_x:]
        c[0][0], c[1][:], c[2][:], c[3][:], c[4][:] = t, x, z, g, p
        self.ctrl()
        z_next, u = self.ctrl.res[0].copy(), self.ctrl.res[1].copy()
        u_early = self.early_command(a, u)
        st = self.step.args
        st[2][:], st[3][:] = u, p
        ks = self.times.get(s, np.empty(0))
        for start, h, end, early in substeps(self.dt, self.n_sub, self.eps):
            t_m = t + start
            cmd = (u_early if early else u) if self.eps else None
            for k in ks[(ks > t_m + KINK_TOL_S) & (ks < t_m + h - KINK_TOL_S)]:
                x = self._rk4(t_m, x, float(k) - t_m, cmd)
                t_m = float(k)
            x = self._rk4(t_m, x, t + end - t_m, cmd)
        y = np.concatenate([u, x[self.delta], np.clip(x[self.delta_dot], -self.rate, self.rate)])
        return np.concatenate([[t + self.dt], x, z_next]), y

    def _first(self, s: int, t0: float, t_ends: np.ndarray, k0: int) -> int | None:
        """The first period from k0 with a sub-step across a kink; the block's periods start
        at t0 and end at t_ends."""
        ks = self.times.get(s)
        if ks is None:
            return None
        lo = (t0 if k0 == 0 else t_ends[k0 - 1]) + KINK_TOL_S
        inside = ks[(ks > lo) & (ks < t_ends[-1] - KINK_TOL_S)]
        if not inside.size:
            return None
        starts = np.concatenate([[t0], t_ends[:-1]])
        for kink in inside:
            k = int(np.searchsorted(starts, kink, side="right")) - 1
            m = (kink - starts[k]) / self.h
            if abs(m - round(m)) * self.h > KINK_TOL_S:
                return k
        return None

    def repair(self, samples: np.ndarray, a0: np.ndarray, a_all: np.ndarray,
               y_all: np.ndarray, gv: np.ndarray, g: np.ndarray, p: np.ndarray,
               block: Block, leaves: Leaves) -> None:
        """Fly again, in place, the periods of a block (a_all (n_acc, n, K), y_all, gv) that
        straddle a kink, and every period after them, from the corrected states."""
        if not self.times or not any(int(s) in self.times for s in samples):
            return
        K = a_all.shape[2]
        nxt = np.zeros(samples.size, dtype=int)
        while True:
            todo = []
            for j, s in enumerate(samples):
                if nxt[j] >= K:
                    continue
                k = self._first(int(s), a0[0, j], a_all[0, j], nxt[j])
                if k is not None:
                    todo.append((j, k))
            if not todo:
                return
            again = []
            for j, k in todo:
                prev = a0[:, j] if k == 0 else a_all[:, j, k - 1]
                a_all[:, j, k], y_all[:, j, k] = self.period(int(samples[j]), prev, g[:, j],
                                                             p[:, j])
                gv[:, j, k] = leaves(a_all[:, j, k:k + 1], p[:, j:j + 1])[:, 0]
                nxt[j] = k + 1
                if k < K - 1:
                    again.append((j, k))
            if again:
                cols = np.array([j for j, _ in again])
                a_r, y_r, gv_r = block(cols.size, a_all[:, cols, [k for _, k in again]],
                                       g[:, cols], p[:, cols])
                for c, (j, k) in enumerate(again):
                    a_all[:, j, k + 1:] = a_r[:, c, :K - k - 1]
                    y_all[:, j, k + 1:] = y_r[:, c, :K - k - 1]
                    gv[:, j, k + 1:] = gv_r[:, c, :K - k - 1]
