"""Teams and their members."""

from __future__ import annotations

from fastapi import APIRouter
from sqlmodel import select

from app.api.deps import DB, AdminDep, CallerDep, Id, UserDep
from app.api.schemas.teams import MemberAdd, MemberOut, MemberUpdate, TeamCreate, TeamOut
from app.models import Membership, Role, Team, User
from app.problems import Problem
from app.services import accounts

router = APIRouter(prefix="/teams", tags=["teams"])


@router.get("")
def list_teams(db: DB, user: UserDep) -> list[TeamOut]:
    return [TeamOut(id=t.id, name=t.name, role=m.role) for m, t in accounts.memberships(db, user.id)]


@router.post("", status_code=201)
def create_team(body: TeamCreate, db: DB, user: UserDep) -> TeamOut:
    if db.exec(select(Team).where(Team.name == body.name)).first() is not None:
        raise Problem(409, f"a team named {body.name!r} exists")
    team = accounts.create_team(db, body.name)
    accounts.set_membership(db, user.id, team.id, Role.admin)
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


@router.get("/{team_id}/members")
def list_members(team_id: Id, db: DB, c: CallerDep) -> list[MemberOut]:
    _own_team(c, team_id)
    return _members(db, team_id)


@router.post("/{team_id}/members", status_code=201)
def add_member(team_id: Id, body: MemberAdd, db: DB, c: AdminDep) -> MemberOut:
    _own_team(c, team_id)
    user = db.exec(select(User).where(User.username == body.username)).first()
    if user is None:
        if body.password is None:
            raise Problem(404, f"no user {body.username!r}; give a password to create them")
        user = accounts.create_user(db, body.username, body.password)
    m = accounts.set_membership(db, user.id, team_id, body.role)
    db.commit()
    return MemberOut(user_id=user.id, username=user.username, role=m.role, since=m.created_at)


def _membership(db, team_id: int, user_id: int) -> Membership:
    m = db.exec(select(Membership).where(Membership.team_id == team_id,
                                         Membership.user_id == user_id)).first()
    if m is None:
        raise Problem(404, "no such member")
    return m


def _keep_an_admin(db, team_id: int, user_id: int) -> None:
    admins = db.exec(select(Membership.user_id).where(Membership.team_id == team_id,
                                                      Membership.role == Role.admin.value)).all()
    if list(admins) == [user_id]:
        raise Problem(409, "a team keeps at least one admin")


@router.patch("/{team_id}/members/{user_id}")
def change_role(team_id: Id, user_id: Id, body: MemberUpdate, db: DB, c: AdminDep) -> MemberOut:
    _own_team(c, team_id)
    m = _membership(db, team_id, user_id)
    if m.role == Role.admin.value and body.role != Role.admin:
        _keep_an_admin(db, team_id, user_id)
    m.role = body.role.value
    db.add(m)
    db.commit()
    return MemberOut(user_id=user_id, username=db.get(User, user_id).username, role=m.role,
                     since=m.created_at)


@router.delete("/{team_id}/members/{user_id}", status_code=204)
def remove_member(team_id: Id, user_id: Id, db: DB, c: AdminDep) -> None:
    _own_team(c, team_id)
    m = _membership(db, team_id, user_id)
    if m.role == Role.admin.value:
        _keep_an_admin(db, team_id, user_id)
    db.delete(m)
    db.commit()
