"""Several 1-D tables on one grid, looked up at one argument, held constant beyond its ends.

Two forms of the same piecewise-linear function, which agree to rounding:
- ``"interpolant"``: one multi-output CasADi linear interpolant, whose interval search is shared
  by the columns (a bending mode's data vs time, a tank's slosh data vs fill level);
- ``"ramps"``: a sum of clipped ramps, v0 + sum_k s_k (min(max(x, x_k), x_k+1) - x_k), the clip
  shared by the columns: a few operations per grid interval, branch-free, cheaper than an
  interpolant call in generated C and evaluated alike in every SIMD lane of a batch
  (``engine.simulation.lanes``).
- ``"auto"`` (the default): ramps up to ``RAMPS_MAX_POINTS`` grid points, the interpolant
  beyond. Derivatives decide it: an SX expression differentiates a call node by calling the
  interpolant's derivative once per direction, so the Jacobian of the 3-DoF dynamics (17
  inputs) held 68 calls and its Hessian 136 for four small tables (aerodynamics, wind, the
  US76 molecular-weight ratio, the upper atmosphere). As ramps, the collocation derivatives
  cost less and IPOPT takes the same path to the same optimum (benchmarks/optimize.py). A long
  table (the 607-row upper atmosphere) stays an interpolant, whose search is logarithmic.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import casadi as ca
import numpy as np

RAMPS_MAX_POINTS = 32  # "auto": ramps up to this many grid points


def lookup(name: str, grid: Sequence[float], columns: Sequence[Sequence[float]], arg,
           form: str = "auto") -> list:
    """The columns' piecewise-linear values at ``arg``, held constant beyond the grid's ends."""
    return table(name, grid, columns, form)(arg)


def table(name: str, grid: Sequence[float], columns: Sequence[Sequence[float]],
          form: str = "auto") -> Callable[[object], list]:
    """``lookup`` with the table built once: a function of the argument."""
    grid = np.asarray(grid, dtype=float)
    cols = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    if cols.shape[0] != len(grid):
        raise ValueError(f"{name}: {cols.shape[0]} values for {len(grid)} grid points")
    if len(grid) > 1 and not np.all(np.diff(grid) > 0):
        raise ValueError(f"{name}: the grid must be strictly increasing")
    if form == "auto":
        form = "ramps" if len(grid) <= RAMPS_MAX_POINTS else "interpolant"
    if form == "ramps" or len(grid) == 1:
        return lambda arg: _ramps(grid, cols, arg)
    fn = ca.interpolant(name, "linear", [grid], cols.ravel())

    def interpolate(arg) -> list:
        y = fn(ca.fmin(ca.fmax(arg, grid[0]), grid[-1]))
        return [y[j] for j in range(cols.shape[1])]

    return interpolate


def _ramps(grid: np.ndarray, cols: np.ndarray, arg) -> list:
    slopes = np.diff(cols, axis=0) / np.diff(grid)[:, None]
    live = np.nonzero(np.any(slopes != 0, axis=1))[0]  # intervals where some column slopes
    if len(live) == 0:
        return [0 * arg + cols[0, j] for j in range(cols.shape[1])]
    lo, hi = grid[live], grid[live + 1]
    # every interval's clip at once (one vector expression), then one sparse product
    clip = ca.fmin(ca.fmax(arg, ca.DM(lo)), ca.DM(hi)) - ca.DM(lo)
    out = ca.mtimes(ca.sparsify(ca.DM(slopes[live].T)), clip) + ca.DM(cols[0])
    return [out[j] for j in range(cols.shape[1])]
