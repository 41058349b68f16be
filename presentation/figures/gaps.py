"""Missing data in a time series, and the break rows that keep a plot from bridging it.

A result is written at a regular output step per kind of phase (``mission.output_step_s`` while
burning, ``mission.coast_output_step_s`` in coasts). A time step longer than twice the longest
of those regular steps is missing data (a 6-DoF coast with no row, say): a line drawn across it
would show values the run never had (a 5 g to 0 g ramp, a straight ground track). Plotly breaks
a line at a point whose value is missing, so a *break row* (time in the middle of the gap, every
other channel NaN) is put in each gap.

The regular steps are read off the time column itself, so the rule needs no scenario: a step
that recurs (at least ``_RECURRING`` times, to a microsecond) is a regular output step; one-off
steps are the short remainders at events, or gaps. Breaks are found on the full-rate series and
kept through downsampling (``insert_breaks``), since a downsampled series has irregular steps.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

_RECURRING = 3
_GAP_FACTOR = 2.0


def regular_step(t: np.ndarray) -> float:
    """The longest output step that recurs in ``t`` (s); the longest step if none recurs."""
    dt = np.diff(np.asarray(t, dtype=float))
    dt = dt[np.isfinite(dt) & (dt > 0)]
    if dt.size == 0:
        return 0.0
    values, counts = np.unique(np.round(dt, 6), return_counts=True)
    recurring = values[counts >= _RECURRING]
    return float(recurring.max() if recurring.size else dt.max())


def gaps(t: np.ndarray) -> list[tuple[float, float]]:
    """``(start, end)`` of each time step of ``t`` longer than twice its regular step."""
    t = np.asarray(t, dtype=float)
    finite = t[np.isfinite(t)]
    if finite.size < 3:
        return []
    limit = _GAP_FACTOR * regular_step(finite)
    dt = np.diff(finite)
    where = np.nonzero(dt > limit)[0] if limit > 0 else np.array([], dtype=int)
    return [(float(finite[i]), float(finite[i + 1])) for i in where]


def insert_breaks(series: Mapping[str, np.ndarray], spans: list[tuple[float, float]],
                  time_key: str = "time_s") -> dict[str, np.ndarray]:
    """``series`` (float arrays) with a break row in each of ``spans``: time at the middle of
    the span, NaN in every other channel. Spans that hold a sample already are left alone."""
    out = {k: np.asarray(v, dtype=float) for k, v in series.items()}
    if not spans or time_key not in out:
        return out
    t = out[time_key]
    mids = [0.5 * (a + b) for a, b in spans
            if not np.any((t > a) & (t < b))]  # a sample in the span: already broken
    if not mids:
        return out
    at = np.searchsorted(t, mids)
    for key, values in out.items():
        fill = np.asarray(mids) if key == time_key else np.full(len(mids), np.nan)
        out[key] = np.insert(values, at, fill)
    return out


def break_gaps(series: Mapping[str, object], time_key: str = "time_s") -> dict[str, np.ndarray]:
    """A full-rate ``series`` with a break row in each of its gaps (``gaps``)."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in series.items() if _numeric(v)}
    if time_key not in arrays:
        return arrays
    return insert_breaks(arrays, gaps(arrays[time_key]), time_key)


def _numeric(values: object) -> bool:
    try:
        np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return False
    return True
