"""Horizontal wind profile in the local north-east-down frame N.

The profile is tabulated against geometric altitude. Direction follows the
meteorological convention: the direction the wind blows FROM, clockwise from north
(WMO, Guide to Meteorological Instruments and Methods of Observation, WMO-No. 8,
ch. 5). A wind "from" direction d with speed V therefore moves air toward d + 180 deg:

    v_north = -V cos(d),    v_east = -V sin(d),    v_down = 0.

The north and east components (not speed and angle) are interpolated linearly in
altitude with casadi 'linear' interpolants; the wind is held constant beyond the ends
of the table. Everything is casadi-compatible: ``h`` and ``scale`` may be symbols.
Units: m, m/s, degrees in the table (as in the scenario spec).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np

from engine.tables import lookup


@lru_cache(maxsize=64)
def _components(
    alt_m: tuple[float, ...], speed_m_s: tuple[float, ...], direction_deg: tuple[float, ...]
) -> tuple[list[float], list[float]]:
    """The (north, east) [m/s] columns of one wind table, checked once per table."""
    if not (len(alt_m) == len(speed_m_s) == len(direction_deg)) or len(alt_m) < 2:
        raise ValueError("wind table: altitude, speed and direction need the same length >= 2")
    if any(b <= a for a, b in zip(alt_m, alt_m[1:], strict=False)):
        raise ValueError("wind table: altitudes must be strictly increasing")
    direction = np.radians(np.asarray(direction_deg, float))
    speed = np.asarray(speed_m_s, float)
    return (-speed * np.cos(direction)).tolist(), (-speed * np.sin(direction)).tolist()


def wind_ned(
    h: Any,
    alt_m: Sequence[float],
    speed_m_s: Sequence[float],
    direction_deg: Sequence[float],
    scale: Any = 1.0,
    form: str = "auto",
) -> Any:
    """Wind velocity in N [m/s] (3x1: north, east, down = 0) at geometric altitude h [m].

    ``alt_m`` [m] strictly increasing, ``speed_m_s`` [m/s], ``direction_deg`` [deg] the
    direction the wind blows from, clockwise from north; ``scale`` [-] multiplies the
    speed (may be a casadi symbol). Constant beyond the ends of the table; ``form`` of the
    lookup (``engine.tables``).
    """
    alt = tuple(float(v) for v in alt_m)
    north_col, east_col = _components(
        alt, tuple(float(v) for v in speed_m_s), tuple(float(v) for v in direction_deg)
    )
    north, east = lookup("wind", alt, [north_col, east_col], h, form)
    return ca.vertcat(scale * north, scale * east, 0.0 * h)


def wind_from_spec(h: Any, wind_spec: Any, scale: Any = None, form: str = "auto") -> Any:
    """``wind_ned`` for an ``engine.spec.environment.Wind``; ``scale`` defaults to its scale."""
    return wind_ned(
        h,
        wind_spec.altitude_m,
        wind_spec.speed_m_s,
        wind_spec.direction_deg,
        wind_spec.scale if scale is None else scale,
        form,
    )


def wind_ned_np(
    h: Any,
    alt_m: Sequence[float],
    speed_m_s: Sequence[float],
    direction_deg: Sequence[float],
    scale: float = 1.0,
) -> np.ndarray:
    """numpy wrapper of wind_ned: altitudes (N,) [m] -> wind velocities N x 3 [m/s] in N."""
    hv = np.atleast_1d(np.asarray(h, float))
    north_col, east_col = _components(
        tuple(float(v) for v in alt_m),
        tuple(float(v) for v in speed_m_s),
        tuple(float(v) for v in direction_deg),
    )
    hc = np.clip(hv, alt_m[0], alt_m[-1])
    north = np.interp(hc, alt_m, north_col)
    east = np.interp(hc, alt_m, east_col)
    return scale * np.column_stack([north, east, np.zeros_like(hv)])
