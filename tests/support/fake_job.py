"""Runners of a job type that is not in the table: the tests add it to a table of their own
(``tests/worker/test_job_table.py``) to check that one entry and its runner make a job type."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from worker.runners.output import RunOutput

PART_TASK = "ascent.test.echo_part"


class EchoOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    times: int = Field(1, ge=1, le=5, title="Times", description="Lines written")


def run(content: dict[str, Any], options: dict[str, Any], out_dir: Path, *, progress,
        should_cancel) -> RunOutput:
    """Write the scenario's name ``times`` times to echo.txt."""
    out_dir.mkdir(parents=True, exist_ok=True)
    progress(0.5, "echoing")
    path = out_dir / "echo.txt"
    path.write_text(f"{content.get('name')}\n" * int(options["times"]))
    return RunOutput(summary={"lines": int(options["times"])}, files=[(path, "text")])


def start(engine, job_id: int, send) -> str:
    """A fan-out: one part task per line."""
    from sqlmodel import Session

    from storage.models import Job

    with Session(engine) as db:
        times = int(db.get(Job, job_id).options["times"])
    for k in range(times):
        send(PART_TASK, [job_id, k])
    return "fanned out"


def echo_figures(files: dict[str, Path], summary: dict[str, Any]) -> list[tuple[str, dict]]:
    """One figure: the lines of echo.txt, counted (the dashboard builder of the entry)."""
    lines = Path(files["echo.txt"]).read_text().count("\n")
    return [("Echoed lines", {"data": [{"type": "bar", "y": [lines]}],
                              "layout": {"title": {"text": f"{summary.get('lines')} asked"}}})]
