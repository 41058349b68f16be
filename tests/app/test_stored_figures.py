"""A simulate job stores the dashboard's first figures when it finishes; the figures route
answers them as they are, and they are the figures an on-demand build gives."""

from __future__ import annotations

import gzip
import hashlib
import json

from sqlmodel import Session, select

from presentation import dashboard
from storage.artifacts import ArtifactStore
from storage.models import Artifact, Result
from support.jobs import DONE, make_job
from support.scenarios import small
from worker.execute import execute_job

STORED = dashboard.artifact_name(dashboard.FIRST_POINTS)


def _job(engine, settings, team_id: int, options: dict | None = None) -> int:
    content = small()
    content["mission"]["max_duration_s"] = 40.0
    content.setdefault("optimization", {})["path"] = {"max_q_Pa": 45000.0}
    job_id = make_job(engine, team_id, content, "simulate", options, name="stored figures")
    assert execute_job(engine, settings, job_id) in DONE
    return job_id


def _artifact(engine, job_id: int, name: str) -> Artifact | None:
    with Session(engine) as db:
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
        return db.exec(select(Artifact).where(Artifact.result_id == result.id,
                                              Artifact.name == name)).first()


def _figures(client, job_id: int, headers: dict) -> tuple[bytes, str]:
    client.app.state.figures = None  # a new cache: the next answer is read or built
    r = client.get(f"/api/v1/results/{job_id}/figures", params={"n": dashboard.FIRST_POINTS},
                   headers={**headers, "Accept-Encoding": "identity"})
    assert r.status_code == 200, r.text
    return r.content, r.headers["server-timing"]


def test_a_finished_sixdof_job_has_its_figures(settings, db_engine, member):
    m = member()
    job_id = _job(db_engine, settings, m.team_id, {"dof": 6})
    art = _artifact(db_engine, job_id, STORED)
    assert art is not None and art.kind == "figures"
    path = ArtifactStore(settings.artifact_root).resolve(art.path)
    assert hashlib.sha256(path.read_bytes()).hexdigest() == art.sha256
    assert path.stat().st_size == art.size
    titles = [f["title"] for f in json.loads(gzip.decompress(path.read_bytes()))]
    for title in ("TVC", "Slosh", "Bending", "Body rates and attitude errors"):
        assert title in titles, titles


def test_the_route_serves_the_stored_figures_as_built_on_demand(client, settings, db_engine,
                                                                member):
    """With the stored figures the route reads them (``stored``); without them it builds the
    same bytes (``build``), and both carry the same ETag."""
    m = member()
    for options in ({"dof": 6}, None):  # 6-DoF and 3-DoF
        job_id = _job(db_engine, settings, m.team_id, options)
        stored, timing = _figures(client, job_id, m.headers)
        assert "stored;dur=" in timing and "build" not in timing
        with Session(db_engine) as db:
            db.delete(db.get(Artifact, _artifact(db_engine, job_id, STORED).id))
            db.commit()
        built, timing = _figures(client, job_id, m.headers)
        assert "build;dur=" in timing and "stored" not in timing
        assert stored == built


def test_stored_figures_answer_the_whole_run_only(client, settings, db_engine, member):
    m = member()
    job_id = _job(db_engine, settings, m.team_id)
    url = f"/api/v1/results/{job_id}/figures"
    window = client.get(url, params={"n": dashboard.FIRST_POINTS, "t0": 10, "t1": 20},
                        headers=m.headers)
    assert "build;dur=" in window.headers["server-timing"]
    other_n = client.get(url, params={"n": 500}, headers=m.headers)
    assert "build;dur=" in other_n.headers["server-timing"]
    whole = client.get(url, params={"n": dashboard.FIRST_POINTS}, headers=m.headers)
    assert "stored;dur=" in whole.headers["server-timing"]
    assert whole.headers["content-encoding"] == "gzip"
    assert client.get(url, params={"n": dashboard.FIRST_POINTS},
                      headers={**m.headers, "If-None-Match": whole.headers["etag"]}
                      ).status_code == 304


def test_unreadable_stored_figures_are_built_instead(client, settings, db_engine, member):
    m = member()
    job_id = _job(db_engine, settings, m.team_id)
    art = _artifact(db_engine, job_id, STORED)
    ArtifactStore(settings.artifact_root).resolve(art.path).write_bytes(b"not gzip")
    body, timing = _figures(client, job_id, m.headers)
    assert "build;dur=" in timing and body.startswith(b'[{"title":')


def test_a_figure_failure_does_not_fail_the_simulation(settings, db_engine, member,
                                                       monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("no figures today")

    monkeypatch.setattr(dashboard, "write_figures", broken)
    m = member()
    job_id = _job(db_engine, settings, m.team_id)
    assert _artifact(db_engine, job_id, STORED) is None
    assert _artifact(db_engine, job_id, "trajectory.parquet") is not None


def test_figures_stored_by_other_builders_are_built_again(client, settings, db_engine, member):
    """A job stored its figures under the FIGURES_VERSION of its day: another version's file
    is left alone, and the figures are built with today's builders."""
    m = member()
    job_id = _job(db_engine, settings, m.team_id)
    with Session(db_engine) as db:
        art = db.get(Artifact, _artifact(db_engine, job_id, STORED).id)
        art.name = f"figures-{dashboard.FIRST_POINTS}-v{dashboard.FIGURES_VERSION - 1}.json.gz"
        db.add(art)
        db.commit()
    _, timing = _figures(client, job_id, m.headers)
    assert "build;dur=" in timing and "stored" not in timing
