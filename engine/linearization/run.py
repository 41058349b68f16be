"""``linearize(scenario)``: 6-DoF trajectory -> points of interest -> analytic and Jacobian
models -> margins with the autopilot -> frozen-point and LTV verification.

Files (``LinearizationResult.save(dir)``):

- ``linear_models.npz`` / ``.mat`` / ``.json``: the analytic LTV grid, each point with its own
  states, inputs and outputs (they differ between stages: tanks, modes, effects that drop
  out; ``engine.linearization.linear_model.save_grid`` gives the keys);
- ``jacobian_models.npz`` / ``.mat`` / ``.json``: the Jacobian models on the same points;
- ``summary.json``: per point ``time_s``, ``phase``, ``effects``, ``states``, ``notes`` (why
  an effect dropped out there), ``poles`` (analytic, and of the Jacobian model),
  ``gain_margin_db`` (low, high), ``phase_margin_deg``, ``delay_margin_s``, bending margins,
  the largest analytic-Jacobian difference; the frozen-point error tables and LTV metrics.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from engine.spec import Scenario

from .analysis import MarginsResult, analyze_points
from .builder import build_linear_model
from .effects import Effects
from .from_trajectory import (
    PointBuilder,
    autopilot_point,
    effects_at,
    effects_for,
    is_coast,
    poi_requests,
)
from .jacobian import JacobianLinearizer, coordinate_map
from .linear_model import LinearModel, grid_json, save_grid
from .trajectory import Trajectory6, fly, states_at
from .verify import (
    FrozenPointResult,
    LtvResult,
    frozen_points,
    ltv_closed_loop,
    ltv_window,
    saturated_at,
    tvc_limits,
)

log = logging.getLogger(__name__)
Progress = Callable[[float, str], None]


@dataclass(frozen=True, eq=False)
class LinearizationResult:
    """Models, margins and verification at the points of interest of one trajectory."""

    scenario_name: str
    times_s: np.ndarray
    analytic: tuple[LinearModel, ...]
    jacobian: tuple[LinearModel, ...]
    margins: MarginsResult
    frozen: tuple[FrozenPointResult, ...] = ()
    ltv: LtvResult | None = None
    notes: tuple[str, ...] = ()
    trajectory: Trajectory6 | None = field(default=None, repr=False)

    def model_difference(self, k: int) -> float:
        """max |A_analytic - A_jacobian| / max |A_analytic| at point k (rigid states)."""
        a = self.analytic[k].block("A", "rigid", "rigid")
        b = self.jacobian[k].block("A", "rigid", "rigid")
        return float(np.abs(a - b).max() / max(np.abs(a).max(), 1e-300))

    def to_pandas(self) -> dict:
        """{'margins', 'bending', 'poles', 'frozen', 'ltv'} DataFrames."""
        import pandas as pd

        frozen = pd.DataFrame([{"time_s": f.time_s, "model": m, **row}
                               for f, m in zip(self.frozen, self._frozen_labels(), strict=True)
                               for row in f.table()])
        ltv = pd.DataFrame([{"state": s, **v} for s, v in (self.ltv.metrics.items()
                                                            if self.ltv else [])])
        return {"margins": self.margins.to_pandas(), "bending": self.margins.bending_to_pandas(),
                "poles": self.margins.poles_to_pandas(), "frozen": frozen, "ltv": ltv}

    def _frozen_labels(self) -> list[str]:
        return [f.label for f in self.frozen]

    def summary(self) -> dict:
        points = []
        for k, (m, pa) in enumerate(zip(self.analytic, self.margins.points, strict=True)):
            axes = {}
            for axis, lm in pa.margins.items():
                axes[axis] = {
                    "gain_margin_db": [lm.gain_margin_low_db, lm.gain_margin_high_db],
                    "phase_margin_deg": lm.phase_margin_deg, "delay_margin_s": lm.delay_margin_s,
                    "gain_crossover_rad_s": lm.gain_crossover_rad_s,
                    "bending": [{"mode": b.mode, "gain_margin_db": b.gain_margin_db,
                                 "phase_margin_deg": b.phase_margin_deg} for b in lm.bending],
                    "response": _response(lm.response)}
            pitch = axes.get("pitch", next(iter(axes.values()), {}))
            points.append({
                "time_s": float(m.time_s), "stable": pa.stable,
                "poles": _complex(m.poles()), "jacobian_poles": _complex(self.jacobian[k].poles()),
                "closed_loop_poles_z": _complex(pa.poles_z),
                "gain_margin_db": pitch.get("gain_margin_db"),
                "phase_margin_deg": pitch.get("phase_margin_deg"), "axes": axes,
                "rigid_model_difference": self.model_difference(k),
                "phase": m.info.get("phase"), "effects": list(m.effects),
                "margins_model": m.info.get("margins_model", "analytic"),
                "states": list(m.state_names), "notes": list(m.info.get("notes", []))})
        return _finite({
            "scenario": self.scenario_name, "points": points,
            "states": _union(m.state_names for m in self.analytic),
            "inputs": _union(m.input_names for m in self.analytic),
            "effects": _union(m.effects for m in self.analytic),
            "frozen_point": [{"time_s": f.time_s, "model": lab, "table": f.table(),
                              "note": f.note}
                             for f, lab in zip(self.frozen, self._frozen_labels(), strict=True)],
            "ltv": ({"t_start_s": float(self.ltv.t_s[0]), "t_end_s": float(self.ltv.t_s[-1]),
                     "metrics": self.ltv.metrics} if self.ltv else None),
            "notes": list(self.notes)})

    def save(self, directory: str | Path) -> dict[str, Path]:
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        paths = {}
        if self.analytic:
            for key, models in (("linear_models", self.analytic),
                                ("jacobian_models", self.jacobian)):
                p = save_grid(models, out, key)
                paths[f"{key}_npz"], paths[f"{key}_mat"] = p["npz"], p["mat"]
                paths[f"{key}_json"] = out / f"{key}.json"
                paths[f"{key}_json"].write_text(json.dumps(grid_json(models)))
        paths["summary"] = out / "summary.json"
        paths["summary"].write_text(json.dumps(self.summary(), indent=2))
        return paths


def _union(lists) -> list[str]:
    """Every name of any point, in order of first appearance (per-point lists in points)."""
    return list(dict.fromkeys(n for names in lists for n in names))


def _response(r, n: int = 200) -> dict[str, list[float]]:
    """The loop's Bode/Nichols arrays, thinned to about n frequencies."""
    stride = max(1, len(r.frequency_rad_s) // n)
    return {"frequency_rad_s": r.frequency_rad_s[::stride].tolist(),
            "gain_db": r.gain_db[::stride].tolist(), "phase_deg": r.phase_deg[::stride].tolist()}


def _complex(v: np.ndarray) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in np.asarray(v, complex)]


def _finite(o):
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        return _finite(float(o))
    return o


def linearize(scenario: Scenario, *, times: Sequence[float] | None = None, step_s: float = 5.0,
              effects: Effects | None = None, axes: Sequence[str] = ("pitch", "yaw"),
              events: bool = True, verify: bool = True, frozen_every: int = 3,
              trajectory: Trajectory6 | None = None, progress: Progress | None = None,
              should_cancel: Callable[[], bool] | None = None) -> LinearizationResult:
    """Linearize a scenario along its 6-DoF closed-loop trajectory (module docstring).

    Points (``poi_requests``): every ``step_s`` from lift-off to the end of the last
    gimballed burn, plus the events with ``events``, each at its exact time (``states_at``).
    ``effects`` default to those mirroring the 6-DoF blocks (``effects_for``); an effect a
    point cannot have drops out there (``effects_at``), with a note in the point's summary.
    The frozen-point check runs at every ``frozen_every``-th point: theta0 = 1 mrad and a
    1 mrad step of the pitch deflection command.
    """
    def tick(f: float, msg: str) -> None:
        if progress is not None:
            progress(f, msg)
        if should_cancel is not None and should_cancel():
            raise InterruptedError("cancelled")

    traj = trajectory or fly(scenario, progress=lambda f, m: tick(0.3 * f, m),
                             should_cancel=should_cancel)
    effects = effects or effects_for(scenario)
    requests, notes = poi_requests(traj, times, step_s, events)
    pts = states_at(traj, requests)
    builder, jac = PointBuilder(pts), JacobianLinearizer(pts)
    analytic, jacobian, aps, maps = [], [], [], []
    for n in range(len(requests)):
        pt = builder.point(n)
        coast = is_coast(scenario, int(pts.phase[n]))
        eff, why = (_coast_effects(effects) if coast else effects_at(effects, pt))
        m = build_linear_model(pt, eff, axes, path=f"points[{n}]")
        m.info["notes"] = why + _saturation(pts, n)
        m.info["phase"] = scenario.mission.phases[int(pts.phase[n])].name
        m.info["margins_model"] = "jacobian" if coast else "analytic"
        masses = [s.mass_kg for s in pt.slosh] if eff.slosh else []
        tanks = [s.tank_index for s in pt.slosh] if eff.slosh else []
        analytic.append(m)
        maps.append(coordinate_map(m, scenario, pts.x[n], masses, pt.mass_kg, tanks))
        jacobian.append(jac.model(n, m, masses, pt.mass_kg, cmap=maps[-1]))
        dt = 1.0 / scenario.gnc.sixdof.coast_rate_hz if coast else None
        aps.append(autopilot_point(scenario, pt.time_s, pt.dynamic_pressure_pa, dt))
        tick(0.3 + 0.4 * (n + 1) / max(len(requests), 1), f"linearized t={pt.time_s:.1f} s")
    loops = [j if a.info["margins_model"] == "jacobian" else a
             for a, j in zip(analytic, jacobian, strict=True)]
    margins = analyze_points(loops, aps) if analytic else MarginsResult(())
    frozen: list[FrozenPointResult] = []
    ltv = None
    if verify and analytic:
        ends = traj.spans()
        limits = [ends[int(i)][1] for _, i in requests]
        frozen = _frozen(pts, analytic, jacobian, maps, frozen_every, limits)
        tick(0.85, "frozen-point verification done")
        ltv = _ltv(traj, PointBuilder(traj), effects, axes, notes)
    tick(1.0, "linearization done")
    return LinearizationResult(scenario.name, np.array([m.time_s for m in analytic]),
                               tuple(analytic), tuple(jacobian), margins, tuple(frozen), ltv,
                               tuple(notes), traj)


def _coast_effects(effects: Effects) -> tuple[Effects, list[str]]:
    """A coast: the rigid model (the 6-DoF holds the actuator and bending states where no
    engine gimbals, and a tank without axial acceleration has no restoring force). The
    analytic model has no reaction-control torque: the margins come from the Jacobian
    model of the 6-DoF, whose RCS torque is the autopilot's command times
    ``torque_max_Nm / full_command_rad`` (``engine.dynamics.sixdof``)."""
    return (Effects(aero_damping=effects.aero_damping),
            ["coast on reaction control: rigid model; margins of the Jacobian model (RCS "
             "torque), the autopilot at the coast rate"])


def _saturation(pts: Trajectory6, n: int) -> list[str]:
    """A note when the reference actuator is saturated at point n (a transient)."""
    from engine.dynamics.sixdof import sixdof_layout

    limit, rate = tvc_limits(pts, int(pts.phase[n]))
    u = pts.u[n] if pts.u is not None else np.zeros(3)
    rcs = pts.scenario.gnc.rcs
    if is_coast(pts.scenario, int(pts.phase[n])):
        if np.max(np.abs(u[:2])) < rcs.full_command_rad:
            return []
        return [f"reaction control saturated on the reference (command "
                f"{np.degrees(np.max(np.abs(u[:2]))):.1f} deg, full torque from "
                f"{np.degrees(rcs.full_command_rad):.1f} deg): a slew, no linear loop here"]
    if saturated_at(pts.x[n][None], u, sixdof_layout(pts.scenario), limit, rate) is None:
        return []
    cmd = float(np.degrees(np.max(np.abs(u[:2]))))
    return [f"TVC saturated on the reference here (command {cmd:.1f} deg, stop "
            f"{np.degrees(limit):.1f} deg, or at the rate limit): the linear model and its "
            "margins assume an unsaturated actuator"]


def _frozen(pts, analytic, jacobian, maps, every, limits) -> list[FrozenPointResult]:
    out = []
    for n in range(0, len(analytic), max(every, 1)):
        m = analytic[n]
        if "theta" not in m.state_names:
            continue
        xi0 = np.zeros(len(m.states))
        xi0[m.index("state", "theta")] = 1e-3
        step = np.zeros(len(m.inputs))
        step[[j for j, s in enumerate(m.inputs) if s.group == "control" and s.axis == "pitch"]] = 1e-3

        def du(t, step=step):
            return step

        # in a coast only the Jacobian model has the reaction-control torque
        labels = (("jacobian",) if m.info.get("margins_model") == "jacobian"
                  else ("analytic", "jacobian"))
        models = [jacobian[n]] if len(labels) == 1 else [m, jacobian[n]]
        res = frozen_points(pts, n, models, maps[n], xi0, du, t_limit=limits[n])
        out += [replace(r, label=lab) for r, lab in zip(res, labels, strict=True)]
    return out


def _ltv(traj, builder, effects, axes, notes) -> LtvResult | None:
    window = ltv_window(traj)
    if window is None:
        notes.append("LTV verification skipped: no powered phase with a time-only attitude law")
        return None
    _, t_a, t_b = window
    k0, k1 = traj.index_at(t_a), traj.index_at(t_b)
    grid = list(range(k0, k1 + 1, 5)) + ([k1] if (k1 - k0) % 5 else [])
    models, maps = [], []
    for k in grid:
        pt = builder.point(k)
        models.append(build_linear_model(pt, effects_at(effects, pt)[0], axes))
        masses = [s.mass_kg for s in pt.slosh]
        maps.append(coordinate_map(models[-1], traj.scenario, traj.x[k], masses, pt.mass_kg,
                                   [s.tank_index for s in pt.slosh]))
    xi0 = np.zeros(len(models[0].states))
    xi0[models[0].index("state", "theta")] = 2e-3
    ap = autopilot_point(traj.scenario, t_a, builder.point(k0).dynamic_pressure_pa)
    return ltv_closed_loop(traj, k0, float(traj.time_s[k1]), models, maps, ap, xi0)
