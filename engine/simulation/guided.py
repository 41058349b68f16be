"""A 3-DoF phase flown by closed-loop guidance (PEG), one guidance period after another.

At the start of every guidance period (phase start + k / ``gnc.guidance.rate_hz``) PEG
(``engine.gnc.peg_onboard``, the 6-DoF's own guidance) is updated on the current state, and its
linear-tangent steering is written into p's guidance entries (``engine.dynamics.params``),
which the phase's attitude law follows until the next update (``phase_functions._guided``):
the same CasADi step, condition and output functions as any phase, the guidance loop in Python
between them, as in 6-DoF. The command jumps at an update, so a step ends on every update.

The phase ends on the first of: its own end condition or back-up timer (armed across the
periods as in one run), impact, the mission's maximum duration, or PEG's cutoff, flagged when
the time to go is shorter than the next period and then flown to the predicted cutoff time
(reason "guidance"), as the 6-DoF does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from engine.gnc.peg_onboard import PhasePeg
from engine.vehicle.model import VehicleModel

from .integrate import PhaseFunctions, PhaseIntegrator, PhaseRun, Tolerances
from .limits import StepBudget


def guidance_slice(model: VehicleModel) -> slice:
    """The guidance entries of p: on, lambda (3), lambda_dot (3), t_ref."""
    L = model.layout
    return slice(L.ph("peg_on"), L.ph("peg_t_ref_s") + 1)


@dataclass
class GuidedRun(PhaseRun):
    """A PEG phase: what ``PhaseRun`` holds, and the guidance entries of p at every sample
    (their values at the end, ``g_end``; ``g_start`` those of the first update)."""

    samples_g: list[np.ndarray] = field(default_factory=list)
    g_start: np.ndarray | None = None
    g_end: np.ndarray | None = None
    updates: int = 0


def _command(guide: PhasePeg, t: float, x: np.ndarray, p: np.ndarray,
             dt: float) -> tuple[np.ndarray, float]:
    """PEG on the true state at t: the guidance entries of p, and the cutoff time (inf when
    PEG flags none or has not converged)."""
    sol = guide.update(x[0:3][None, :], x[3:6][None, :], np.array([t]), x[:, None],
                       p[:, None], dt)
    g = np.concatenate([[1.0], sol.lambda_I[0], sol.lambda_dot_I[0], [sol.t_ref_s[0]]])
    cut = float(sol.t_cutoff_s[0]) if sol.cutoff[0] and sol.converged[0] else math.inf
    return g, cut


def fly_guided(fn: PhaseFunctions, p: np.ndarray, tol: Tolerances, guide: PhasePeg,
               model: VehicleModel, period: float, t0: float, x0: np.ndarray, t_max: float,
               kinks, should_cancel: Callable[[], bool] | None = None,
               budget: StepBudget | None = None,
               armable: list[bool] | None = None) -> GuidedRun:
    """Fly a PEG phase from (t0, x0); p holds the phase's entries and receives the last
    update's guidance entries (module docstring). ``budget``: the phase's runaway guard,
    shared by its guidance periods."""
    sl = guidance_slice(model)
    out = GuidedRun(t_end=t0, x_end=x0.copy(), reason="max_duration")
    t, x, h, armed, k = t0, x0.copy(), 0.05, None, 0
    while True:
        seg_end = min(t0 + (k + 1) * period, t_max)
        g, t_cut = _command(guide, t, x, p, max(seg_end - t, 1e-9))
        p[sl] = g
        out.updates += 1
        if out.g_start is None:
            out.g_start = g.copy()
        t_stop = min(seg_end, t_cut)
        seg = PhaseIntegrator(fn, p, tol, armable).run(t, x, t_stop, h, should_cancel, kinks,
                                                       armed, budget)
        out.samples_t += seg.samples_t
        out.samples_x += seg.samples_x
        out.samples_g += [g] * len(seg.samples_t)
        out.steps += seg.steps
        out.rejected += seg.rejected
        t, x, armed = seg.t_end, seg.x_end, seg.armed
        h = seg.h_next if seg.h_next > 0 else h
        if seg.reason != "max_duration":
            out.reason = seg.reason
            break
        if t_stop == t_cut:
            out.reason = "guidance"
            break
        if seg_end >= t_max:
            break
        k += 1
    out.t_end, out.x_end, out.g_end = t, x, p[sl].copy()
    return out
