"""Regular axis ticks and tick labels at the digits the data's span calls for.

Plotly picks ticks and their labels from the axis range it autoranges to; a histogram's bin
edges computed in floating point then printed as "495.000000002", and an axis overlaying
another (the margins figure's phase margin over its gain margin) took ticks that did not
fall on round values. Here the step is a round number (1, 2, 2.5 or 5 times a power of ten)
chosen for about ``n`` ticks over the span, and a label shows the digits of that step, no
more.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

_MANTISSAS = (1.0, 2.0, 2.5, 5.0, 10.0)


def _finite(values: Iterable[Any]) -> list[float]:
    out = []
    for v in values:
        try:
            f = float(v)
        except (TypeError, ValueError):
            continue
        if math.isfinite(f):
            out.append(f)
    return out


def nice_step(span: float, n: int = 6) -> float:
    """A round step giving about ``n`` intervals over ``span`` (> 0)."""
    raw = span / max(n, 1)
    power = 10.0 ** math.floor(math.log10(raw))
    return next(m * power for m in _MANTISSAS if m * power >= raw * 0.999)


def digits(step: float) -> int:
    """Decimals that tell ticks ``step`` apart: 0 for 1 or 20, 1 for 0.5, 2 for 0.25."""
    for d in range(0, 12):
        if abs(round(step, d) - step) <= 1e-9 * abs(step):
            return d
    return 12


def tickformat(values: Iterable[Any], n: int = 6) -> str:
    """A d3 ``tickformat`` for an axis over ``values``: the decimals of its tick step."""
    finite = _finite(values)
    span = max(finite) - min(finite) if finite else 0.0
    if not span > 0:
        scale = abs(finite[0]) if finite and finite[0] else 1.0
        span = scale * 1e-3
    return f",.{digits(nice_step(span, n))}f"


def finer(fmt: str) -> str:
    """The ``tickformat`` ``fmt`` with one decimal more: a hover label inside a tick step."""
    d = int(fmt.rsplit(".", 1)[1].rstrip("f"))
    return f",.{d + 1}f"


def regular_axis(values: Iterable[Any], n: int = 6) -> dict[str, Any]:
    """Axis entries for linear ticks on round values over ``values`` (the data and any line
    the axis must show), with the range on whole steps; ``{}`` without finite values."""
    finite = _finite(values)
    if not finite:
        return {}
    lo, hi = min(finite), max(finite)
    if hi - lo <= 0:
        lo, hi = lo - 1.0, hi + 1.0
    pad = 0.04 * (hi - lo)  # a marker at the extreme is drawn whole, not cut at the edge
    lo, hi = lo - pad, hi + pad
    step = nice_step(hi - lo, n)
    start, stop = math.floor(lo / step) * step, math.ceil(hi / step) * step
    if stop - start < step * 1.5:
        stop += step
    return {"tickmode": "linear", "tick0": 0.0, "dtick": step, "range": [start, stop],
            "autorange": False, "tickformat": f",.{digits(step)}f"}
