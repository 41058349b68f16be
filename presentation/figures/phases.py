"""Flight phases on time figures: shaded bands named on hover, the powered-ascent window the
figures open on, and the insertion time the orbit figures start at.

Phases are the stretches between consecutive events. Named vertical labels piled up near
lift-off, where the events crowd; bands with the name in the hover label stay readable at any
zoom. A phase whose end event is called ``end of X`` is the phase ``X`` (the simulator names
the end of each guidance phase so).
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from presentation.figures import _style

BAND_FILLS = ("rgba(0, 114, 178, 0.07)", "rgba(230, 159, 0, 0.09)")
PHASE_AXIS = "y3"  # hidden axis of the hover trace, [0, 1]: its points sit at the plot's top
_HOVER_POINTS = 400
# The powered ascent is followed by a margin of this fraction of its duration (at least
# ``_MIN_MARGIN_S``) so that the last burnout does not sit on the plot's edge.
_MARGIN_FRACTION = 0.1
_MIN_MARGIN_S = 10.0
# A window that covers nearly all of the flight is no window: the figure shows it all.
_WHOLE_FLIGHT = 0.85


def phase_spans(events: Sequence[Mapping[str, Any]] | None, t_min: float, t_max: float
                ) -> list[tuple[str, float, float]]:
    """``(name, start, end)`` of each phase between ``t_min`` and ``t_max``."""
    inside = [(n, t) for n, t in _style.clean_events(events) if t_min < t < t_max]
    first = [(n, t) for n, t in _style.clean_events(events) if t <= t_min]
    marks = [first[-1] if first else ("start", t_min), *inside, ("end", t_max)]
    spans = []
    for (start_name, a), (end_name, b) in zip(marks, marks[1:], strict=False):
        if b <= a:
            continue
        if end_name.startswith("end of "):
            name = end_name[len("end of "):]
        elif end_name == "end":
            name = f"after {start_name}"
        else:
            name = f"{start_name} to {end_name}"
        spans.append((name, max(a, t_min), b))
    return spans


def _hover_trace(spans: list[tuple[str, float, float]], t_min: float, t_max: float
                 ) -> dict[str, Any]:
    """Invisible points along the plot's top, each with the name of its phase: the unified
    hover label then names the phase under the cursor (points every 1/400 of the span: the
    hover finds one within its 20 px)."""
    edges = [x for _, a, b in spans for x in (a + 1e-6 * (b - a), b - 1e-6 * (b - a))]
    x = np.unique(np.concatenate([np.linspace(t_min, t_max, _HOVER_POINTS), edges]))
    starts = np.array([a for _, a, _ in spans])
    index = np.clip(np.searchsorted(starts, x, side="right") - 1, 0, len(spans) - 1)
    labels = [html.escape(f"phase: {name} ({a:.1f} to {b:.1f} s)") for name, a, b in spans]
    return {"type": "scatter", "x": x, "y": np.ones(x.size), "text": [labels[i] for i in index],
            # an undrawn line: hover still finds its points, and the browser draws no marker
            # per point (hundreds of SVG nodes per figure slow the dashboard's draw)
            "mode": "lines", "yaxis": PHASE_AXIS, "name": "Phase", "showlegend": False,
            "line": {"width": 0, "color": _style.EVENT_COLOR},
            "hovertemplate": "%{text}<extra></extra>"}


def phase_marks(events: Sequence[Mapping[str, Any]] | None, t_min: float, t_max: float
                ) -> tuple[dict[str, Any], list[dict[str, Any]]] | None:
    """The layout entries and the trace that mark the phases on a time figure: bands in
    alternate colours, a dotted line at each event, and a hover trace that names them;
    ``None`` when there is no phase. Plain JSON, for ``timeseries.defer``."""
    spans = phase_spans(events, t_min, t_max)
    if not spans:
        return None
    shapes = [{"type": "rect", "xref": "x", "yref": "paper", "x0": a, "x1": b, "y0": 0.0,
               "y1": 1.0, "layer": "below", "line": {"width": 0},
               "fillcolor": BAND_FILLS[i % 2], "name": f"phase: {name}"}
              for i, (name, a, b) in enumerate(spans)]
    shapes += [{"type": "line", "xref": "x", "yref": "paper", "x0": t, "x1": t, "y0": 0.0,
                "y1": 1.0, "layer": "below", "name": f"event: {name}",
                "line": {"color": _style.EVENT_COLOR, "width": 1, "dash": "dot"}}
               for name, t in _style.clean_events(events) if t_min < t < t_max]
    layout = {"shapes": shapes, PHASE_AXIS.replace("y", "yaxis"): {
        "overlaying": "y", "range": [0, 1], "visible": False, "fixedrange": True}}
    return layout, [_hover_trace(spans, t_min, t_max)]


def _arcs(t: np.ndarray, thrust: np.ndarray) -> list[tuple[float, float]]:
    """``(start, end)`` of each run of samples with thrust; samples without a value (the
    break rows of gaps) are skipped, not taken for a coast."""
    ok = np.isfinite(thrust) & np.isfinite(t)
    t, thrust = t[ok], thrust[ok]
    on = thrust > 0
    edges = np.diff(np.concatenate([[0], on.astype(int), [0]]))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
    return [(float(t[a]), float(t[b])) for a, b in zip(starts, ends, strict=True)]


def ascent_end(series: Mapping[str, Any]) -> float | None:
    """End of the powered ascent (s): the end of the first burn that a coast longer than the
    flight so far follows (a parking or transfer coast; staging gaps are short), or of the
    last burn. ``None`` without a thrust channel."""
    if "thrust_N" not in series or series.get("thrust_N") is None:
        return None
    t = np.asarray(series["time_s"], dtype=float)
    arcs = _arcs(t, np.asarray(series["thrust_N"], dtype=float))
    if not arcs:
        return None
    t_end = float(np.nanmax(t))
    t0 = arcs[0][0]
    for i, (_, end) in enumerate(arcs):
        following = (arcs[i + 1][0] if i + 1 < len(arcs) else t_end) - end
        if following > end - t0:
            return end
    return arcs[-1][1]


def ascent_window(series: Mapping[str, Any], t_min: float, t_max: float
                  ) -> tuple[float, float] | None:
    """``(lift-off, last burnout of the ascent + margin)``, or ``None`` when that is nearly
    the whole flight (or unknown)."""
    end = ascent_end(series)
    if end is None or not math.isfinite(end):
        return None
    stop = end + max(_MARGIN_FRACTION * (end - t_min), _MIN_MARGIN_S)
    if t_max <= t_min or (stop - t_min) >= _WHOLE_FLIGHT * (t_max - t_min):
        return None
    return t_min, stop


def open_on(window: tuple[float, float]) -> dict[str, Any]:
    """Layout entries that open a time figure on ``window`` and name it in ``layout.meta``:
    the page's range toolbar (``rangeToolbar`` of frontend/js/plots.js, and the report's
    inline copy) switches every figure that has one between it and the whole flight. One
    toolbar for the page rather than buttons in each figure: one click switches every plot, and
    no figure lays out buttons of its own (benchmarks/dashboard_draw.py measures the draw)."""
    return {"xaxis": {"range": list(window), "autorange": False},
            "meta": {"window": list(window)}}


def insertion_time(series: Mapping[str, Any]) -> float | None:
    """Time (s) from which osculating elements describe an orbit: the end of the powered
    ascent when the run goes on after it, else the first sample with perigee above the
    surface; ``math.inf`` when neither (no orbit: nothing to draw); ``None`` without the
    channels to tell."""
    t = np.asarray(series["time_s"], dtype=float)
    end = ascent_end(series)
    if end is not None and end < float(np.nanmax(t)):
        return end
    perigee = series.get("perigee_alt_m")
    if perigee is None:
        return None
    above = np.nonzero(np.asarray(perigee, dtype=float) >= 0.0)[0]
    return float(t[above[0]]) if above.size else math.inf
