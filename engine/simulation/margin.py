"""Guidance margin of a flown trajectory (reference 001, sec. 14), for 3-DoF and 6-DoF alike."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from engine.vehicle.model import N_KINEMATIC
from engine.vehicle.propulsion import G0

if TYPE_CHECKING:
    from engine.results import SimulationResult


def burn_time_left(res: SimulationResult, i: int, row: int) -> float | None:
    """Burn time left in phase i at sample ``row``: the propellant left in the phase's burning
    liquid elements over their nominal flow (the largest of them); None without liquid flow."""
    scn = res.scenario
    ph = scn.mission.phases[i]
    names = [e.name for e in scn.vehicle.elements]
    margin = None
    for name in ph.burning:
        el = scn.vehicle.element(name)
        flow = sum(e.thrust_vac_N * e.count / (e.isp_vac_s * G0) for e in el.engines) * el.count
        if flow <= 0:
            continue
        left = max(float(res.states[row, N_KINEMATIC + names.index(name)]), 0.0)
        m = left / (flow * ph.throttle)
        margin = m if margin is None else max(margin, m)
    return margin


def last_row(res: SimulationResult, i: int) -> int:
    """The last sample of phase i (the last sample of the run if it never flew)."""
    rows = np.nonzero(res.phase_index == i)[0]
    return int(rows[-1]) if rows.size else len(res.time_s) - 1


def guidance_margin_s(res: SimulationResult) -> float | None:
    """Burn time left at the end of the last phase closed-loop guidance flew
    (``res.guided_phases``; reference 001 §14), however it ended (a back-up condition may end
    a guided burn before its cutoff); None when guidance flew none: an unguided stage's
    unburned propellant is no guidance margin."""
    if not res.guided_phases:
        return None
    i = max(res.guided_phases)
    return burn_time_left(res, i, last_row(res, i))
