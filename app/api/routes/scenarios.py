"""Scenarios: create, read, list, update (new immutable version), delete, versions, diff."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Query, Request, Response
from pydantic import TypeAdapter
from sqlalchemy.exc import IntegrityError
from sqlmodel import Session, select

from app.api.deps import (
    DB,
    MAX_ID,
    CallerDep,
    EditorDep,
    Id,
    Limit,
    Offset,
    SettingsDep,
    run_read,
)
from app.api.openapi import problem_responses
from app.api.schemas.scenarios import (
    DiffOut,
    ScenarioHead,
    ScenarioIn,
    ScenarioItem,
    ScenarioOut,
    ScenarioPage,
    Validation,
    VersionOut,
)
from app.problems import Problem
from app.services import scenarios as svc
from app.services.diff import json_diff
from app.services.figcache import Entry
from storage.models import Scenario, ScenarioVersion
from storage.models.base import utcnow

router = APIRouter(tags=["scenarios"])
VersionNo = Annotated[int, Query(ge=1, le=MAX_ID)]


def _out(scn: Scenario, ver: ScenarioVersion) -> ScenarioOut:
    return ScenarioOut(id=scn.id, name=scn.name, team_id=scn.team_id, created_at=scn.created_at,
                       updated_at=scn.updated_at, content=ver.content,
                       version=VersionOut(**ver.model_dump()))


@router.get("/schema")
def schema() -> dict[str, Any]:
    """The scenario JSON Schema (every number states its unit)."""
    from engine.spec import json_schema

    return json_schema()


@router.post("/scenarios/validate")
def validate(content: Annotated[dict[str, Any], Body()], c: CallerDep,
             settings: SettingsDep) -> Validation:
    """Validate scenario JSON without saving it (the body is the scenario itself)."""
    try:
        scn = svc.check_content(content, settings.max_scenario_bytes)
    except Problem as p:
        if p.status != 422:
            raise
        return Validation(valid=False, errors=p.errors or [])
    return Validation(valid=True, content_hash=scn.content_hash())


@router.post("/scenarios", status_code=201, responses=problem_responses(409))
def create(body: ScenarioIn, db: DB, c: EditorDep, settings: SettingsDep) -> ScenarioOut:
    spec = svc.check_content(body.content, settings.max_scenario_bytes)
    name = body.name or spec.name
    scn, ver = svc.create(db, c.team_id, name, body.content, spec.content_hash(), c.user.id)
    _commit(db, name)
    return _out(scn, ver)


def _commit(db: Session, name: str) -> None:
    """Commit; a concurrent save that took the name first (the unique index) is the 409."""
    try:
        db.commit()
    except IntegrityError:
        db.rollback()
        raise svc.name_taken(name) from None


@router.get("/scenarios")
def list_scenarios(db: DB, c: CallerDep, q: Annotated[str | None, Query(max_length=200)] = None,
                   limit: Limit = 50, offset: Offset = 0) -> ScenarioPage:
    total, rows = svc.search(db, c.team_id, q, limit, offset)
    return ScenarioPage(total=total, limit=limit, offset=offset,
                        items=[ScenarioItem(**r.model_dump()) for r in rows])


CONTENT = TypeAdapter(dict[str, Any])


def _content_json(state, db: Session, version_id: int) -> bytes:
    """A version's content as JSON, cached by version id (a version never changes)."""
    entry = state.contents.get(version_id)
    if entry is None:
        content = db.get(ScenarioVersion, version_id).content
        entry = state.contents.put(version_id, Entry(CONTENT.dump_json(content), ""))
    return entry.body


def _read(state, team_id: int, scenario_id: int, version: int | None) -> Response:
    with Session(state.engine) as db:
        (sid, name, team, created, updated, vid, number, content_hash, v_created,
         v_by) = svc.head_with_version(db, team_id, scenario_id, version)
        content = _content_json(state, db, vid)
    head = ScenarioHead(id=sid, name=name, team_id=team, created_at=created, updated_at=updated,
                        version=VersionOut(id=vid, number=number, content_hash=content_hash,
                                           created_at=v_created, created_by=v_by))
    return Response(head.model_dump_json().encode()[:-1] + b',"content":' + content + b"}",
                    media_type="application/json")


@router.get("/scenarios/{scenario_id:int}", response_model=ScenarioOut)
async def read(scenario_id: Id, request: Request, c: CallerDep,
               version: VersionNo | None = None) -> Response:
    """A scenario with one version (default: the latest). A hot route: one query without the
    content, run inline on SQLite, and the content's JSON from a cache by version id (the
    body is the head's JSON with the content spliced in, as ``ScenarioOut`` would write it)."""
    return await run_read(request, _read, request.app.state, c.team_id, scenario_id, version)


@router.put("/scenarios/{scenario_id:int}", responses=problem_responses(409))
def update(scenario_id: Id, body: ScenarioIn, db: DB, c: EditorDep,
           settings: SettingsDep) -> ScenarioOut:
    """Save a new immutable version (unless the content equals the latest one)."""
    scn = svc.get(db, c.team_id, scenario_id)
    spec = svc.check_content(body.content, settings.max_scenario_bytes)
    latest = svc.version(db, scn.id, scn.latest_version)
    if body.name and body.name != scn.name:
        svc.check_name_free(db, c.team_id, body.name, scn.id)
        scn.name = body.name
    if latest.content == body.content:
        scn.updated_at = utcnow()
        db.add(scn)
        ver = latest
    else:
        ver = svc.add_version(db, scn, body.content, spec.content_hash(), c.user.id)
    _commit(db, scn.name)
    return _out(scn, ver)


@router.delete("/scenarios/{scenario_id:int}", status_code=204)
def delete(scenario_id: Id, db: DB, c: EditorDep) -> None:
    """Hide the scenario; its versions stay, so the jobs that ran them stay readable."""
    scn = svc.get(db, c.team_id, scenario_id)
    scn.deleted_at = utcnow()
    db.add(scn)
    db.commit()


@router.get("/scenarios/{scenario_id:int}/versions")
def versions(scenario_id: Id, db: DB, c: CallerDep) -> list[VersionOut]:
    scn = svc.get(db, c.team_id, scenario_id)
    rows = db.exec(select(ScenarioVersion).where(ScenarioVersion.scenario_id == scn.id)
                   .order_by(ScenarioVersion.number)).all()
    return [VersionOut(**r.model_dump()) for r in rows]


@router.get("/scenarios/{scenario_id:int}/diff")
def diff(scenario_id: Id, a: VersionNo, b: VersionNo, db: DB, c: CallerDep) -> DiffOut:
    """Field paths changed from version ``a`` to version ``b``."""
    scn = svc.get(db, c.team_id, scenario_id)
    va, vb = svc.version(db, scn.id, a), svc.version(db, scn.id, b)
    return DiffOut(a=a, b=b, changes=json_diff(va.content, vb.content))
