"""The optimization result: solution, free parameters, control tables, constraints, and the
optimal scenario re-simulated (solve, then re-simulate)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from engine.results import SimulationResult, json_default
from engine.spec import Scenario

from .solve import SolveReport
from .transcription.base import PhaseSolution


@dataclass
class OptimizationResult:
    """What ``optimize`` returns. ``trajectory`` is the optimal scenario re-simulated."""

    report: SolveReport
    phases: list[PhaseSolution]
    phase_index: list[int]
    controlled: list[bool]
    parameters: dict[str, float]
    constraints: list[dict[str, Any]]
    optimal: Scenario
    input_scenario: Scenario
    trajectory: SimulationResult | None = None
    transcription: str = ""
    notes: list[str] = field(default_factory=list)
    retarget: Any = None
    objective: dict[str, Any] = field(default_factory=dict)
    rejected: list[str] = field(default_factory=list)

    @property
    def converged(self) -> bool:
        return self.report.converged

    @property
    def accepted(self) -> bool:
        """Converged, and its replay physical: ``rejected`` lists why not (a phase without
        aerodynamics flown in the air, ``air``). A converged optimum of a drag-free dive is
        no result."""
        return self.converged and not self.rejected

    def scenario(self) -> Scenario:
        """The input scenario with the optimal program written into its phases."""
        return self.optimal

    def control_tables(self) -> dict[str, dict[str, list[float]]]:
        """Pitch/yaw of the free-attitude phases vs time, altitude and non-grav. velocity."""
        tr = self.trajectory
        out: dict[str, dict[str, list[float]]] = {}
        for j, sol in enumerate(self.phases):
            if not self.controlled[j]:
                continue
            entry = {"time_s": sol.u_t.tolist(), "pitch_deg": np.degrees(sol.u[:, 0]).tolist(),
                     "yaw_deg": np.degrees(sol.u[:, 1]).tolist()}
            if tr is not None:
                sel = tr.phase_index == self.phase_index[j]
                entry["sim_time_s"] = tr.time_s[sel].tolist()
                entry["altitude_m"] = tr.channel("alt_m")[sel].tolist()
                entry["velocity_ng_m_s"] = tr.channel("velocity_ng_m_s")[sel].tolist()
                entry["sim_pitch_deg"] = tr.channel("pitch_deg")[sel].tolist()
            out[sol.name] = entry
        return out

    def summary(self) -> dict[str, Any]:
        from engine import __version__

        r = self.report
        s: dict[str, Any] = {
            "scenario": self.input_scenario.name,
            "scenario_hash": self.input_scenario.content_hash(),
            "optimal_scenario_hash": self.optimal.content_hash(),
            "engine_version": __version__,
            "objective": self.objective, "objective_scaled": r.objective, "status": r.status,
            "ipopt_status": r.ipopt_status, "converged": r.converged,
            "accepted": self.accepted, "rejected": self.rejected,
            "iterations": r.iterations, "solve_time_s": r.solve_s,
            "setup_time_s": r.setup_s, "function_eval_time_s": r.function_eval_s,
            "max_constraint_violation": r.max_constraint_violation,
            "max_constraint_violation_scaled": r.max_constraint_violation_scaled,
            "worst_constraint": r.worst_constraint, "transcription": self.transcription,
            "parameters": self.parameters, "constraints": self.constraints,
            "violations": r.violations, "notes": self.notes,
        }
        if self.retarget is not None:
            rt = self.retarget
            s["retarget"] = {"knobs": rt.knobs, "corrections": rt.corrections,
                             "errors_before": rt.errors_before, "errors_after": rt.errors_after,
                             "simulations": rt.simulations}
        if self.trajectory is not None:
            ts = self.trajectory.summary
            for key in ("injection", "max_q", "max_qalpha", "max_axial_load_g", "events",
                        "target_errors", "audit", "propellant_remaining_kg", "requirements"):
                if key in ts:
                    s[key] = ts[key]
        return s

    def save(self, directory: str | Path) -> dict[str, Path]:
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = {"scenario": d / "optimal_scenario.json", "summary": d / "summary.json"}
        paths["scenario"].write_text(json.dumps(self.optimal.model_dump(mode="json"), indent=1))
        if self.trajectory is not None:
            paths.update(self.trajectory.save(d))
        paths["summary"] = d / "summary.json"
        paths["summary"].write_text(json.dumps(self.summary(), indent=2, default=json_default))
        return paths

