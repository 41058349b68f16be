"""Engine adapters by job type. Each takes the scenario JSON, options and callbacks, writes its
files into a folder and returns what the result row records."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass
class RunOutput:
    summary: dict[str, Any]
    verdicts: list[Any] = field(default_factory=list)
    files: list[tuple[Path, str]] = field(default_factory=list)  # (path, kind)


Runner = Callable[..., RunOutput]


def runner_for(job_type: str) -> Runner:
    """The adapter of ``job_type`` (imports the engine only when called)."""
    if job_type == "simulate":
        from worker.runners.simulate import run

        return run
    if job_type == "optimize":
        from worker.runners.optimize import run

        return run
    if job_type == "linearize":
        from worker.runners.linearize import run

        return run
    if job_type == "loads":
        from worker.runners.loads import run

        return run
    raise LookupError(f"no runner for job type {job_type!r}")
