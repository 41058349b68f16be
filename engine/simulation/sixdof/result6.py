"""The time series, events and summary of one 6-DoF trajectory of a recorded batch."""

from __future__ import annotations

import math

import numpy as np

from engine.results import SimulationResult, summarize
from engine.simulation.conditions import describe
from engine.simulation.fastcall import FastCall
from engine.vehicle.model import N_KINEMATIC
from engine.vehicle.propulsion import G0

from .channels6 import extra_channels

_WHY = {"backup": "back-up timer", "impact": "impact", "max_duration": "maximum mission duration",
        "guidance": "guidance cutoff"}


def _events(scn, outcomes):
    events = [{"name": "lift-off", "time_s": 0.0, "phase": scn.mission.phases[0].name,
               "kind": "liftoff", "reason": ""}]
    for i, oc in enumerate(outcomes):
        ph = scn.mission.phases[i]
        events.append({"name": ph.event.name if ph.event else f"end of {ph.name}",
                       "time_s": oc.t_end, "phase": ph.name, "kind": "phase_end",
                       "reason": _WHY.get(oc.reason, describe(ph.end.condition)),
                       "drop": list(ph.event.drop) if ph.event else []})
    return events


def guidance_margin_s(scn, res: SimulationResult) -> float | None:
    """Burn time left at the last guidance cutoff (reference 001 §14), or at injection when no
    phase is cut by guidance: the propellant left in the phase's burning elements over their
    nominal flow."""
    cut = [e for e in res.events if e.get("reason") == "guidance cutoff"]
    if cut:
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


def _full_states(rows, phase_p: dict, p) -> dict[str, np.ndarray]:
    """Every recorded sample's full 6-DoF state x, controller state z and guidance vector g,
    and the p of each phase (rows of ``phase_params``, phase ``phase_params_index``)."""
    phases = sorted(phase_p)
    return {"time_s": np.array([r[0] for r in rows]), "phase": np.array([r[4] for r in rows]),
            "x": np.array([r[1] for r in rows]), "z": np.array([r[2] for r in rows]),
            "g": np.array([r[3] for r in rows]),
            "phase_params_index": np.array(phases, dtype=int),
            "phase_params": np.array([phase_p[i] for i in phases]) if phases else p[None, :]}


def _outputs(prep, rows, phase_p: dict, p) -> np.ndarray:
    """The output channels of every recorded row, phase by phase."""
    n_ch = prep.phases[0].out.size1_out(0)
    y = np.empty((len(rows), n_ch))
    phase = np.array([r[4] for r in rows], dtype=int)
    for i in np.unique(phase):
        o = FastCall(prep.phases[i].out)
        t_in, x_in, z_in, g_in, p_in = o.args
        p_in[:] = phase_p.get(int(i), p)
        out = o.res[0]
        for j in np.nonzero(phase == i)[0]:
            t_in[0], x_in[:], z_in[:], g_in[:] = rows[j][0:4]
            o()
            y[j] = out
    return y


def assemble(sim, batch, s: int) -> SimulationResult:
    prep = sim.prepare()
    scn = prep.scenario
    st = batch.state
    rows = st.records[s]
    p = st.p[:, s]
    y = _outputs(prep, rows, st.phase_p[s], p)
    lay = prep.sizes.lay
    states = np.array([r[1][:lay.n3] for r in rows])
    outcomes = st.outcomes[s]
    last = outcomes[-1].reason if outcomes else "completed"
    status = last if last in ("impact", "max_duration") else "completed"
    res = SimulationResult(
        time_s=np.array([r[0] for r in rows]), phase_index=np.array([r[4] for r in rows]),
        states=states, outputs=y, events=_events(scn, outcomes), params=p.copy(), scenario=scn,
        status=status, stats=dict(batch.stats), dof=6, extra_channels=extra_channels(scn, lay))
    res.full_states = _full_states(rows, st.phase_p[s], p)
    res.summary = summarize(res)
    res.summary["guidance_margin_s"] = guidance_margin_s(scn, res)
    res.summary["max_tvc_deflection_deg"] = math.degrees(float(st.peaks["tvc_deflection"][s]))
    res.summary["max_tvc_rate_deg_s"] = math.degrees(float(st.peaks["tvc_rate"][s]))
    return res
