"""The simulate job: 3-DoF or 6-DoF simulation, written as Parquet, CSV, MATLAB .mat and
summary.json, with the dashboard's first figures (``figures-1000-v1.json.gz``)."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

from engine.simulation.run import simulate
from engine.spec import scenario_from_dict
from worker.runners import RunOutput

log = logging.getLogger(__name__)


def run(content: dict[str, Any], options: dict[str, Any], out_dir: Path, *, progress,
        should_cancel) -> RunOutput:
    scn = scenario_from_dict(content)
    if options.get("sample") is not None:
        from engine.montecarlo import rerun_sample

        res = rerun_sample(scn, int(options["sample"]), int(options["seed"]),
                           samples=int(options["samples"]), dof=int(options.get("dof", 3)))
    elif options.get("dof", 3) == 6:
        from engine.simulation.sixdof.run import simulate6

        res = simulate6(scn, progress=progress, should_cancel=should_cancel)
    else:
        res = simulate(scn, progress=progress, should_cancel=should_cancel)
    paths = res.save(out_dir)
    summary = json.loads(paths["summary"].read_text())
    files = [(paths[k], "timeseries") for k in ("parquet", "csv", "mat")]
    files.append((paths["summary"], "summary"))
    if "states6" in paths:  # the full 6-DoF states, for a linearization along this run
        files.append((paths["states6"], "timeseries"))
    files += _figures(out_dir, paths["parquet"], summary, content)
    return RunOutput(summary=summary, verdicts=summary.get("requirements", []), files=files)


def _figures(out_dir: Path, series: Path, summary: dict[str, Any],
             content: dict[str, Any]) -> list[tuple[Path, str]]:
    """The dashboard's first figures, built once now rather than on the first visit. An
    optimisation only: without them the figures route builds them on demand."""
    from app.services.dashboard import write_figures

    try:
        return [(write_figures(out_dir, series, summary, content), "figures")]
    except Exception:  # a figure builder's failure must not fail the simulation
        log.warning("dashboard figures not stored", exc_info=True)
        return []
