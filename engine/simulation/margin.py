"""Guidance margin of a flown trajectory (reference 001, sec. 14), for 3-DoF and 6-DoF alike."""

from __future__ import annotations

import numpy as np

from engine.results import SimulationResult
from engine.vehicle.model import N_KINEMATIC
from engine.vehicle.propulsion import G0


def guidance_margin_s(scn, res: SimulationResult, guided: list[int] | None = None
                      ) -> float | None:
    """Burn time left at the last guidance cutoff (reference 001 §14), or at injection when no
    phase is cut by guidance: the propellant left in the phase's burning elements over their
    nominal flow.

    ``guided`` (the 3-DoF's rule): the indices of the phases guidance flew; the margin is then
    taken at the end of the last of them, however it ended (a back-up condition may end a
    guided burn before its cutoff), and is None when guidance flew none: an unguided stage's
    unburned propellant is no guidance margin."""
    cut = [e for e in res.events if e.get("reason") == "guidance cutoff"]
    if guided is not None:
        if not guided:
            return None
        i = max(guided)
        rows = np.nonzero(res.phase_index == i)[0]
        row = int(rows[-1]) if rows.size else len(res.time_s) - 1
    elif cut:
        i = [ph.name for ph in scn.mission.phases].index(cut[-1]["phase"])
        row = int(np.nonzero(np.isclose(res.time_s, cut[-1]["time_s"]))[0][-1])
    else:
        powered = [k for k, ph in enumerate(scn.mission.phases) if ph.burning]
        if not powered:
            return None
        i = powered[-1]
        rows = np.nonzero(res.phase_index == i)[0]
        row = int(rows[-1]) if rows.size else len(res.time_s) - 1
    ph = scn.mission.phases[i]
    names = [e.name for e in scn.vehicle.elements]
    margin = 0.0
    for name in ph.burning:
        el = scn.vehicle.element(name)
        flow = sum(e.thrust_vac_N * e.count / (e.isp_vac_s * G0) for e in el.engines) * el.count
        left = max(float(res.states[row, N_KINEMATIC + names.index(name)]), 0.0)
        if flow > 0:
            margin = max(margin, left / (flow * ph.throttle))
    return margin
