"""Closed-loop guidance of the optimal scenario: every burn that can be cut off flies PEG into
the state the optimizer's replay ends it in.

The replay flies the optimal program open loop (attitude tables, cutoffs on time or on the
targeted quantity) in 3-DoF. Flown open loop in 6-DoF, the attitude dynamics move a stage's
cutoff by kilometres, and an open-loop kick or circularization burn then lands off the
optimum's orbit. Targeting PEG at the replay's osculating orbit does not mend it: PEG's
'perigee' cutoff inserts at the perigee (flight-path angle 0), while the replay cuts off part
way round its orbit (the two-stage's stage 2 at 0.28 deg, 19 km above its perigee), so the
orbit is reached rotated by that arc: the timed coast then ends 20 deg past the apoapsis and
the circularization, cut on the semi-major axis, leaves 33 km of eccentricity. PEG targeted
at the replay's cutoff *state* (radius, speed, flight-path angle and plane, downrange free)
reaches the same point of the same orbit, and the timed coast after it the same point of the
next burn.

A burn is *cut off* at the end of the last phase of a liquid element's burn sequence (the
next phase burns none of its elements) unless that phase ends on the burnout alone (a lower
stage burned to depletion by design). Each such phase, and the phases PEG flies before it
without a break (a chain named in ``gnc.guidance.phases``), is guided; a solid motor burns to
its end and keeps its open-loop program. The optimizer keeps ``guidance_reserve_s`` of
propellant in every guided burn (reference 001 §14 designs for about 3 s), so that guidance,
not depletion, ends it.
"""

from __future__ import annotations

import math

import numpy as np

from engine.gnc.peg_onboard import peg_phases
from engine.results import SimulationResult
from engine.spec import Scenario, scenario_from_dict
from engine.vehicle.model import VehicleModel
from engine.vehicle.propulsion import G0, burn_time


def cut_burns(scn: Scenario) -> list[int]:
    """Phases that end a burn guidance can cut off (module docstring), when
    ``optimization.closed_loop`` is on."""
    opt = scn.optimization
    if opt is None or not opt.closed_loop:
        return []
    phases = scn.mission.phases
    out = []
    for i, ph in enumerate(phases):
        if not ph.burning or any(burn_time(scn.vehicle.element(n)) is not None
                                 for n in ph.burning):
            continue
        if getattr(ph.end.condition, "kind", None) == "burnout":
            continue  # designed to burn to depletion (a lower stage): nothing to cut
        if i + 1 == len(phases) or not set(ph.burning) & set(phases[i + 1].burning):
            out.append(i)
    return out


def chains(scn: Scenario) -> list[list[int]]:
    """The guided phases of each cut-off burn, in flight order: the phases PEG flies without a
    break up to the cut (from ``gnc.guidance.phases``), or the cut phase alone."""
    peg = peg_phases(scn)
    out = []
    for end in cut_burns(scn):
        start = end
        while start - 1 in peg and end in peg:
            start -= 1
        out.append(list(range(start, end + 1)))
    return out


def reserve_kg(scn: Scenario, model: VehicleModel, mi: int) -> dict[int, float]:
    """Element index -> propellant a guided burn keeps at its cut: ``guidance_reserve_s`` of
    the element's nominal flow at the phase's throttle (as ``engine.simulation.margin``
    measures the margin)."""
    ph = scn.mission.phases[mi]
    out = {}
    for name in ph.burning:
        el = scn.vehicle.element(name)
        flow = sum(e.thrust_vac_N * e.count / (e.isp_vac_s * G0) for e in el.engines) * el.count
        if flow > 0:
            out[model.index(name)] = scn.optimization.guidance_reserve_s * flow * ph.throttle
    return out


def cutoff_state(r: np.ndarray, v: np.ndarray) -> dict[str, float]:
    """``CutoffState`` fields of an inertial state r, v (3,) [m, m/s]: radius, speed,
    flight-path angle, and the plane of r x v as inclination and RAAN (h = |h| (sin i sin O,
    -sin i cos O, cos i), as ``engine.gnc.peg_target.plane_normal`` writes it)."""
    h = np.cross(r, v)
    rn, vn = float(np.linalg.norm(r)), float(np.linalg.norm(v))
    return {"radius_m": rn, "speed_m_s": vn,
            "flight_path_angle_deg": math.degrees(math.asin(float(r @ v) / (rn * vn))),
            "inclination_deg": math.degrees(math.atan2(math.hypot(h[0], h[1]), h[2])),
            "raan_deg": math.degrees(math.atan2(h[0], -h[1])) % 360.0}


def guide_to_replay(scn: Scenario, replay: SimulationResult) -> Scenario:
    """``scn`` with each chain of ``chains`` flown by PEG into the replay's state at the
    chain's cut; guidance owns that cut (``phase_end`` "burnout": the phase's own end is the
    open-loop program's, which the replay flew). Other guidance entries are kept."""
    groups = chains(scn)
    if not groups:
        return scn
    names = [ph.name for ph in scn.mission.phases]
    data = scn.model_dump(mode="json")
    guided = {i for g in groups for i in g}
    entries = [e for e in data["gnc"]["guidance"]["phases"] if names.index(e["phase"]) not in guided]
    for group in groups:
        rows = np.nonzero(replay.phase_index == group[-1])[0]
        if not rows.size:
            continue
        x = replay.states[rows[-1]]
        state = cutoff_state(x[0:3], x[3:6])
        entries += [{"phase": names[i], "mode": "peg", "cutoff": "state", "state": state,
                     "phase_end": "burnout" if i == group[-1] else "armed"} for i in group]
    data["gnc"]["guidance"]["phases"] = sorted(entries, key=lambda e: names.index(e["phase"]))
    return scenario_from_dict(data)
