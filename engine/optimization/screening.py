"""Path constraints screened out where the initial guess keeps far inside them, then verified.

A max-q or max-Qα limit binds in the dense atmosphere. In the upper stages and the coasts the
guess keeps q at a few percent of the limit or less, yet every node of those phases would pay
for the constraint's first and second derivatives, and its channel function carries the whole
atmosphere and aerodynamics: a large share of the solve, for constraints that cannot bind.

So an upper-bounded path constraint (bound > 0) is left out of a phase's NLP when the guess's
largest value of its channel in that phase is below ``SCREEN_FRACTION`` of the bound. After the
solve, every left-out constraint is evaluated at the solution's nodes. If one comes within
``VERIFY_FRACTION`` of its bound, the problem is solved again with every constraint imposed
(``run.optimize``). The screened constraints stay in the constraint table, with their values at
the solution, marked ``screened``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .ocp import PathConstraint
from .transcription.base import PhaseSolution

SCREEN_FRACTION = 0.1
VERIFY_FRACTION = 0.5


@dataclass(frozen=True)
class Screened:
    """A path constraint left out of OCP phase ``phase``: ``channel`` <= ``bound``."""

    phase: int
    name: str
    channel: str
    bound: float


def screen(constraints: list[tuple[PathConstraint, str]],
           guess: Callable[[str], np.ndarray] | None, j: int) -> tuple[list[PathConstraint], list[Screened]]:
    """Split a phase's (constraint, channel) pairs into those imposed and those screened out.
    ``guess(channel)`` gives the channel along the guess in this phase; None screens nothing."""
    kept, out = [], []
    for pc, channel in constraints:
        ub, lb = float(pc.ub[0]), float(pc.lb[0])
        values = None if guess is None else guess(channel)
        if (values is not None and len(values) and np.isneginf(lb) and np.isfinite(ub) and ub > 0
                and float(np.max(values)) < SCREEN_FRACTION * ub):
            out.append(Screened(j, pc.name, channel, ub))
        else:
            kept.append(pc)
    return kept, out


def node_values(ch: ca.Function, sol: PhaseSolution, p: np.ndarray, index: int) -> np.ndarray:
    """Output ``index`` of the channels function at every control node of a phase solution."""
    k = np.clip(np.searchsorted(sol.t, sol.u_t), 0, len(sol.t) - 1)
    n = len(k)
    u = sol.u.T if sol.u.shape[1] else np.zeros((0, n))
    y = ch.map(n)(np.asarray(sol.u_t)[None, :], sol.x[k].T, u, np.tile(p[:, None], (1, n)))
    return np.array(y[index, :]).ravel()


def table_rows(screened: list[Screened], phases: list[PhaseSolution], values) -> list[dict]:
    """Constraint-table rows of the screened constraints at the solution; ``values(s)`` gives
    the channel of ``s`` at the nodes of its phase."""
    rows = []
    for s in screened:
        v = float(np.max(values(s)))
        rows.append({"name": f"{phases[s.phase].name}.{s.name}", "value": v, "lower": None,
                     "upper": s.bound, "active": False, "satisfied": v <= s.bound,
                     "screened": True})
    return rows


def near_bound(rows: list[dict]) -> list[str]:
    """The screened constraints that came within ``VERIFY_FRACTION`` of their bound: to be
    imposed after all."""
    return [r["name"] for r in rows if r.get("screened") and r["value"] > VERIFY_FRACTION * r["upper"]]
