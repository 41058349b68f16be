"""Several 1-D tables on one grid, looked up at one argument by one interpolant.

A CasADi linear interpolant spends most of its time finding the interval; tables that share a
grid and an argument (a bending mode's data vs time, a tank's slosh data vs fill level, the
damping derivatives vs Mach) share that search when they are the columns of one multi-output
interpolant. The values are those of separate linear interpolants exactly.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np


def lookup(name: str, grid: Sequence[float], columns: Sequence[Sequence[float]], arg) -> list:
    """The columns' piecewise-linear values at ``arg``, held constant beyond the grid's ends."""
    grid = np.asarray(grid, dtype=float)
    cols = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    if cols.shape[0] != len(grid):
        raise ValueError(f"{name}: {cols.shape[0]} values for {len(grid)} grid points")
    fn = ca.interpolant(name, "linear", [grid], cols.ravel())
    y = fn(ca.fmin(ca.fmax(arg, grid[0]), grid[-1]))
    return [y[j] for j in range(cols.shape[1])]
