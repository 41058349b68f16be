"""Points of interest: the time grid at which the launcher is linearized (reference 000 §3.4:
one point every 5 s by default)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def points_of_interest(time_s: Sequence[float] | np.ndarray, step_s: float | None = 5.0,
                       times_s: Sequence[float] | None = None,
                       include_end: bool = False) -> np.ndarray:
    """Times of interest inside the span of the trajectory times ``time_s``.

    With ``times_s`` the given times, clipped to the span (outside ones dropped), sorted and
    unique; otherwise ``t0, t0 + step_s, ...`` up to the end (plus the end itself when
    ``include_end``).
    """
    t = np.asarray(time_s, dtype=float)
    if t.size < 1 or not np.all(np.isfinite(t)):
        raise ValueError("time_s: needs at least one finite time")
    t0, t1 = float(t.min()), float(t.max())
    if times_s is not None:
        given = np.asarray(times_s, dtype=float)
        if not np.all(np.isfinite(given)):
            raise ValueError("times_s: must be finite")
        return np.unique(given[(given >= t0) & (given <= t1)])
    if step_s is None or not math.isfinite(step_s) or step_s <= 0:
        raise ValueError("step_s: must be > 0")
    n = int(math.floor((t1 - t0) / step_s * (1 + 1e-12))) + 1
    grid = t0 + step_s * np.arange(n)
    if include_end and t1 - grid[-1] > 1e-9 * max(step_s, 1.0):
        grid = np.r_[grid, t1]
    return grid
