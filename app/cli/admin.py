"""``ascent admin create-user NAME --team T --role R``: an account made on the database itself.

This is the way into a deployment whose database has no user yet (``ascent api`` creates none;
only ``ascent serve``'s first start does), and the way to make more site admins. It migrates
the database of ``DATABASE_URL`` first, creates the team when it does not exist, and goes
through the same team rules as the API (a new team's first member must be its admin).
"""

from __future__ import annotations

import argparse
import getpass
import sys

MIN_PASSWORD = 8


def _password() -> str | None:
    """The new password, typed twice (no echo); None when the two differ or it is short."""
    first = getpass.getpass("password: ")
    if len(first) < MIN_PASSWORD:
        print(f"the password needs at least {MIN_PASSWORD} characters", file=sys.stderr)
        return None
    if getpass.getpass("password again: ") != first:
        print("the passwords differ", file=sys.stderr)
        return None
    return first


def cmd_create_user(args: argparse.Namespace) -> int:
    from sqlmodel import Session, select

    from app.problems import Problem
    from app.services import accounts, teams
    from app.services.bootstrap import signin_token
    from contract.settings import get_settings
    from storage.db import make_engine
    from storage.migrate import upgrade
    from storage.models import Role, Team, User

    for what, value in (("name", args.name), ("team", args.team)):
        if not 1 <= len(value) <= 100:
            print(f"the {what} needs 1 to 100 characters", file=sys.stderr)
            return 2
    settings = get_settings()
    password = None if args.link else _password()
    if password is None and not args.link:
        return 2
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    try:
        with Session(engine, expire_on_commit=False) as db:
            if db.exec(select(User).where(User.username == args.name)).first() is not None:
                print(f"a user named {args.name!r} exists", file=sys.stderr)
                return 2
            user = accounts.create_user(db, args.name, password, site_admin=args.site_admin)
            team = db.exec(select(Team).where(Team.name == args.team)).first()
            team = team or accounts.create_team(db, args.team)
            teams.change_membership(db, team.id, user.id, Role(args.role))
            db.commit()
        print(f"created user {args.name!r}, {args.role} of team {args.team!r}"
              + (", site admin" if args.site_admin else ""), flush=True)
        if args.link:
            token = signin_token(engine, settings.secret, user.id)
            print(f"sign in (once, within a day) at:\n    "
                  f"{args.url.rstrip('/')}/api/v1/auth/token-login?token={token}", flush=True)
        return 0
    except Problem as err:
        print(f"cannot create user {args.name!r}: {err.detail}", file=sys.stderr)
        return 2
    finally:
        engine.dispose()


def add_admin_command(sub) -> None:
    p = sub.add_parser("admin", help="account administration on the database itself")
    admin_sub = p.add_subparsers(dest="admin_command", required=True)
    p = admin_sub.add_parser("create-user", help="create a user in a team (created if new)",
                             description="ascent admin create-user NAME --team T --role admin "
                             "[--site-admin] [--link [--url URL]]")
    p.add_argument("name", help="the new user's name")
    p.add_argument("--team", required=True, help="team name (created when it does not exist)")
    p.add_argument("--role", default="viewer", choices=("viewer", "editor", "admin"))
    p.add_argument("--site-admin", action="store_true",
                   help="may create teams and accounts")
    p.add_argument("--link", action="store_true",
                   help="print a one-time sign-in link instead of asking for a password")
    p.add_argument("--url", default="http://127.0.0.1:8000",
                   help="the API's address, for the link (default http://127.0.0.1:8000)")
    p.set_defaults(func=cmd_create_user)
