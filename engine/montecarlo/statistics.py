"""Campaign statistics: moments, percentiles, extremes, Spearman correlations, envelopes."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from scipy import stats


def _f(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def describe(values: np.ndarray, samples: np.ndarray, percentiles: list[float]) -> dict[str, Any]:
    """Statistics of one column over the samples where it is finite."""
    ok = np.isfinite(values)
    v, k = values[ok], samples[ok]
    out: dict[str, Any] = {"n": int(v.size)}
    if v.size == 0:
        return out | {"mean": None, "std": None, "min": None, "max": None}
    mean = float(v.mean())
    std = float(v.std(ddof=1)) if v.size > 1 else 0.0
    out |= {
        "mean": _f(mean), "std": _f(std),
        "min": _f(v.min()), "min_sample": int(k[np.argmin(v)]),
        "max": _f(v.max()), "max_sample": int(k[np.argmax(v)]),
        "mean_minus_3sigma": _f(mean - 3 * std), "mean_plus_3sigma": _f(mean + 3 * std),
        "percentiles": {f"p{q:g}": _f(np.percentile(v, q)) for q in percentiles},
    }
    return out


def spearman(inputs: np.ndarray, outputs: np.ndarray) -> np.ndarray:
    """Spearman rank correlation of every input column with every output column (P x M).

    Rows with a non-finite output are left out of that output's correlations; a constant
    column gives NaN.
    """
    n_in, n_out = inputs.shape[1], outputs.shape[1]
    rho = np.full((n_in, n_out), np.nan)
    for j in range(n_out):
        ok = np.isfinite(outputs[:, j]) & np.all(np.isfinite(inputs), axis=1)
        if ok.sum() < 3:
            continue
        ry = stats.rankdata(outputs[ok, j])
        if np.ptp(ry) == 0:
            continue
        for i in range(n_in):
            rx = stats.rankdata(inputs[ok, i])
            if np.ptp(rx) > 0:
                rho[i, j] = float(np.corrcoef(rx, ry)[0, 1])
    return rho


def tornado(rho: np.ndarray, input_names: list[str], output_names: list[str]) -> dict:
    """Per output: inputs sorted by |Spearman rho|, largest first."""
    out = {}
    for j, name in enumerate(output_names):
        rows = [(input_names[i], float(rho[i, j])) for i in range(len(input_names))
                if math.isfinite(rho[i, j])]
        rows.sort(key=lambda r: -abs(r[1]))
        out[name] = [{"parameter": p, "spearman": r} for p, r in rows]
    return out


def envelope_percentiles(curves: np.ndarray, percentiles: list[float]) -> dict[str, np.ndarray]:
    """Percentiles across samples (axis 0) at each grid time, ignoring NaN (ended runs)."""
    data = np.asarray(curves, dtype=float)
    if data.shape[0] == 0:
        return {f"p{q:g}": np.full(data.shape[1:], np.nan) for q in percentiles}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns give NaN
        return {f"p{q:g}": np.nanpercentile(data, q, axis=0) for q in percentiles}
