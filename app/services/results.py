"""Results and artifacts of a team's jobs, and the series read back from Parquet."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
from sqlmodel import Session, select

from app.figures.gaps import gaps, insert_breaks
from app.models import Artifact, Result
from app.problems import Problem
from app.services import jobs
from app.services.artifacts import ArtifactStore
from app.services.downsample import downsample
from app.settings import Settings

_MEDIA = {".parquet": "application/vnd.apache.parquet", ".csv": "text/csv",
          ".mat": "application/x-matlab-data", ".json": "application/json",
          ".gz": "application/gzip"}
SERIES_FILE = "trajectory.parquet"
# An HTML report is self-contained (plotly.js and its data inline). Served inline, it runs in a
# sandbox of its own origin that may load nothing, so it can neither reach the API with the
# viewer's session nor call another host.
REPORT_CSP = ("sandbox allow-scripts; default-src 'none'; script-src 'unsafe-inline'; "
              "style-src 'unsafe-inline'; img-src data: blob:; font-src data:; "
              "base-uri 'none'; form-action 'none'; frame-ancestors 'self'")


def is_report(name: str) -> bool:
    return Path(name).suffix == ".html"


def media_type(name: str) -> str:
    return _MEDIA.get(Path(name).suffix, "application/octet-stream")


def get(db: Session, team_id: int, job_id: int) -> tuple[Result, list[Artifact]]:
    job = jobs.get(db, team_id, job_id)
    result = db.exec(select(Result).where(Result.job_id == job.id)).first()
    if result is None:
        raise Problem(404, f"job {job_id} has no result (state {job.state})")
    rows = db.exec(select(Artifact).where(Artifact.result_id == result.id)
                   .order_by(Artifact.id)).all()
    return result, list(rows)


def artifact_out(job_id: int, a: Artifact):
    from app.api.schemas.results import ArtifactOut

    return ArtifactOut(name=a.name, kind=a.kind, sha256=a.sha256, size=a.size,
                       url=f"/api/v1/results/{job_id}/artifacts/{a.name}")


def artifact(db: Session, team_id: int, job_id: int, name: str) -> Artifact:
    _, rows = get(db, team_id, job_id)
    for a in rows:
        if a.name == name:
            return a
    raise Problem(404, f"job {job_id} has no artifact {name!r}")


def artifact_path(settings: Settings, art: Artifact) -> Path:
    path = ArtifactStore(settings.artifact_root).resolve(art.path)
    if not path.is_file():
        raise Problem(410, f"the file of artifact {art.name!r} is gone")
    return path


def _read(path: Path, names: list[str] | None) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    available = schema.names
    if names is not None:
        unknown = [n for n in names if n not in available]
        if unknown:
            raise Problem(422, f"unknown channel(s): {', '.join(unknown)}",
                          errors=[{"path": "channels", "message": f"unknown: {n}"}
                                  for n in unknown])
    cols = available if names is None else ["time_s", *[n for n in names if n != "time_s"]]
    table = pq.read_table(path, columns=cols)
    units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
    return {c: table.column(c).to_numpy() for c in cols}, units


def series(db: Session, settings: Settings, team_id: int, job_id: int, names: list[str] | None,
           t0: float | None, t1: float | None, n: int, method: str,
           timings: dict[str, float] | None = None):
    """Channels ``names`` (all when ``None``) of a job's trajectory, as ``read_series``, and
    the channels' descriptions (so a chooser can say what a channel is)."""
    art = artifact(db, team_id, job_id, SERIES_FILE)
    path = artifact_path(settings, art)
    data, units = read_series(path, names, t0, t1, n, method, timings)
    return data, units, _descriptions(path, data.keys())


def _descriptions(path: Path, names) -> dict[str, str]:
    """The ``description`` metadata of the channels ``names`` of the Parquet file ``path``."""
    import pyarrow.parquet as pq

    schema = pq.read_schema(path)
    out = {}
    for name in names:
        meta = schema.field(name).metadata or {}
        if meta.get(b"description"):
            out[name] = meta[b"description"].decode()
    return out


def read_series(path: Path, names: list[str] | None, t0: float | None, t1: float | None, n: int,
                method: str, timings: dict[str, float] | None = None):
    """Channels ``names`` (all when ``None``) of the Parquet file ``path`` between ``t0`` and
    ``t1``, downsampled to about ``n`` samples, as lists (``None`` for non-finite), and their
    units. ``timings`` gets the seconds spent reading (``read``) and downsampling
    (``downsample``). Each gap of the series (``app.figures.gaps``) holds a break row (time in
    its middle, every channel ``None``), so no plot of the samples draws a line across it."""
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
