"""Engine adapters by job type. Each takes the scenario JSON, options and callbacks, writes its
files into a folder and returns what the result row records."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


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


def with_flight(summary: dict[str, Any], flight: dict[str, Any]) -> dict[str, Any]:
    """``summary`` of an analysis run on a trajectory (loads, linearize) with that flight's
    summary under ``trajectory`` (injection, peaks, audit), its events, and the scenario's
    requirements as checked on it (the result's verdicts): the dashboard shows them as it
    shows a simulation's."""
    return {**summary, "events": flight.get("events", []),
            "requirements": flight.get("requirements", []),
            "trajectory": {k: v for k, v in flight.items()
                           if k not in ("events", "requirements")}}


def write_summary(summary: dict[str, Any], path: Path) -> Path:
    """``summary`` as the run's summary.json (numpy scalars and arrays as plain JSON)."""
    import json

    def plain(o: Any) -> Any:
        if not hasattr(o, "tolist"):  # numpy scalars and arrays have it
            raise TypeError(f"not JSON serializable: {type(o).__name__}")
        return o.tolist()

    path.write_text(json.dumps(summary, indent=2, default=plain))
    return path


def stored_figures(out_dir: Path, job_type: str, summary: dict[str, Any],
                   content: dict[str, Any]) -> list[tuple[Path, str]]:
    """The dashboard's first figures, built from the run's files once now rather than on the
    first visit (``app.services.dashboard.write_figures``). An optimisation only: without them
    the figures route builds them on demand, so a builder's failure fails nothing."""
    from presentation import dashboard

    try:
        return [(dashboard.write_figures(out_dir, job_type, summary, content), "figures")]
    except Exception:
        log.warning("dashboard figures not stored", exc_info=True)
        return []
