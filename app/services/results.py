"""Results and artifacts of a team's jobs, and the series read back from Parquet."""

from __future__ import annotations

from pathlib import Path

from sqlmodel import Session, select

from app.problems import Problem
from app.services import jobs
from contract.settings import Settings
from presentation.series import SERIES_FILE, UnknownChannels, read_series
from storage.artifacts import ArtifactStore
from storage.models import Artifact, Result

_MEDIA = {".parquet": "application/vnd.apache.parquet", ".csv": "text/csv",
          ".mat": "application/x-matlab-data", ".json": "application/json",
          ".gz": "application/gzip"}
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


def series(db: Session, settings: Settings, team_id: int, job_id: int, names: list[str] | None,
           t0: float | None, t1: float | None, n: int, method: str,
           timings: dict[str, float] | None = None):
    """Channels ``names`` (all when ``None``) of a job's trajectory, as ``read_series``, and
    the channels' descriptions (so a chooser can say what a channel is)."""
    art = artifact(db, team_id, job_id, SERIES_FILE)
    path = artifact_path(settings, art)
    try:
        data, units = read_series(path, names, t0, t1, n, method, timings)
    except UnknownChannels as err:
        raise Problem(422, f"unknown channel(s): {', '.join(err.names)}",
                      errors=[{"path": "channels", "message": f"unknown: {n}"}
                              for n in err.names]) from None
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
