"""Teams and their members; every membership change goes through ``services.teams``."""

from __future__ import annotations

from fastapi import APIRouter
from sqlmodel import select

from app.api.deps import DB, AdminDep, CallerDep, Id, SettingsDep, UserDep
from app.api.openapi import problem_responses
from app.api.schemas.teams import MemberAdd, MemberOut, MemberUpdate, TeamCreate, TeamOut
from app.problems import Problem
from app.services import accounts, teams
from storage.models import Membership, Role, User

router = APIRouter(prefix="/teams", tags=["teams"])


@router.get("")
def list_teams(db: DB, user: UserDep) -> list[TeamOut]:
    return [TeamOut(id=t.id, name=t.name, role=m.role) for m, t in accounts.memberships(db, user.id)]


@router.post("", status_code=201, responses=problem_responses(409))
def create_team(body: TeamCreate, db: DB, user: UserDep, settings: SettingsDep) -> TeamOut:
    """A site admin's (or, with ``OPEN_TEAM_CREATION``, anyone's) new team; they are its admin."""
    team = teams.create_team(db, settings, user, body.name)
    db.commit()
    return TeamOut(id=team.id, name=team.name, role=Role.admin.value)


def _own_team(c, team_id: int) -> None:
    if c.team_id != team_id:
        raise Problem(404, "no such team among yours (select it with X-Team)")


def _members(db, team_id: int) -> list[MemberOut]:
    rows = db.exec(select(Membership, User).join(User, User.id == Membership.user_id)
                   .where(Membership.team_id == team_id).order_by(User.id)).all()
    return [MemberOut(user_id=u.id, username=u.username, role=m.role, since=m.created_at)
            for m, u in rows]


@router.get("/{team_id:int}/members")
def list_members(team_id: Id, db: DB, c: CallerDep) -> list[MemberOut]:
    _own_team(c, team_id)
    return _members(db, team_id)


@router.post("/{team_id:int}/members", status_code=201, responses=problem_responses(409))
def add_member(team_id: Id, body: MemberAdd, db: DB, c: AdminDep,
               settings: SettingsDep) -> MemberOut:
    """Add a user by name (a site admin may create them with a password); re-adding a member
    sets their role. 409 when the team would be left without an admin."""
    _own_team(c, team_id)
    m, user = teams.add_member(db, settings, c.user, team_id, body.username, body.role,
                               body.password)
    db.commit()
    return MemberOut(user_id=user.id, username=user.username, role=m.role, since=m.created_at)


@router.patch("/{team_id:int}/members/{user_id:int}", responses=problem_responses(409))
def change_role(team_id: Id, user_id: Id, body: MemberUpdate, db: DB, c: AdminDep) -> MemberOut:
    _own_team(c, team_id)
    if db.exec(select(Membership.id).where(Membership.team_id == team_id,
                                           Membership.user_id == user_id)).first() is None:
        raise Problem(404, "no such member")
    m = teams.change_membership(db, team_id, user_id, body.role)
    db.commit()
    return MemberOut(user_id=user_id, username=db.get(User, user_id).username, role=m.role,
                     since=m.created_at)


@router.delete("/{team_id:int}/members/{user_id:int}", status_code=204,
               responses=problem_responses(409))
def remove_member(team_id: Id, user_id: Id, db: DB, c: AdminDep) -> None:
    _own_team(c, team_id)
    teams.change_membership(db, team_id, user_id, None)
    db.commit()
