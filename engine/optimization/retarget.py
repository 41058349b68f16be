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
import dataclasses
import logging
from dataclasses import dataclass, field

import numpy as np

from engine.results import SimulationResult
from engine.simulation.run import Simulator
from engine.spec import Scenario, scenario_from_dict

log = logging.getLogger(__name__)

SCALE = {"perigee_alt_m": 100.0, "apogee_alt_m": 100.0, "inclination_deg": 0.001,
         "ecc_x_m": 50.0, "ecc_y_m": 50.0}
# a target whose apsides differ by no more than this is circular: its eccentricity vector is 0
CIRCULAR_M = 100.0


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
    elif cut_on == "sma_m":
        # an injection burn that flies its own law (along the velocity, say) and is cut on the
        # semi-major axis leaves the eccentricity vector to place: the coast sets where the burn
        # starts, and the last steered burn's pitch the height of the orbit it starts from
        steered = [i for i in range(inj) if phases[i]["attitude"]["law"] == "table"]
        if steered:
            out.append((f"pitch offset of {phases[steered[-1]]['name']} (deg)", steered[-1],
                        "pitch"))
            if _time_leaf(phases[steered[-1]]["end"]["condition"]) is not None:
                # a burn cut on time (keeping a guidance reserve) sets the energy of the orbit
                # the injection burn starts from: the third knob for the eccentricity vector's
                # two components and the inclination (the pitch and coast alone stalled at
                # 2.9 km on the two-stage example)
                out.append((f"cut time of {phases[steered[-1]]['name']} (s)", steered[-1], "cut"))
    prev = inj - 1
    cond = phases[prev]["end"]["condition"] if prev >= 0 else {}
    if prev >= 0 and phases[prev]["attitude"]["law"] == "coast" and cond.get("kind") == "time":
        out.append(("coast length (s)", prev, "coast"))
    return out


def _time_leaf(cond: dict) -> dict | None:
    """The time leaf of a phase's end condition (itself, or a child of its 'any')."""
    for leaf in [cond, *cond.get("any", [])]:
        if leaf.get("kind") == "time":
            return leaf
    return None


def _apply(data: dict, knobs, delta: np.ndarray) -> dict:
    """Write the corrections into scenario data."""
    d = copy.deepcopy(data)
    for (_, i, kind), dv in zip(knobs, delta, strict=True):
        if kind == "payload":  # dv is the element's whole mass (as in _run), count units
            el = d["vehicle"]["elements"][i]
            el["dry_mass_kg"] += dv / el.get("count", 1)
            continue
        ph = d["mission"]["phases"][i]
        if kind == "pitch":
            ph["attitude"]["pitch_deg"] = [v + dv for v in ph["attitude"]["pitch_deg"]]
        elif kind == "yaw":
            yaw = ph["attitude"].get("yaw_deg") or [d["mission"]["launch_azimuth_deg"]] * len(
                ph["attitude"]["x"])
            ph["attitude"]["yaw_deg"] = [v + dv for v in yaw]
        else:
            leaf = _time_leaf(ph["end"]["condition"])
            leaf["value"] = leaf["value"] + dv
    return d


def _run(sim: Simulator, p0: np.ndarray, knobs, delta: np.ndarray,
         samples: bool = True) -> SimulationResult:
    """Simulate with the corrections as parameters (no rebuild of the functions); trial runs
    go without samples, as only their end orbit counts."""
    p = p0.copy()
    phase: dict[int, dict[str, float]] = {}
    lay = sim.model.layout
    for (_, i, kind), dv in zip(knobs, delta, strict=True):
        if kind == "payload":
            p[lay.e(i, "dry_mass_kg")] += dv
        elif dv != 0:
            name = {"pitch": "pitch_bias_rad", "yaw": "yaw_bias_rad", "coast": "time_shift_s",
                    "cut": "time_shift_s"}[kind]
            phase.setdefault(i, {})[name] = np.radians(dv) if kind in ("pitch", "yaw") else dv
    # a trial that moves no payload differs from the uncorrected flight only from the first
    # phase it corrects: it resumes there (the ascent before it is the same, to the last bit)
    try:
        return sim.run(params=p, phase_params=phase, samples=samples,
                       resume_at=min(phase) if phase and np.array_equal(p, p0) else None)
    except ValueError:  # the last run was not the uncorrected one up to there
        return sim.run(params=p, phase_params=phase, samples=samples)


def _keys(scn: Scenario, cut_on: str | None) -> list[str]:
    """The errors to null. A cut on the semi-major axis of a circular target fixes a, so the
    apsides' errors are -a|e| and +a|e|: a V in the knobs, whose floor a single knob meets where
    its line passes nearest the origin (the two-stage example's coast stalled at 290 m). The
    in-plane components of a times the eccentricity vector (``ecc_x_m``, ``ecc_y_m``, from the
    longitude of periapsis) are smooth and cross zero, as Gauss-Newton needs."""
    tgt = scn.mission.target_orbit
    if cut_on == "sma_m" and abs(tgt.apogee_alt_m - tgt.perigee_alt_m) <= CIRCULAR_M:
        return ["ecc_x_m", "ecc_y_m", "inclination_deg"]
    return [k for k in ("perigee_alt_m", "apogee_alt_m", "inclination_deg") if k != cut_on]


def _errors(res: SimulationResult, keys: list[str]) -> np.ndarray:
    err = dict(res.summary.get("target_errors") or {})
    inj = res.summary.get("injection") or {}
    if all(inj.get(k) is not None for k in ("sma_m", "ecc", "raan_deg", "argp_deg")):
        ae = inj["sma_m"] * inj["ecc"]
        varpi = np.radians(inj["raan_deg"] + inj["argp_deg"])
        err |= {"ecc_x_m": ae * np.cos(varpi), "ecc_y_m": ae * np.sin(varpi)}
    if res.status != "completed" or any(err.get(k) is None for k in keys):
        return np.full(len(keys), np.nan)
    return np.array([err[k] / SCALE[k] for k in keys])


def _jacobian(errors, delta: np.ndarray, e: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Finite-difference sensitivities of the errors to the knobs (one evaluation each)."""
    J = np.zeros((len(e), len(delta)))
    for c in range(len(delta)):
        dd = delta.copy()
        dd[c] += steps[c]
        J[:, c] = (errors(dd)[0] - e) / steps[c]
    return J


def _line_search(errors, delta, step, e, floor, tries: int = 6):
    """The first of step, step/4, ... (up to ``tries``, none with every knob moving less than
    ``floor``, a tenth of its finite-difference step) that reduces the residual: (delta,
    errors, result, evaluations); delta None when none does."""
    for k in range(tries):
        if k and np.all(np.abs(step) < floor):
            return None, e, None, k
        e_trial, out = errors(delta + step)
        if np.all(np.isfinite(e_trial)) and np.linalg.norm(e_trial) < np.linalg.norm(e):
            return delta + step, e_trial, out, k + 1
        step = step / 4
    return None, e, None, tries


def correct(errors, steps: np.ndarray, start: tuple, max_iter: int = 8):
    """Knob corrections that bring scaled errors within 1: ``errors(delta) -> (e, result)``,
    ``start`` being its value at no correction.

    Gauss-Newton: a finite-difference Jacobian first, then Broyden's rank-one update from each
    accepted step (J += (de - J dx) dx^T / dx^T dx; Dennis & Schnabel, Numerical Methods for
    Unconstrained Optimization, SIAM 1996, sec. 8.1), one evaluation per iteration instead of
    one per knob; a fresh Jacobian when an updated one gives no descent, or gains less than 20 %
    (the errors are far from linear in a coast length). Stops when every error is within 1, or
    when a step from a fresh Jacobian gains less than 20 % (the knobs can do no better, e.g. one
    knob against two errors). Returns (delta, errors, result, evaluations after start)."""
    delta = np.zeros(len(steps))
    e, out = start
    count, J, fresh = 0, None, False
    for _ in range(max_iter if len(steps) else 0):
        if np.all(np.abs(e) < 1.0) or not np.all(np.isfinite(e)):
            break
        if J is None:
            J, fresh = _jacobian(errors, delta, e, steps), True
            count += len(steps)
            if not np.all(np.isfinite(J)):
                break
        # an updated Jacobian gets two tries: when it misleads, measuring it again is cheaper
        # than backtracking along its step (the two-stage's coast: 4 trials saved)
        new, e_new, out_new, spent = _line_search(
            errors, delta, np.linalg.lstsq(J, -e, rcond=None)[0], e, 0.1 * steps,
            6 if fresh else 2)
        count += spent
        if new is None:
            if fresh:
                break
            J = None  # the updated Jacobian misleads: measure it again
            continue
        dx = new - delta
        stalled = np.linalg.norm(e_new) > 0.8 * np.linalg.norm(e)
        if stalled and fresh:
            delta, e, out = new, e_new, out_new
            break
        # Broyden's update; a stall on an updated Jacobian measures it again instead
        J = None if stalled else J + np.outer(e_new - e - J @ dx, dx) / (dx @ dx)
        fresh = False
        delta, e, out = new, e_new, out_new
    return delta, e, out, count


def retarget(scn: Scenario, inj: int, cut_on: str | None) -> tuple[
        Scenario, SimulationResult, Retarget]:
    """Correct ``scn`` (already optimal) so its simulation meets the target orbit (see
    ``correct``)."""
    data = scn.model_dump(mode="json")
    keys = _keys(scn, cut_on)
    knobs = _knobs(data, inj, cut_on)
    simulator = Simulator(scn, compiled=False, guidance=False)
    p0 = simulator.model.nominal_params()

    def errors(delta, samples=False):
        res = _run(simulator, p0, knobs, delta, samples)
        return _errors(res, keys), res

    steps = np.array([{"coast": 0.5, "payload": 1.0, "cut": 0.05}.get(k[2], 0.01) for k in knobs])
    # the orbit when nothing changes (with samples only if nothing can change)
    start = errors(np.zeros(len(knobs)), samples=not knobs)
    delta, _, res, count = correct(errors, steps, start)
    count += 1
    before = dict(start[1].summary.get("target_errors") or {})
    final = scenario_from_dict(_apply(data, knobs, delta))
    if knobs:
        # the corrected scenario with its samples, flown by the same functions with the
        # corrections as parameters; the written scenario flies it to the integrator's
        # tolerance (tests)
        res = dataclasses.replace(_run(simulator, p0, knobs, delta), scenario=final)
        count += 1
    info = Retarget([k[0] for k in knobs], delta.tolist(), before,
                    dict(res.summary.get("target_errors") or {}), count)
    log.info("re-targeting: corrections %s after %d simulations", delta, count)
    return final, res, info
