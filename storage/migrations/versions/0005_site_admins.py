"""users.site_admin: who may create teams and accounts; the embedded admin is one

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-23 17:00:00
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0005"
down_revision = "0004"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("users", schema=None) as batch_op:
        batch_op.add_column(sa.Column("site_admin", sa.Boolean(), nullable=False,
                                      server_default=sa.false()))
    # the embedded mode's bootstrap admin (the first user, named 'admin') stays able to add
    # accounts; anyone else is made a site admin with `ascent admin create-user --site-admin`
    users = sa.table("users", sa.column("id", sa.Integer), sa.column("username", sa.String),
                     sa.column("site_admin", sa.Boolean))
    first = sa.select(sa.func.min(users.c.id)).scalar_subquery()
    op.execute(users.update().where(users.c.username == "admin", users.c.id == first)
               .values(site_admin=True))


def downgrade() -> None:
    with op.batch_alter_table("users", schema=None) as batch_op:
        batch_op.drop_column("site_admin")
