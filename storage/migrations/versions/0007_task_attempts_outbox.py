"""campaign tasks' own attempts and heartbeats; the jobs' publication time (outbox)

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-24 10:00:00
"""

from __future__ import annotations

import sqlalchemy as sa
import sqlmodel
from alembic import op

revision = "0007"
down_revision = "0006"
branch_labels = None
depends_on = None

_TIME = sqlmodel.sql.sqltypes.UTCDateTime


def upgrade() -> None:
    with op.batch_alter_table("jobs", schema=None) as batch_op:
        batch_op.add_column(sa.Column("published_at", _TIME(), nullable=True))
    op.execute("UPDATE jobs SET published_at = created_at")  # sent before this column existed
    with op.batch_alter_table("mc_chunks", schema=None) as batch_op:
        batch_op.add_column(sa.Column("attempts", sa.Integer(), nullable=False,
                                      server_default="0"))
        batch_op.add_column(sa.Column("heartbeat_at", _TIME(), nullable=True))
    with op.batch_alter_table("mc_campaigns", schema=None) as batch_op:
        batch_op.add_column(sa.Column("aggregate_attempts", sa.Integer(), nullable=False,
                                      server_default="0"))
        batch_op.add_column(sa.Column("aggregate_heartbeat_at", _TIME(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("mc_campaigns", schema=None) as batch_op:
        batch_op.drop_column("aggregate_heartbeat_at")
        batch_op.drop_column("aggregate_attempts")
    with op.batch_alter_table("mc_chunks", schema=None) as batch_op:
        batch_op.drop_column("heartbeat_at")
        batch_op.drop_column("attempts")
    with op.batch_alter_table("jobs", schema=None) as batch_op:
        batch_op.drop_column("published_at")
