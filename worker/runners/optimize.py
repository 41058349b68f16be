"""The optimize job: optimize the ascent, re-simulate the optimal program, write its files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from engine import optimize
from engine.spec import scenario_from_dict
from worker.runners.output import RunOutput, stored_figures


def run(content: dict[str, Any], options: dict[str, Any], out_dir: Path, *, progress,
        should_cancel) -> RunOutput:
    scn = scenario_from_dict(content)
    res = optimize(scn, method=options.get("method"), progress=progress,
                   should_cancel=should_cancel)
    paths = res.save(out_dir)
    files = [(paths["scenario"], "scenario"), (paths["summary"], "summary")]
    summary = json.loads(paths["summary"].read_text())
    if res.trajectory is not None:
        files += [(paths[k], "timeseries") for k in ("parquet", "csv", "mat")]
        files += stored_figures(out_dir, "optimize", summary, content)
    if res.report.status == "cancelled":
        raise InterruptedError("cancelled")
    if not res.converged:
        raise RuntimeError(f"optimization {res.report.status}: worst constraint "
                           f"{res.report.worst_constraint} violated by "
                           f"{res.report.max_constraint_violation:.3g}")
    # the scenario's requirements, checked on the optimal program's replay
    return RunOutput(summary=summary, verdicts=summary.get("requirements", []), files=files)
