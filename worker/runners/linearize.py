"""The linearize job: 6-DoF trajectory, analytic and Jacobian models at the points of interest,
margins with the autopilot, frozen-point and LTV verification. Writes linear_models.npz/.mat,
jacobian_models.npz/.mat, summary.json (``engine.linearization.run``) and the 6-DoF
trajectory it ran on (trajectory.parquet, trajectory.mat)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from engine import linearize, write_mat, write_parquet
from engine.spec import scenario_from_dict
from presentation.figures.linearization import REQUIREMENTS, short_of
from worker.runners.output import RunOutput, stored_figures, with_flight


def run(content: dict[str, Any], options: dict[str, Any], out_dir: Path, *, progress,
        should_cancel) -> RunOutput:
    scn = scenario_from_dict(content)
    res = linearize(scn, times=options.get("times_s"), step_s=options.get("step_s", 5.0),
                    events=bool(options.get("events", True)),
                    verify=bool(options.get("verify", True)), progress=progress,
                    should_cancel=should_cancel)
    paths = res.save(out_dir)
    summary = res.summary()
    kinds = {"summary": "summary"}
    files = [(p, kinds.get(key, "matrices")) for key, p in paths.items()]
    traj = res.trajectory.result if res.trajectory is not None else None
    if traj is not None:  # the 6-DoF trajectory it ran on, for the time dashboards
        files += [(write_parquet(traj.series(), traj.units, out_dir / "trajectory.parquet"),
                   "timeseries"),
                  (write_mat(traj.series(), traj.units, out_dir / "trajectory.mat"),
                   "timeseries")]
    compact = {"points": len(summary["points"]), "effects": summary["effects"],
               "min_phase_margin_deg": _min(p["phase_margin_deg"] for p in summary["points"]),
               "all_stable": all(p["stable"] for p in summary["points"]),
               # stable is not "meets the margin requirement": the points below its lines
               "margin_requirement": dict(REQUIREMENTS),
               "below_margin_s": [p["time_s"] for p in summary["points"] if short_of(p)],
               "t_first_s": summary["points"][0]["time_s"] if summary["points"] else None,
               "t_last_s": summary["points"][-1]["time_s"] if summary["points"] else None,
               "ltv": summary["ltv"], "notes": summary["notes"], "dof": 6}
    compact = with_flight(compact, traj.summary if traj is not None else {})
    if traj is not None:
        files += stored_figures(out_dir, "linearize", compact, content)
    # the scenario's requirements, checked on the 6-DoF flight the models come from
    return RunOutput(summary=compact, verdicts=compact["requirements"], files=files)


def _min(values) -> float | None:
    vals = [v for v in values if v is not None]
    return min(vals) if vals else None
