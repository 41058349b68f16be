"""The gravity turn through moving air flies its calm-air program (an open-loop attitude table).

A gravity turn is a design: the zero-angle-of-attack turn of the vehicle in the atmosphere it
was designed for. A launcher flies its atmospheric phase on an open-loop, inertially referenced
attitude program computed before flight, not by steering onto the air-relative velocity: it
has no air-data sensor to measure that velocity, and the turn it would fly is unstable. In a
gravity turn the flight-path angle obeys d(gamma)/dt = -(g/V) cos(gamma) + (F/(m V)) delta,
with delta the angle of the thrust off the velocity; a perturbation grows at the rate
g sin(gamma)/V (about 0.1 /s at 100 m/s), so any offset of the tracked direction is integrated
and amplified through the burn. Tracking the air-relative velocity, the wind tilts the thrust
by about w/V: on the small launcher example a jet stream peaking at 20 m/s at 11 km (its first
5.5 m/s, below 3 km, make 14 of the 19 deg) moved the stage-1 burnout pitch from 29.3 deg to
10.0 deg (head wind) or 57.7 deg (tail wind), and the PEG-guided second stage could not
recover (perigee -1,900 km, or impact). A fixed program is stable instead: the velocity
relaxes toward the thrust axis at about F/(m V) - g sin(gamma)/V (0.04 /s in the jet stream).
Flown on its calm-air program, the same vehicle in the same winds burns out within 0.11 deg
of the calm flight's flight-path angle and reaches its orbit; the wind shows as angle of
attack (Q-alpha 48-60 kPa deg in the jet stream, against 8 kPa deg in calm air), which is what
a vehicle's loads are checked against.

So a burning gravity-turn phase that meets moving air (the wind table is not zero somewhere
along the phase's calm flight; its scale is ignored, as Monte Carlo disperses it) is flown as
the pitch and yaw table of the same scenario flown in calm air, sampled at every output row
and scheduled on phase time. The table is the law's own attitude. Saturn V flew likewise: "a
time-programmed tilt steering mode ... from liftoff to Launch Escape Tower jettison", then the
iterative guidance mode (Boeing, Saturn V Launch Vehicle Guidance Equations SA-504,
D5-15706-4, 1967, abstract); the wind's drift is left to the closed-loop stage. In calm air, or
where no wind blows (a circularization burn above the atmosphere), the law is flown as
written: the program is the law's own flight there, without the table's interpolation.
"""

from __future__ import annotations

import numpy as np

from engine.environment.wind import wind_ned_np
from engine.results import SimulationResult
from engine.spec import Scenario, scenario_from_dict


def vertical_yaw(p_tab: np.ndarray, y_tab: np.ndarray) -> None:
    """A node on the vertical (pitch 90 deg) has no heading: its yaw takes that of the next
    node off the vertical. Interpolating toward an arbitrary yaw would swing the axis out of
    the launch plane during the kick (a 68 deg yaw sweep over the first node interval of a
    pitch-over), a lateral manoeuvre the 3-DoF reference never flew."""
    off = np.nonzero(np.abs(p_tab - 90.0) > 1e-6)[0]
    if not off.size:
        return
    for k in range(off[-1]):
        if abs(p_tab[k] - 90.0) <= 1e-6:
            y_tab[k] = y_tab[off[off > k][0]]


def attitude_table(nodes: np.ndarray, t: np.ndarray, pitch_deg: np.ndarray,
                   yaw_deg: np.ndarray, t0: float = 0.0,
                   start: tuple[float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(pitch, yaw) [deg] of a recorded attitude at the time nodes [s], the yaw unwrapped and
    set on the vertical nodes (``vertical_yaw``); ``t0`` is subtracted from the recorded time
    ``t`` [s] (0 for mission time, the phase start for phase time); ``start`` (pitch, yaw)
    [deg], when given, replaces the first node (after unwrapping, as the attitude the
    previous phase ended with)."""
    p_tab = np.interp(nodes, t - t0, pitch_deg)
    y_tab = np.unwrap(np.radians(np.interp(nodes, t - t0, yaw_deg)))
    if start is not None:
        p_tab[0], y_tab[0] = start[0], np.radians(start[1])
    vertical_yaw(p_tab, y_tab)
    return p_tab, np.degrees(y_tab)


def _calm(scn: Scenario) -> Scenario:
    data = scn.model_dump(mode="json")
    wind = data["environment"]["wind"]
    wind["speed_m_s"] = [0.0] * len(wind["speed_m_s"])
    return scenario_from_dict(data)


def air_moves(scn: Scenario, alt_m: np.ndarray) -> bool:
    """Whether the scenario's wind table blows anywhere at the altitudes [m] (its scale
    ignored: Monte Carlo disperses it)."""
    w = scn.environment.wind
    return bool(np.any(wind_ned_np(alt_m, w.altitude_m, w.speed_m_s, w.direction_deg) != 0.0))


def _turns(scn: Scenario) -> list[int]:
    return [i for i, ph in enumerate(scn.mission.phases)
            if ph.burning and ph.attitude.law == "gravity_turn"]


def calm_reference(scn: Scenario) -> Scenario | None:
    """The scenario in calm air, whose flight the calm-air program is read from, when a
    burning gravity-turn phase may meet moving air; None when the law is flown as written."""
    if not _turns(scn) or not any(s > 0 for s in scn.environment.wind.speed_m_s):
        return None
    return _calm(scn)


def on_program(scn: Scenario, ref: SimulationResult) -> tuple[Scenario, tuple[str, ...]]:
    """(the scenario as flown, the names of the phases flown on their program): every burning
    gravity-turn phase of ``scn`` that meets moving air replaced by its attitude table in
    ``ref``, the 3-DoF flight of ``calm_reference(scn)`` (module docstring); the scenario
    itself and () when no such phase meets moving air. ``engine.simulation.run`` flies the
    reference (``calm_air_program``)."""
    pitch, yaw, t, alt = (ref.channel("pitch_deg"), ref.channel("yaw_deg"), ref.time_s,
                          ref.channel("alt_m"))
    data, flown = scn.model_dump(mode="json"), []
    for i in _turns(scn):
        rows = np.nonzero(ref.phase_index == i)[0]
        if rows.size < 2 or not air_moves(scn, alt[rows]):
            continue
        t0 = float(t[rows[0]])
        nodes = np.unique(t[rows] - t0)
        p_tab, y_tab = attitude_table(nodes, t[rows], pitch[rows], yaw[rows], t0)
        data["mission"]["phases"][i]["attitude"] = {
            "law": "table", "schedule": "time", "time_reference": "phase", "x": nodes.tolist(),
            "pitch_deg": p_tab.tolist(), "yaw_deg": y_tab.tolist()}
        flown.append(scn.mission.phases[i].name)
    return (scenario_from_dict(data), tuple(flown)) if flown else (scn, ())
