"""Re-targeting: correct the optimal program so that the simulator, flown open loop, meets the
target orbit.

The transcription approximates the dynamics (tables and atmosphere are piecewise linear, so
collocation error does not vanish with the degree), and an open-loop replay amplifies the
residual error: a GTO apogee moves by tens of kilometres per m/s at perigee. A few Gauss-Newton
steps on small corrections, with finite-difference sensitivities from the simulator itself,
close the gap, as a mission analyst's targeting run would. Knobs: constant pitch and yaw offsets
of the injection phase's attitude table, the length of the coast before it, and, when the
injection burn cannot be cut off (a solid motor) and payload is maximized, the payload mass (the
optimum spends every m/s, so the replay's small energy deficit costs payload). The corrections
are reported.
"""

from __future__ import annotations

import copy
import logging
from dataclasses import dataclass, field

import numpy as np

from engine.results import SimulationResult
from engine.simulation.run import Simulator
from engine.spec import Scenario, scenario_from_dict

log = logging.getLogger(__name__)

SCALE = {"perigee_alt_m": 100.0, "apogee_alt_m": 100.0, "inclination_deg": 0.001}


@dataclass
class Retarget:
    """Outcome of re-targeting: corrections applied and the residuals before and after."""

    knobs: list[str]
    corrections: list[float]
    errors_before: dict[str, float]
    errors_after: dict[str, float]
    simulations: int
    notes: list[str] = field(default_factory=list)


def _knobs(data: dict, inj: int, cut_on: str | None) -> list[tuple[str, int, str]]:
    phases = data["mission"]["phases"]
    out = []
    opt = data.get("optimization") or {}
    if opt.get("objective") == "max_payload" and cut_on is None:
        # with no cutoff the optimum spends every m/s; the replay adjusts the payload it carries
        names = [e["name"] for e in data["vehicle"]["elements"]]
        out.append(("payload mass (kg)", names.index(opt["payload_element"]), "payload"))
    if phases[inj]["attitude"]["law"] == "table":
        out += [("pitch offset (deg)", inj, "pitch"), ("yaw offset (deg)", inj, "yaw")]
    prev = inj - 1
    cond = phases[prev]["end"]["condition"] if prev >= 0 else {}
    if prev >= 0 and phases[prev]["attitude"]["law"] == "coast" and cond.get("kind") == "time":
        out.append(("coast length (s)", prev, "coast"))
    return out


def _apply(data: dict, knobs, delta: np.ndarray) -> dict:
    """Write the corrections into scenario data."""
    d = copy.deepcopy(data)
    for (_, i, kind), dv in zip(knobs, delta, strict=True):
        if kind == "payload":
            d["vehicle"]["elements"][i]["dry_mass_kg"] += dv
            continue
        ph = d["mission"]["phases"][i]
        if kind == "pitch":
            ph["attitude"]["pitch_deg"] = [v + dv for v in ph["attitude"]["pitch_deg"]]
        elif kind == "yaw":
            yaw = ph["attitude"].get("yaw_deg") or [d["mission"]["launch_azimuth_deg"]] * len(
                ph["attitude"]["x"])
            ph["attitude"]["yaw_deg"] = [v + dv for v in yaw]
        else:
            ph["end"]["condition"]["value"] = ph["end"]["condition"]["value"] + dv
    return d


def _run(sim: Simulator, p0: np.ndarray, knobs, delta: np.ndarray) -> SimulationResult:
    """Simulate with the corrections as parameters (no rebuild of the functions)."""
    p = p0.copy()
    phase: dict[int, dict[str, float]] = {}
    lay = sim.model.layout
    for (_, i, kind), dv in zip(knobs, delta, strict=True):
        if kind == "payload":
            p[lay.e(i, "dry_mass_kg")] += dv
        else:
            name = {"pitch": "pitch_bias_rad", "yaw": "yaw_bias_rad", "coast": "time_shift_s"}[kind]
            phase.setdefault(i, {})[name] = np.radians(dv) if kind != "coast" else dv
    return sim.run(params=p, phase_params=phase)


def _errors(res: SimulationResult, keys: list[str]) -> np.ndarray:
    err = res.summary.get("target_errors") or {}
    if res.status != "completed" or any(err.get(k) is None for k in keys):
        return np.full(len(keys), np.nan)
    return np.array([err[k] / SCALE[k] for k in keys])


def retarget(scn: Scenario, inj: int, cut_on: str | None, max_iter: int = 6) -> tuple[
        Scenario, SimulationResult, Retarget]:
    """Correct ``scn`` (already optimal) so its simulation meets the target orbit."""
    data = scn.model_dump(mode="json")
    keys = [k for k in SCALE if k != cut_on]
    knobs = _knobs(data, inj, cut_on)
    simulator = Simulator(scn, compiled=False)
    p0 = simulator.model.nominal_params()
    sim = lambda dd: _run(simulator, p0, knobs, dd)  # noqa: E731
    res = sim(np.zeros(len(knobs)))
    count = 1
    before = dict(res.summary.get("target_errors") or {})
    delta = np.zeros(len(knobs))
    e = _errors(res, keys)
    steps = np.array([{"coast": 0.5, "payload": 1.0}.get(k[2], 0.01) for k in knobs])
    for _ in range(max_iter if knobs else 0):
        if np.all(np.abs(e) < 1.0) or not np.all(np.isfinite(e)):
            break
        J = np.zeros((len(keys), len(knobs)))
        for c in range(len(knobs)):
            dd = delta.copy()
            dd[c] += steps[c]
            J[:, c] = (_errors(sim(dd), keys) - e) / steps[c]
            count += 1
        if not np.all(np.isfinite(J)):
            break
        step = np.linalg.lstsq(J, -e, rcond=None)[0]
        for _ in range(6):  # backtracking: accept only a step that reduces the residual
            trial = sim(delta + step)
            count += 1
            e_trial = _errors(trial, keys)
            if np.all(np.isfinite(e_trial)) and np.linalg.norm(e_trial) < np.linalg.norm(e):
                break
            step = step / 4
        else:
            break
        delta, res, e = delta + step, trial, e_trial
    final = scenario_from_dict(_apply(data, knobs, delta))
    if np.any(delta != 0):
        res = Simulator(final, compiled=False).run()  # the corrected scenario, as written
        count += 1
    info = Retarget([k[0] for k in knobs], delta.tolist(), before,
                    dict(res.summary.get("target_errors") or {}), count)
    log.info("re-targeting: corrections %s after %d simulations", delta, count)
    return final, res, info
