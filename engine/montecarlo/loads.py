"""Loads in a campaign: each sample's station loads on its own trajectory (``engine.loads``).

When the scenario has a ``loads`` section, every sample that ran gets ``compute_loads`` with the
sample's scenario (its dispersed values applied) on the sample's trajectory. The sample's
summary gains ``loads``:

- ``max_indicator``, ``min_margin_of_safety``, ``qalpha_indicator``, ``critical_station_m``:
  scalars, so requirements such as ``loads.max_indicator <= 1`` evaluate and the values become
  campaign columns (``LOADS_NAMES``);
- ``station_m`` and ``station_indicator``: the peak indicator at each station (over the analysis
  times and the gust cases) on the campaign's station grid, the nominal scenario's. Lists, which
  the requirement language does not read; the campaign keeps them as a samples x stations array
  for its per-station percentile envelope.

The gust cases are recomputed for every sample: they are a small part of ``compute_loads``'s
time, so skipping them would save little and lose the governing case of most stations.
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np

log = logging.getLogger(__name__)

LOADS_KEYS = ("max_indicator", "min_margin_of_safety", "qalpha_indicator",
              "critical_station_m")
LOADS_NAMES = tuple(f"loads.{k}" for k in LOADS_KEYS)
LOADS_ERRORS = (FloatingPointError, ArithmeticError, ValueError, RuntimeError)


def station_grid_m(scenario) -> np.ndarray:
    """The station nodes of the scenario's loads model (``engine.loads.distribution``)."""
    from engine.loads.distribution import station_grid

    return np.asarray(station_grid(scenario.loads).x_m, dtype=float)


def _number(v: Any) -> float:
    return math.nan if v is None else float(v)


def _listed(a: np.ndarray) -> list[float | None]:
    return [float(v) if math.isfinite(v) else None for v in np.asarray(a, dtype=float)]


def sample_loads(scenario, trajectory, station_m: np.ndarray) -> dict[str, Any]:
    """The ``loads`` summary entry of one sample (see the module docstring).

    A loads computation that fails leaves NaN (None) values and a ``message``; the sample's run
    itself stands.
    """
    from engine.loads.indicators import peaks
    from engine.loads.run import compute_loads

    try:
        res = compute_loads(scenario, trajectory)
    except LOADS_ERRORS as err:
        log.info("loads of a sample failed: %s", err)
        out: dict[str, Any] = {k: None for k in LOADS_KEYS}
        return out | {"station_m": _listed(station_m),
                      "station_indicator": [None] * len(station_m), "message": str(err)}
    peak, _ = peaks(res.indicator)
    if res.station_m.shape != station_m.shape or not np.array_equal(res.station_m, station_m):
        peak = np.interp(station_m, res.station_m, peak)  # a dispersed station model
    s = res.summary
    crit = s.get("critical") or {}
    return {"max_indicator": s["max_indicator"], "min_margin_of_safety": s["min_margin_of_safety"],
            "qalpha_indicator": s["qalpha_indicator"],
            "critical_station_m": crit.get("station_m"), "station_m": _listed(station_m),
            "station_indicator": _listed(peak)}


def station_row(summary: dict[str, Any], n_stations: int) -> np.ndarray:
    """The per-station peak indicators of a sample's summary (NaN where missing)."""
    entry = summary.get("loads") or {}
    values = entry.get("station_indicator")
    if values is None or len(values) != n_stations:
        return np.full(n_stations, math.nan)
    return np.array([_number(v) for v in values], dtype=float)
