"""Write an optimal solution back into a scenario, so it can be simulated directly."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from engine.gnc.attitude_laws import kick_onset_s, kick_rate_to_reach
from engine.simulation.program import air_moves, attitude_table
from engine.spec import Scenario, scenario_from_dict
from engine.spec.mission import AnyOf
from engine.vehicle.model import VehicleModel
from engine.vehicle.propulsion import burn_time

from .endings import has_liquid_burnout
from .problem import LauncherProblem
from .transcription.base import PhaseSolution


def _table(sol: PhaseSolution, piecewise_constant: bool) -> dict[str, Any]:
    """Attitude table of a free-attitude phase. Collocation controls are interpolated
    linearly between their nodes; shooting controls are held over their intervals, written
    as a step table (each value at its interval start and just before the next)."""
    t = np.asarray(sol.u_t, dtype=float)
    u = np.degrees(sol.u)
    if piecewise_constant:
        ends = np.append(t[1:], sol.t[-1]) - 1e-6
        t = np.column_stack([t, ends]).ravel()
        u = np.repeat(u, 2, axis=0)
    keep = np.concatenate([[True], np.diff(t) > 1e-9])
    return {"law": "table", "schedule": "time", "time_reference": "mission",
            "x": [float(v) for v in t[keep]],
            "pitch_deg": [float(v) for v in u[keep, 0]],
            "yaw_deg": [float(v) for v in u[keep, 1]]}


def _turn_in_wind(scn: Scenario, sol: PhaseSolution, ch_values) -> dict[str, Any] | None:
    """The attitude table of a gravity turn the optimum flies through moving air, or None.
    The optimizer turns it onto the air-relative velocity in the scenario's wind: a program
    biased for that wind. Written as the program it is, the replay flies it; left a gravity
    turn, the replay would fly the turn's calm-air program instead
    (``engine.simulation.program``), another flight (401 x 599 km against the optimum's
    500 x 500 km on the Monte Carlo example, in a 0.5 m/s wind)."""
    rows = [ch_values(sol, k) for k in range(len(sol.t))]
    if not air_moves(scn, np.array([r["alt_m"] for r in rows])):
        return None
    t = np.asarray(sol.t, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 1e-9])
    pitch, yaw = attitude_table(t[keep], t, np.array([r["pitch_deg"] for r in rows]),
                                np.array([r["yaw_deg"] for r in rows]))
    return {"law": "table", "schedule": "time", "time_reference": "mission",
            "x": t[keep].tolist(), "pitch_deg": pitch.tolist(), "yaw_deg": yaw.tolist()}


def _burnouts(prob: LauncherProblem, mi: int) -> list[dict]:
    model = VehicleModel(prob.scenario)
    return [{"kind": "burnout", "element": model.elements[k].name}
            for k in model.phase(mi).burning if burn_time(model.elements[k]) is None]


NEAR_CIRCULAR = 0.01  # apogee - perigee below this fraction of the apogee radius


def _injection_cutoff(prob: LauncherProblem, sol: PhaseSolution, mi: int, ch_values,
                      duration: float) -> dict | None:
    """Cut off on the apsis the final burn moves most (as a guidance cutoff would), or on the
    semi-major axis when that apsis is the perigee of a near-circular target."""
    burnouts = _burnouts(prob, mi)
    if not burnouts:
        return None  # a solid motor burns to its end
    tgt = prob.scenario.mission.target_orbit
    R = prob.scenario.environment.planet.equatorial_radius_m
    start, end = ch_values(sol, 0), ch_values(sol, -1)
    d_rp = abs(end["perigee_alt_m"] - start["perigee_alt_m"])
    d_ra = abs(end["apogee_alt_m"] - start["apogee_alt_m"])
    if tgt is None:
        return {"condition": {"any": [{"kind": "time", "value": duration}] + burnouts}}
    if d_ra >= d_rp:
        leaf = {"kind": "apogee_altitude", "value": tgt.apogee_alt_m}
    elif tgt.apogee_alt_m - tgt.perigee_alt_m < NEAR_CIRCULAR * (R + tgt.apogee_alt_m):
        # raising perigee to a near-circular target: the replay's apogee may end a little
        # below the target perigee, which the perigee then never reaches; the energy (the
        # semi-major axis) rises through its target in any prograde burn
        leaf = {"kind": "semi_major_axis",
                "value": R + 0.5 * (tgt.perigee_alt_m + tgt.apogee_alt_m)}
    else:
        leaf = {"kind": "perigee_altitude", "value": tgt.perigee_alt_m}
    return {"condition": {"any": [leaf] + burnouts}}


def optimal_scenario(prob: LauncherProblem, phases: list[PhaseSolution], p_ext: np.ndarray,
                     ch_values, piecewise_constant: bool = False) -> Scenario:
    """The scenario with the optimal program, kick, durations, payload and azimuth."""
    scn = prob.scenario
    data = scn.model_dump(mode="json")
    L = prob.n_layout
    for j, mi in enumerate(prob.phase_index):
        ph, sol, out = scn.mission.phases[mi], phases[j], data["mission"]["phases"][mi]
        if mi in prob.kick_slot:
            kick = math.degrees(float(p_ext[prob.kick_slot[mi]]))
            out["attitude"]["kick_deg"] = kick
            if getattr(ph.end.condition, "kind", None) == "time":
                out["attitude"]["rate_deg_s"] = kick_rate_to_reach(
                    kick, ph.end.condition.value, kick_onset_s(ph))
        if prob.controlled[j]:
            out["attitude"] = _table(sol, piecewise_constant)
        elif ph.burning and ph.attitude.law == "gravity_turn":
            out["attitude"] = _turn_in_wind(scn, sol, ch_values) or out["attitude"]
        # the phase's timers count from its start, before the OCP's first phase (``pad``)
        duration = float(sol.t[-1] - sol.t[0]) + (prob.elapsed0 if j == 0 else 0.0)
        cond = ph.end.condition
        if mi == prob.phase_index[-1]:
            cut = _injection_cutoff(prob, sol, mi, ch_values, duration)
            if cut is not None:
                out["end"] = cut
        elif isinstance(cond, AnyOf) and has_liquid_burnout(VehicleModel(prob.scenario), cond):
            out["end"] = {"condition": {"any": [{"kind": "time", "value": duration}] + _burnouts(prob, mi)}}
        elif getattr(cond, "kind", None) in ("time", "apoapsis"):
            out["end"] = {"condition": {"kind": "time", "value": duration},
                          "backup_time_s": ph.end.backup_time_s}
    _write_parameters(prob, data, p_ext[:L])
    return scenario_from_dict(data)


def _write_parameters(prob: LauncherProblem, data: dict, p: np.ndarray) -> None:
    scn = prob.scenario
    model = VehicleModel(scn)
    lay = model.layout
    data["mission"]["launch_azimuth_deg"] = math.degrees(float(p[lay.g("launch_azimuth_rad")]))
    opt = scn.optimization
    if opt is not None and opt.objective == "max_payload":
        k = model.index(opt.payload_element)
        el = scn.vehicle.elements[k]
        data["vehicle"]["elements"][k]["dry_mass_kg"] = float(p[lay.e(k, "dry_mass_kg")]) / el.count
