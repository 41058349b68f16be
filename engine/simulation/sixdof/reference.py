"""Open-loop guidance tables from a 3-DoF reference trajectory (reference 000 §3.3).

ASTOS flies the atmospheric ascent of a 6-DoF simulation on look-up tables exported from the
3-DoF scenario. Here every powered vertical rise and gravity turn gets a pitch and yaw table
vs mission time, sampled from the 3-DoF run of the same scenario every ``node_s`` seconds. A
pitch kick keeps its law, a function of time alone that starts from the vertical and ramps its
rate in and out (``engine.gnc.attitude_laws.kick_angle``): a table with 4 s nodes turned
those ramps back into rate steps, which saturated the TVC. A 3-DoF law can jump at a phase
boundary (a gravity turn snaps the axis onto the air-relative velocity the instant the kick
ends), which no vehicle that must rotate can fly; so each table starts from the attitude the
previous phase ended with, and the jump is spread over the first node interval. A coast that
precedes such a burn turns the vehicle instead to the attitude the burn starts with (the
vehicle is oriented before ignition, as a flight would be, rather than after it).
"""

from __future__ import annotations

import numpy as np

from engine.results import SimulationResult
from engine.simulation.program import attitude_table
from engine.spec import Scenario, scenario_from_dict

CONVERTED = ("vertical", "gravity_turn")


def _phase_rows(res: SimulationResult, i: int) -> np.ndarray:
    return np.nonzero(res.phase_index == i)[0]


def steering_tables(scn: Scenario, res: SimulationResult, node_s: float = 4.0) -> Scenario:
    """The scenario with its vertical and gravity-turn phases flown as time tables."""
    data = scn.model_dump(mode="json")
    pitch, yaw, t = res.channel("pitch_deg"), res.channel("yaw_deg"), res.time_s
    previous_end: tuple[float, float] | None = None
    for i, ph in enumerate(scn.mission.phases):
        rows = _phase_rows(res, i)
        if not rows.size:
            break
        t0, t1 = float(t[rows[0]]), float(t[rows[-1]])
        end = (float(pitch[rows[-1]]), float(yaw[rows[-1]]))
        if ph.attitude.law in CONVERTED and ph.burning and t1 > t0:
            nodes = np.unique(np.append(np.arange(t0, t1, node_s), t1))
            p_tab, y_tab = attitude_table(nodes, t[rows], pitch[rows], yaw[rows],
                                          start=previous_end)
            data["mission"]["phases"][i]["attitude"] = {
                "law": "table", "schedule": "time", "x": nodes.tolist(),
                "pitch_deg": p_tab.tolist(), "yaw_deg": y_tab.tolist()}
        previous_end = end
    _preorient_coasts(scn, res, data)
    return scenario_from_dict(data)


def _preorient_coasts(scn: Scenario, res: SimulationResult, data: dict) -> None:
    """A coast before a burn holds the burn's first attitude (a 2-node table), whatever the
    burn's law (an optimizer's table too: lit 39 deg off its coast attitude, an unguided kick
    stage swung +-55 deg for 10 s under reaction control); a converted burn's table then starts
    from that attitude."""
    pitch, yaw, t = res.channel("pitch_deg"), res.channel("yaw_deg"), res.time_s
    phases = scn.mission.phases
    for i in range(len(phases) - 1):
        nxt = phases[i + 1]
        if phases[i].burning or phases[i].attitude.law not in ("coast", "hold"):
            continue
        if not nxt.burning:
            continue
        rows, later = _phase_rows(res, i), _phase_rows(res, i + 1)
        if not rows.size or not later.size:
            continue
        t0, t1 = float(t[rows[0]]), float(t[rows[-1]])
        k = int(later[min(1, later.size - 1)])
        data["mission"]["phases"][i]["attitude"] = {
            "law": "table", "schedule": "time", "x": [t0, max(t1, t0 + 1.0)],
            "pitch_deg": [float(pitch[k])] * 2, "yaw_deg": [float(yaw[k])] * 2}
        if nxt.attitude.law in CONVERTED:
            data["mission"]["phases"][i + 1]["attitude"]["pitch_deg"][0] = float(pitch[k])
            data["mission"]["phases"][i + 1]["attitude"]["yaw_deg"][0] = float(yaw[k])
