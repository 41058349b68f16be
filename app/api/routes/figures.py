"""Dashboard figures of a result, built server-side from the downsampled series."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Query
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlmodel import Session

from app.api.deps import DB, CallerDep, Id, SettingsDep
from app.models import ScenarioVersion
from app.problems import Problem
from app.services import jobs as jobs_svc
from app.services import results as svc
from app.settings import Settings

router = APIRouter(prefix="/results", tags=["results"])
_LIMIT_KEYS = ("max_q_Pa", "max_qalpha_Pa_deg")


class FigureOut(BaseModel):
    title: str
    figure: dict[str, Any]


def _limits(db: Session, team_id: int, job_id: int) -> dict[str, float]:
    """Path limits of the scenario's optimization problem, drawn on the q and Qα plot."""
    job = jobs_svc.get(db, team_id, job_id)
    version = db.get(ScenarioVersion, job.scenario_version_id)
    optimization = (version.content if version else {}).get("optimization") or {}
    path = optimization.get("path") or {}
    return {k: float(path[k]) for k in _LIMIT_KEYS if isinstance(path.get(k), int | float)}


def _channels(db: Session, settings: Settings, team_id: int, job_id: int) -> set[str]:
    import pyarrow.parquet as pq

    art = svc.artifact(db, team_id, job_id, svc.SERIES_FILE)
    return set(pq.read_schema(svc.artifact_path(settings, art)).names)


def _result_figures(db: Session, settings: Settings, team_id: int, job_id: int, job_type: str,
                    summary: dict[str, Any]) -> list:
    """Figures particular to a job type, from its own files (loads: loads.parquet and
    envelopes.parquet, as column lists)."""
    import pyarrow.parquet as pq

    from app.figures.web import RESULT_FIGURES

    def table(name: str) -> dict[str, list]:
        path = svc.artifact_path(settings, svc.artifact(db, team_id, job_id, name))
        return pq.read_table(path).to_pydict()

    return RESULT_FIGURES[job_type](table("loads.parquet"), table("envelopes.parquet"), summary)


def _summary_figures(db: Session, settings: Settings, team_id: int, job_id: int,
                     job_type: str) -> list:
    """Figures built from a result's full summary.json (linearize: margins, poles, Bode)."""
    import json

    from app.figures.web import SUMMARY_FIGURES

    path = svc.artifact_path(settings, svc.artifact(db, team_id, job_id, "summary.json"))
    return SUMMARY_FIGURES[job_type](json.loads(path.read_text()))


@router.get("/{job_id}/figures", response_model=list[FigureOut])
def figures(job_id: Id, db: DB, c: CallerDep, settings: SettingsDep,
            t0: Annotated[float | None, Query(allow_inf_nan=False)] = None,
            t1: Annotated[float | None, Query(allow_inf_nan=False)] = None,
            n: Annotated[int, Query(ge=3)] = 2000) -> JSONResponse:
    """``[{title, figure}]``: Plotly figures of the series between ``t0`` and ``t1`` (s),
    downsampled to about ``n`` points; time traces carry ``meta.channel`` and ``meta.scale``."""
    from app.figures.sixdof import CHANNELS as SIXDOF_CHANNELS
    from app.figures.web import FIGURE_CHANNELS, RESULT_FIGURES, SUMMARY_FIGURES, web_figures

    if n > settings.max_samples:
        raise Problem(422, f"n = {n} exceeds the limit of {settings.max_samples} samples",
                      errors=[{"path": "n", "message": f"must be <= {settings.max_samples}"}])
    result, _ = svc.get(db, c.team_id, job_id)
    available = _channels(db, settings, c.team_id, job_id)
    names = [ch for ch in FIGURE_CHANNELS + SIXDOF_CHANNELS if ch in available]
    data, units = svc.series(db, settings, c.team_id, job_id, names, t0, t1, n, "lttb")
    events = (result.summary or {}).get("events") or []
    built = web_figures(data, units, events, _limits(db, c.team_id, job_id))
    job = jobs_svc.get(db, c.team_id, job_id)
    if job.type in RESULT_FIGURES:
        built = _result_figures(db, settings, c.team_id, job_id, job.type,
                                result.summary or {}) + built
    elif job.type in SUMMARY_FIGURES:
        built = _summary_figures(db, settings, c.team_id, job_id, job.type) + built
    # The figures are plain JSON already: answer them without re-validating every sample.
    return JSONResponse([{"title": title, "figure": fig} for title, fig in built])
