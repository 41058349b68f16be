"""Teams and their members, with the rules every route goes through.

A team always has an admin: every change of a membership (add, re-add, role change, removal)
is made by ``change_membership``, which locks the team's row, applies the change and refuses it
(409) when the team would be left without an admin. Without that one gate, a route that forgot
the check (re-adding oneself as a viewer) could leave a team nobody can manage through the API.

Creating teams and creating accounts is for site admins, unless the settings open them
(``OPEN_TEAM_CREATION``, ``OPEN_ACCOUNT_CREATION``): otherwise any user could make a team,
become its admin and create accounts at will.
"""

from __future__ import annotations

from sqlmodel import Session, func, select

from app.problems import Problem
from app.services import accounts
from app.services.accounts import Principal
from contract.settings import Settings
from storage.models import Membership, Role, Team, User

KEEP_AN_ADMIN = "a team keeps at least one admin"


def create_team(db: Session, settings: Settings, user: Principal, name: str) -> Team:
    """A new team with ``user`` as its admin (a site admin, or anyone when teams are open)."""
    if not (user.site_admin or settings.open_team_creation):
        raise Problem(403, "creating teams is limited to site admins")
    if db.exec(select(Team).where(Team.name == name)).first() is not None:
        raise Problem(409, f"a team named {name!r} exists")
    team = accounts.create_team(db, name)
    change_membership(db, team.id, user.id, Role.admin)
    return team


def add_member(db: Session, settings: Settings, caller: Principal, team_id: int,
               username: str, role: Role, password: str | None) -> tuple[Membership, User]:
    """Add (or re-add, with a new role) user ``username``; with ``password``, create them
    first when they do not exist (a site admin, or any team admin when accounts are open)."""
    user = db.exec(select(User).where(User.username == username)).first()
    if user is None:
        if password is None:
            raise Problem(404, f"no user {username!r}; give a password to create them")
        if not (caller.site_admin or settings.open_account_creation):
            raise Problem(403, "creating accounts is limited to site admins")
        user = accounts.create_user(db, username, password)
    return change_membership(db, team_id, user.id, role), user


def change_membership(db: Session, team_id: int, user_id: int,
                      role: Role | None) -> Membership | None:
    """Give ``user_id`` the ``role`` in the team (None removes them), unless the team would be
    left without an admin (409). The team's row is locked first (``SELECT ... FOR UPDATE`` on
    PostgreSQL), so two admins demoting each other at once cannot both succeed."""
    team = db.exec(select(Team).where(Team.id == team_id).with_for_update()).first()
    if team is None:
        raise Problem(404, "no such team")
    m = db.exec(select(Membership).where(Membership.team_id == team_id,
                                         Membership.user_id == user_id)).first()
    if role is None:
        if m is None:
            raise Problem(404, "no such member")
        db.delete(m)
    else:
        m = m or Membership(user_id=user_id, team_id=team_id)
        m.role = Role(role).value
        db.add(m)
    db.flush()
    admins = db.exec(select(func.count()).select_from(Membership).where(
        Membership.team_id == team_id, Membership.role == Role.admin.value)).one()
    if admins == 0:
        raise Problem(409, KEEP_AN_ADMIN)
    return m if role is not None else None
