"""Constructed flights for the audit's tests: a SimulationResult of the small two-stage example
with chosen samples (no simulation), so that each check sees exactly the flaw it must find."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from engine.results import SimulationResult
from engine.simulation.channels import NAMES
from engine.simulation.conditions import describe
from engine.spec import scenario_from_dict
from engine.vehicle.model import N_KINEMATIC

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
R_EQ = 6_378_137.0

# phases of small_launcher_2stage.json
VERTICAL, PITCH, GRAVITY_TURN, STAGE2_EARLY, STAGE2, COAST, CIRC, PAYLOAD_COAST = range(8)


def small_data() -> dict:
    return json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())


def scenario(data: dict | None = None):
    return scenario_from_dict(data or small_data())


def flight(scn, phases: list[tuple[int, float, float]], *, per_phase: int = 21,
           channels: dict | None = None, propellant: dict | None = None,
           reasons: dict | None = None, dof: int = 3, status: str = "completed",
           extra: tuple = ()) -> SimulationResult:
    """Samples of ``(phase, t_start, t_end)`` spans in order; a nominal orbit everywhere
    (500 km circular, 97.4 deg), no air, every tank empty, unless ``channels`` (name ->
    function of time) or ``propellant`` (element -> function of time) say otherwise.
    ``reasons`` overrides a phase's end reason (such as ``"guidance cutoff"``)."""
    t = np.concatenate([np.linspace(a, b, per_phase) for _, a, b in phases])
    ph = np.concatenate([np.full(per_phase, i) for i, _, _ in phases])
    names = list(NAMES) + [c[0] for c in extra]
    y = np.zeros((t.size, len(names)))
    nominal = {"alt_m": 500e3, "perigee_alt_m": 495e3, "apogee_alt_m": 505e3,
               "sma_m": R_EQ + 500e3, "ecc": 7e-4, "inc_deg": 97.4}
    for name, f in ({k: (lambda tt, v=v: np.full_like(tt, v)) for k, v in nominal.items()}
                    | (channels or {})).items():
        y[:, names.index(name)] = f(t)
    elements = [e.name for e in scn.vehicle.elements]
    x = np.zeros((t.size, N_KINEMATIC + len(elements)))
    for name, f in (propellant or {}).items():
        x[:, N_KINEMATIC + elements.index(name)] = f(t)
    events = [{"name": "lift-off", "time_s": 0.0, "phase": scn.mission.phases[0].name,
               "kind": "liftoff", "reason": ""}]
    for i, _, b in phases:
        p = scn.mission.phases[i]
        events.append({"name": p.event.name if p.event else f"end of {p.name}", "time_s": b,
                       "phase": p.name, "kind": "phase_end",
                       "reason": (reasons or {}).get(i, describe(p.end.condition)),
                       "drop": list(p.event.drop) if p.event else []})
    flown = {i for i, _, _ in phases}  # guided: a 6-DoF flight, or one guidance cut off
    guided = dof == 6 or "guidance cutoff" in (reasons or {}).values()
    peg = [k for k, p in enumerate(scn.mission.phases)
           if guided and k in flown and any(g.phase == p.name and g.mode == "peg"
                                            for g in scn.gnc.guidance.phases)]
    return SimulationResult(time_s=t, phase_index=ph, states=x, outputs=y, events=events,
                            params=np.zeros(1), scenario=scn, status=status, stats={},
                            dof=dof, extra_channels=tuple(extra), guided_phases=tuple(peg))


def whole_flight() -> list[tuple[int, float, float]]:
    """The small example's phases at their usual times (3-DoF run of the example)."""
    return [(VERTICAL, 0, 10), (PITCH, 10, 16), (GRAVITY_TURN, 16, 131), (STAGE2_EARLY, 131, 175),
            (STAGE2, 175, 412), (COAST, 412, 2717), (CIRC, 2717, 2915),
            (PAYLOAD_COAST, 2915, 2975)]
