"""Monte Carlo fan-out: one campaign row per parent job (the done counters) and one row per
chunk of samples (counted once, whatever the number of deliveries)."""

from __future__ import annotations

import math
from datetime import datetime
from typing import Any

from sqlalchemy import JSON, Column, UniqueConstraint
from sqlmodel import Field, SQLModel


class McCampaign(SQLModel, table=True):
    """Counters of a montecarlo job; chunks increment them under the row's lock."""

    __tablename__ = "mc_campaigns"
    job_id: int = Field(foreign_key="jobs.id", primary_key=True)
    samples_total: int
    samples_done: int = 0
    chunks_total: int
    chunks_done: int = 0
    # the aggregation's own attempts and heartbeat (a lost one re-runs from the stored parts)
    aggregate_attempts: int = 0
    aggregate_heartbeat_at: datetime | None = None


class McChunk(SQLModel, table=True):
    """Samples [a, b) of a campaign; ``done`` flips once, with the chunk's partial statistics.
    A chunk task claims the row (``attempts`` + 1) before it runs, as a job claims its row."""

    __tablename__ = "mc_chunks"
    __table_args__ = (UniqueConstraint("job_id", "a"),)
    id: int | None = Field(default=None, primary_key=True)
    job_id: int = Field(foreign_key="jobs.id", index=True)
    a: int
    b: int
    done: bool = False
    stats: dict[str, Any] = Field(default_factory=dict, sa_column=Column(JSON, nullable=False))
    finished_at: datetime | None = None
    # the chunk's own attempts and heartbeat: a lost chunk costs itself an attempt, never its
    # parent job one
    attempts: int = 0
    heartbeat_at: datetime | None = None


def pooled(stats: list[dict[str, Any]]) -> dict[str, dict[str, float | int | None]]:
    """Mean and σ per output over chunks' ``{name: {n, mean, m2}}`` (Chan's pooled update)."""
    acc: dict[str, tuple[int, float, float]] = {}
    for chunk in stats:
        for name, s in chunk.items():
            n_b, mean_b, m2_b = int(s["n"]), float(s["mean"] or 0.0), float(s["m2"] or 0.0)
            if n_b == 0:
                continue
            n_a, mean_a, m2_a = acc.get(name, (0, 0.0, 0.0))
            n = n_a + n_b
            delta = mean_b - mean_a
            acc[name] = (n, mean_a + delta * n_b / n, m2_a + m2_b + delta * delta * n_a * n_b / n)
    return {name: {"n": n, "mean": mean, "std": math.sqrt(m2 / (n - 1)) if n > 1 else None}
            for name, (n, mean, m2) in acc.items()}
