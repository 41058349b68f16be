"""scenarios: names unique among a team's live scenarios (partial unique index)

Existing duplicates are renamed first: the oldest scenario of a name keeps it, the others
become "name (2)", "name (3)", ... (skipping names already taken in the team).

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-23 17:30:00
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0006"
down_revision = "0005"
branch_labels = None
depends_on = None

INDEX = "uq_scenarios_team_name_live"
LIVE = sa.text("deleted_at IS NULL")
MAX_NAME = 200


def _free_name(name: str, taken: set[str]) -> str:
    """The first of "name (2)", "name (3)", ... not in ``taken`` (cut to the column's length)."""
    n = 2
    while True:
        suffix = f" ({n})"
        candidate = name[:MAX_NAME - len(suffix)] + suffix
        if candidate not in taken:
            return candidate
        n += 1


def _rename_duplicates(conn: sa.Connection) -> None:
    scenarios = sa.table("scenarios", sa.column("id", sa.Integer), sa.column("team_id", sa.Integer),
                         sa.column("name", sa.String), sa.column("deleted_at", sa.DateTime))
    rows = conn.execute(sa.select(scenarios.c.id, scenarios.c.team_id, scenarios.c.name)
                        .where(scenarios.c.deleted_at.is_(None)).order_by(scenarios.c.id)).all()
    taken: dict[int, set[str]] = {}
    for _, team, name in rows:
        taken.setdefault(team, set()).add(name)
    seen: dict[int, set[str]] = {}
    for sid, team, name in rows:
        if name in seen.setdefault(team, set()):
            name = _free_name(name, taken[team])
            taken[team].add(name)
            conn.execute(scenarios.update().where(scenarios.c.id == sid).values(name=name))
        seen[team].add(name)


def upgrade() -> None:
    _rename_duplicates(op.get_bind())
    op.create_index(INDEX, "scenarios", ["team_id", "name"], unique=True,
                    sqlite_where=LIVE, postgresql_where=LIVE)


def downgrade() -> None:
    op.drop_index(INDEX, table_name="scenarios")
