"""The loads job: 3-DoF simulation, then station loads, gust cases, combination and load
indicators. Writes loads.parquet (time x case x station), envelopes.parquet, stations.csv,
summary.json, and the trajectory (trajectory.parquet, trajectory.mat) it ran on."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from contract.options import with_cases
from engine import compute_loads, simulate, write_mat, write_parquet
from engine.spec import scenario_from_dict
from worker.runners.output import RunOutput, stored_figures, with_flight, write_summary


def run(content: dict[str, Any], options: dict[str, Any], out_dir: Path, *, progress,
        should_cancel) -> RunOutput:
    scn = with_cases(scenario_from_dict(content), options.get("cases"))
    traj = simulate(scn, progress=lambda f, m: progress(0.8 * f, m),
                    should_cancel=should_cancel)
    res = compute_loads(scn, traj, progress=lambda f, m: progress(0.8 + 0.2 * f, m),
                        should_cancel=should_cancel)
    out_dir.mkdir(parents=True, exist_ok=True)
    series = write_parquet(traj.series(), traj.units, out_dir / "trajectory.parquet")
    mat = write_mat(traj.series(), traj.units, out_dir / "trajectory.mat")
    paths = res.save(out_dir)
    summary = with_flight(res.summary, traj.summary)
    write_summary(summary, paths["summary"])  # the file holds what the result row holds
    files = [(paths["parquet"], "loads"), (paths["envelopes"], "loads"),
             (paths["stations"], "loads"), (paths["summary"], "summary"),
             (series, "timeseries"), (mat, "timeseries")]
    files += stored_figures(out_dir, "loads", summary, content)
    # the scenario's requirements, checked on the trajectory; the load-indicator verdicts stay
    # in the summary's ``verdicts``
    return RunOutput(summary=summary, verdicts=summary["requirements"], files=files)
