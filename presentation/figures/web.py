"""Figures for the web dashboard: the report's figures, each time trace tagged with its channel.

The browser re-queries ``/results/{job}/series`` for a zoomed time window and redraws a trace
from its channel; ``meta.channel`` and ``meta.scale`` (display value = channel value * scale)
say which channel and which unit conversion a trace shows. The builders stay untouched: the
channel of a trace is found by matching its samples against the series.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from presentation.figures.trajectory import dashboard_figures

_SCALES = (1.0, 1e-3, 180.0 / math.pi)
# The channels the dashboard builders draw (tests/app/test_figures_web.py checks the list), so
# the server downsamples just these rather than every channel of a result.
FIGURE_CHANNELS = (
    "alt_m", "speed_I_m_s", "speed_E_m_s", "downrange_m", "lat_deg", "lon_deg", "q_Pa",
    "qalpha_Pa_deg", "mach", "pitch_deg", "yaw_deg", "alpha_deg", "flight_path_angle_deg",
    "n_axial_g", "n_normal_g", "mass_kg", "thrust_N", "drag_N", "perigee_alt_m", "apogee_alt_m",
    "inc_deg",
)


def _floats(values: Any) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def _match(y: np.ndarray, series: Mapping[str, np.ndarray]) -> tuple[str, float] | None:
    finite = np.isfinite(y)
    if not finite.any():
        return None
    k = int(np.argmax(finite))  # a first finite sample: a cheap test before the full one
    for key, values in series.items():
        if key == "time_s" or values.shape != y.shape:
            continue
        for scale in _SCALES:
            probe = values[k] * scale
            if not (math.isfinite(probe) and abs(probe - y[k]) <= 1e-9 * abs(probe)):
                continue
            scaled = values * scale  # a trace may hide samples (``meta.mask``): y NaN there
            if np.isfinite(scaled[finite]).all() and np.allclose(
                    y[finite], scaled[finite], rtol=1e-9, atol=0.0):
                return key, scale
    return None


def tag_channels(figure: dict[str, Any], series: Mapping[str, Sequence[float | None]]) -> None:
    """Set ``meta.channel``/``meta.scale`` on the traces of ``figure`` drawn against time."""
    arrays = {k: _floats(v) for k, v in series.items()}
    t = arrays.get("time_s")
    if t is None:
        return
    for trace in figure.get("data", []):
        x, y = trace.get("x"), trace.get("y")
        if x is None or y is None or len(x) != t.size or len(y) != t.size:
            continue
        if not np.allclose(_floats(x), t, equal_nan=True):
            continue
        found = _match(_floats(y), arrays)
        if found is not None:
            meta = dict(trace.get("meta") or {})
            meta.update(channel=found[0], scale=found[1])
            trace["meta"] = meta


def web_figures(series: Mapping[str, Sequence[float | None]], units: Mapping[str, str],
                events: Sequence[Mapping[str, Any]], limits: Mapping[str, float] | None = None,
                ) -> list[tuple[str, dict[str, Any]]]:
    """``dashboard_figures`` with channel tags on the time traces."""
    figures = dashboard_figures(series, units, events, limits)
    for _, figure in figures:
        tag_channels(figure, series)
    return figures
