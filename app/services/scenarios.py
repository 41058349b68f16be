"""Scenarios: validation with field paths, immutable versions, team-scoped lookups."""

from __future__ import annotations

import json
from functools import cache
from typing import Any

from sqlalchemy import Select, and_, bindparam, func
from sqlmodel import Session, select

from app.problems import Problem
from storage.models import Scenario, ScenarioVersion
from storage.models.base import utcnow


def check_content(content: Any, max_bytes: int):
    """Validate scenario JSON; the engine.spec Scenario, or a 413/422 Problem with field paths."""
    from engine.spec import ScenarioError, scenario_from_dict

    size = len(json.dumps(content, separators=(",", ":")))
    if size > max_bytes:
        raise Problem(413, f"the scenario is {size} bytes; the limit is {max_bytes}")
    try:
        return scenario_from_dict(content)
    except ScenarioError as err:
        raise Problem(422, "the scenario is not valid", title="Invalid scenario",
                      errors=[{"path": p.path, "message": p.message} for p in err.problems]
                      ) from None
    except (ValueError, TypeError, RecursionError) as err:
        raise Problem(422, f"the scenario is not valid: {err}", title="Invalid scenario",
                      errors=[{"path": "", "message": str(err)}]) from None


def add_version(db: Session, scn: Scenario, content: dict[str, Any], content_hash: str,
                user_id: int | None) -> ScenarioVersion:
    scn.latest_version += 1
    scn.updated_at = utcnow()
    ver = ScenarioVersion(scenario_id=scn.id, number=scn.latest_version, content=content,
                          content_hash=content_hash, created_by=user_id)
    db.add(scn)
    db.add(ver)
    db.flush()
    return ver


def check_name_free(db: Session, team_id: int, name: str, scenario_id: int | None = None) -> None:
    """A 409 unless no other live scenario of the team has ``name``: a name identifies one
    scenario of a team in lists, runs and compare labels (the partial unique index
    ``uq_scenarios_team_name_live`` backs this check against concurrent saves)."""
    where = [Scenario.team_id == team_id, Scenario.name == name, Scenario.deleted_at.is_(None)]
    if scenario_id is not None:
        where.append(Scenario.id != scenario_id)
    other = db.exec(select(Scenario.id).where(*where)).first()
    if other is not None:
        raise name_taken(name, other)


def name_taken(name: str, other: int | None = None) -> Problem:
    """The 409 of a name another live scenario of the team has, at the field ``name``."""
    which = f" (scenario {other})" if other is not None else ""
    message = f"another scenario of this team is named “{name}”{which}; pick another name"
    return Problem(409, message, title="Name taken",
                   errors=[{"path": "name", "message": message}])


def create(db: Session, team_id: int, name: str, content: dict[str, Any], content_hash: str,
           user_id: int | None) -> tuple[Scenario, ScenarioVersion]:
    check_name_free(db, team_id, name)
    scn = Scenario(team_id=team_id, name=name, created_by=user_id)
    db.add(scn)
    db.flush()
    return scn, add_version(db, scn, content, content_hash, user_id)


def get(db: Session, team_id: int, scenario_id: int) -> Scenario:
    scn = db.get(Scenario, scenario_id)
    if scn is None or scn.team_id != team_id or scn.deleted_at is not None:
        raise Problem(404, f"no scenario {scenario_id} in this team")
    return scn


def version(db: Session, scenario_id: int, number: int) -> ScenarioVersion:
    ver = db.exec(select(ScenarioVersion).where(ScenarioVersion.scenario_id == scenario_id,
                                                ScenarioVersion.number == number)).first()
    if ver is None:
        raise Problem(404, f"scenario {scenario_id} has no version {number}")
    return ver


@cache
def _with_version_stmt(latest: bool) -> Select:
    """Built once per process (reused statements skip SQLAlchemy's per-call construction)."""
    return _joined((Scenario, ScenarioVersion), latest)


def _joined(columns, latest: bool) -> Select:
    """``columns`` of a live scenario of the team joined with one version (default: latest)."""
    number = Scenario.latest_version if latest else bindparam("number")
    return (select(*columns)
            .join(ScenarioVersion, and_(ScenarioVersion.scenario_id == Scenario.id,
                                        ScenarioVersion.number == number))
            .where(Scenario.id == bindparam("scenario_id"), Scenario.team_id == bindparam("team_id"),
                   Scenario.deleted_at.is_(None)))


def get_with_version(db: Session, team_id: int, scenario_id: int,
                     number: int | None = None) -> tuple[Scenario, ScenarioVersion]:
    """The scenario and one version of it (default: the latest), in one query."""
    row = db.execute(_with_version_stmt(number is None),
                     {"scenario_id": scenario_id, "team_id": team_id, "number": number}).first()
    if row is None:
        get(db, team_id, scenario_id)  # 404 for the scenario itself
        raise Problem(404, f"scenario {scenario_id} has no version {number}")
    return row[0], row[1]


@cache
def _head_stmt(latest: bool) -> Select:
    return _joined((Scenario.id, Scenario.name, Scenario.team_id, Scenario.created_at,
                    Scenario.updated_at, ScenarioVersion.id, ScenarioVersion.number,
                    ScenarioVersion.content_hash, ScenarioVersion.created_at,
                    ScenarioVersion.created_by), latest)


def head_with_version(db: Session, team_id: int, scenario_id: int, number: int | None = None):
    """``get_with_version`` without the content: the scenario's and the version's columns,
    ``(id, name, team_id, created_at, updated_at, version id, number, content_hash,
    created_at, created_by)``."""
    row = db.execute(_head_stmt(number is None),
                     {"scenario_id": scenario_id, "team_id": team_id, "number": number}).first()
    if row is None:
        get(db, team_id, scenario_id)  # 404 for the scenario itself
        raise Problem(404, f"scenario {scenario_id} has no version {number}")
    return row


@cache
def _version_ref_stmt() -> Select:
    return (select(ScenarioVersion.id, ScenarioVersion.content_hash, ScenarioVersion.scenario_id,
                   ScenarioVersion.number)
            .join(Scenario, Scenario.id == ScenarioVersion.scenario_id)
            .where(ScenarioVersion.id == bindparam("version_id"),
                   Scenario.team_id == bindparam("team_id"), Scenario.deleted_at.is_(None)))


def version_ref(db: Session, team_id: int, version_id: int) -> tuple[int, str, int, int]:
    """``(id, content_hash, scenario_id, number)`` of a version of a live scenario of the team
    (content not read)."""
    row = db.connection().execute(_version_ref_stmt(),
                                  {"version_id": version_id, "team_id": team_id}).first()
    if row is None:
        raise Problem(404, f"no scenario version {version_id} in this team")
    return row[0], row[1], row[2], row[3]


def search(db: Session, team_id: int, q: str | None, limit: int, offset: int):
    where = [Scenario.team_id == team_id, Scenario.deleted_at.is_(None)]
    if q:
        where.append(func.lower(Scenario.name).contains(q.lower(), autoescape=True))
    total = db.exec(select(func.count()).select_from(Scenario).where(*where)).one()
    rows = db.exec(select(Scenario).where(*where).order_by(Scenario.id)
                   .limit(limit).offset(offset)).all()
    return total, list(rows)
