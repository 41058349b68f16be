"""Downsampling of time series for plotting: min-max buckets and LTTB."""

from __future__ import annotations

import numpy as np


def _edges(n: int, buckets: int) -> np.ndarray:
    return np.linspace(0, n, buckets + 1).astype(int)


def minmax_indices(y: np.ndarray, n: int) -> np.ndarray:
    """Indices keeping, per bucket, the first, min, max and last sample (at most ``n``)."""
    size = len(y)
    if size <= n:
        return np.arange(size)
    buckets = max(n // 4, 1)
    keep = []
    for lo, hi in zip(_edges(size, buckets)[:-1], _edges(size, buckets)[1:], strict=True):
        if hi <= lo:
            continue
        seg = y[lo:hi]
        keep += [lo, lo + int(np.nanargmin(seg)) if np.isfinite(seg).any() else lo,
                 lo + int(np.nanargmax(seg)) if np.isfinite(seg).any() else lo, hi - 1]
    return np.unique(np.asarray(keep))


def lttb_indices(x: np.ndarray, y: np.ndarray, n: int) -> np.ndarray:
    """Largest-Triangle-Three-Buckets (Steinarsson 2013): ``n`` indices, ends included."""
    size = len(y)
    if size <= n or n < 3:
        return np.arange(size) if size <= n else np.array([0, size - 1])
    edges = np.linspace(1, size - 1, n - 1).astype(int)
    out = np.empty(n, dtype=int)
    out[0], out[-1] = 0, size - 1
    a = 0
    for i in range(n - 2):
        lo, hi = edges[i], max(edges[i + 1], edges[i] + 1)
        nlo, nhi = edges[i + 1], edges[i + 2] if i + 2 < len(edges) else size
        nhi = max(nhi, nlo + 1)
        cx, cy = x[nlo:nhi].mean(), y[nlo:nhi].mean()
        area = np.abs((x[a] - cx) * (y[lo:hi] - y[a]) - (x[a] - x[lo:hi]) * (cy - y[a]))
        a = lo + int(np.nanargmax(area)) if np.isfinite(area).any() else lo
        out[i + 1] = a
    return np.unique(out)


def downsample(series: dict[str, np.ndarray], n: int, method: str,
               x_name: str = "time_s") -> dict[str, np.ndarray]:
    """Downsample every channel on a shared set of indices (union over channels)."""
    x = series[x_name]
    if len(x) <= n:
        return series
    idx: set[int] = set()
    ys = [v for k, v in series.items() if k != x_name] or [x]
    per = max(n // len(ys), 4)
    for y in ys:
        sel = lttb_indices(x, y, per) if method == "lttb" else minmax_indices(y, per)
        idx.update(sel.tolist())
    keep = np.array(sorted(idx))
    return {k: v[keep] for k, v in series.items()}
