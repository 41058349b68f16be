"""What a runner returns, and the helpers the runners share (a flight's summary under an
analysis, the summary file, the dashboard's stored figures)."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


@dataclass
class RunOutput:
    summary: dict[str, Any]
    verdicts: list[Any] = field(default_factory=list)
    files: list[tuple[Path, str]] = field(default_factory=list)  # (path, kind)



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
    first visit (``presentation.dashboard.write_figures``). An optimisation only: without them
    the figures route builds them on demand, so a builder's failure fails nothing."""
    from presentation import dashboard

    try:
        return [(dashboard.write_figures(out_dir, job_type, summary, content), "figures")]
    except Exception:
        log.warning("dashboard figures not stored", exc_info=True)
        return []
