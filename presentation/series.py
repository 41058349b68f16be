"""The series of a result's trajectory file, read back for plotting: a time window of chosen
channels, downsampled, with a break row in each gap so that no line is drawn across it."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from presentation.downsample import downsample
from presentation.figures.gaps import gaps, insert_breaks

SERIES_FILE = "trajectory.parquet"


class UnknownChannels(KeyError):
    """Channels asked for that the file does not hold (``names``)."""

    def __init__(self, names: list[str]):
        super().__init__(", ".join(names))
        self.names = names


def _read(path: Path, names: list[str] | None) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    available = schema.names
    if names is not None:
        unknown = [n for n in names if n not in available]
        if unknown:
            raise UnknownChannels(unknown)
    cols = available if names is None else ["time_s", *[n for n in names if n != "time_s"]]
    table = pq.read_table(path, columns=cols)
    units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
    return {c: table.column(c).to_numpy() for c in cols}, units


def read_series(path: Path, names: list[str] | None, t0: float | None, t1: float | None, n: int,
                method: str, timings: dict[str, float] | None = None):
    """Channels ``names`` (all when ``None``) of the Parquet file ``path`` between ``t0`` and
    ``t1``, downsampled to about ``n`` samples, as lists (``None`` for non-finite), and their
    units. ``timings`` gets the seconds spent reading (``read``) and downsampling
    (``downsample``). Each gap of the series (``presentation.figures.gaps``) holds a break row
    (time in its middle, every channel ``None``), so no plot of the samples draws a line across
    it. A name the file lacks raises ``UnknownChannels``."""
    started = time.perf_counter()
    data, units = _read(path, names)
    read = time.perf_counter()
    t = data["time_s"]
    mask = np.ones(len(t), dtype=bool)
    if t0 is not None:
        mask &= t >= t0
    if t1 is not None:
        mask &= t <= t1
    data = {k: np.asarray(v, dtype=float)[mask] for k, v in data.items()}
    spans = gaps(data["time_s"])  # on the full-rate series: a downsampled one steps irregularly
    data = insert_breaks(downsample(data, n, method), spans)
    clean = {k: [x if math.isfinite(x) else None for x in v.tolist()] for k, v in data.items()}
    if timings is not None:
        timings["read"] = read - started
        timings["downsample"] = time.perf_counter() - read
    return clean, units
