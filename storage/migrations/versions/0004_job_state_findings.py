"""jobs.state holds 'succeeded_with_findings' (23 characters): widen it from 20 to 32

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-23 17:00:00
"""

from __future__ import annotations

import sqlmodel
from alembic import op

revision = "0004"
down_revision = "0003"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("jobs", schema=None) as batch_op:
        batch_op.alter_column("state", existing_type=sqlmodel.sql.sqltypes.AutoString(length=20),
                              type_=sqlmodel.sql.sqltypes.AutoString(length=32),
                              existing_nullable=False)


def downgrade() -> None:
    op.execute("UPDATE jobs SET state = 'succeeded' WHERE state = 'succeeded_with_findings'")
    with op.batch_alter_table("jobs", schema=None) as batch_op:
        batch_op.alter_column("state", existing_type=sqlmodel.sql.sqltypes.AutoString(length=32),
                              type_=sqlmodel.sql.sqltypes.AutoString(length=20),
                              existing_nullable=False)
