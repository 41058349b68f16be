"""The time series, events and summary of one 6-DoF trajectory of a recorded batch."""

from __future__ import annotations

import math

import numpy as np

from engine.audit import audit_dicts
from engine.gnc.peg_onboard import peg_phases
from engine.results import SimulationResult, summarize
from engine.simulation.conditions import describe
from engine.simulation.fastcall import FastCall
from engine.simulation.limits import REASON_TEXT, STOPS

from .channels6 import extra_channels


def _events(scn, outcomes):
    events = [{"name": "lift-off", "time_s": 0.0, "phase": scn.mission.phases[0].name,
               "kind": "liftoff", "reason": ""}]
    for i, oc in enumerate(outcomes):
        ph = scn.mission.phases[i]
        events.append({"name": ph.event.name if ph.event else f"end of {ph.name}",
                       "time_s": oc.t_end, "phase": ph.name, "kind": "phase_end",
                       "reason": REASON_TEXT.get(oc.reason, describe(ph.end.condition)),
                       "drop": list(ph.event.drop) if ph.event else []})
    return events


def _full_states(rows, phase_p: dict, p) -> dict[str, np.ndarray]:
    """Every recorded sample's full 6-DoF state x, controller state z and guidance vector g,
    and the p of each phase (rows of ``phase_params``, phase ``phase_params_index``)."""
    phases = sorted(phase_p)
    return {"time_s": np.array([r[0] for r in rows]),
            "phase": np.array([r[4] for r in rows], dtype=int),
            "x": np.array([r[1] for r in rows]), "z": np.array([r[2] for r in rows]),
            "g": np.array([r[3] for r in rows]),
            "phase_params_index": np.array(phases, dtype=int),
            "phase_params": np.array([phase_p[i] for i in phases]) if phases else p[None, :]}


def _outputs(prep, full: dict, phase_p: dict, p) -> np.ndarray:
    """The output channels of every recorded sample, phase by phase, one call per sample (a
    function mapped over a run's samples, built per run, costs more to build than it saves)."""
    phase = full["phase"]
    y = np.empty((phase.size, prep.phases[0].out.size1_out(0)))
    for i in np.unique(phase):
        o = FastCall(prep.phases[i].out)
        t_in, x_in, z_in, g_in, p_in = o.args
        p_in[:] = phase_p.get(int(i), p)
        out = o.res[0]
        rows = np.nonzero(phase == i)[0]
        for j, t, x, z, g in zip(rows, full["time_s"][rows], full["x"][rows], full["z"][rows],
                                 full["g"][rows], strict=True):
            t_in[0] = t
            x_in[:], z_in[:], g_in[:] = x, z, g
            o()
            y[j] = out
    return y


def assemble(sim, batch, s: int) -> SimulationResult:
    prep = sim.prepare()
    scn = prep.scenario
    st = batch.state
    rows = st.records[s]
    p = st.p[:, s]
    full = _full_states(rows, st.phase_p[s], p)
    y = _outputs(prep, full, st.phase_p[s], p)
    lay = prep.sizes.lay
    outcomes = st.outcomes[s]
    last = outcomes[-1].reason if outcomes else "completed"
    status = last if last in STOPS else "completed"
    res = SimulationResult(
        time_s=full["time_s"].copy(), phase_index=full["phase"].copy(),
        states=full["x"][:, :lay.n3].copy(),
        outputs=y, events=_events(scn, outcomes), params=p.copy(), scenario=scn,
        status=status, stats=dict(batch.stats), dof=6, extra_channels=extra_channels(scn, lay),
        guided_phases=tuple(k for k in peg_phases(scn) if k < len(outcomes)))
    res.full_states = full
    res.summary = summarize(res)
    res.summary["max_tvc_deflection_deg"] = math.degrees(float(st.peaks["tvc_deflection"][s]))
    res.summary["max_tvc_rate_deg_s"] = math.degrees(float(st.peaks["tvc_rate"][s]))
    res.summary["audit"] = audit_dicts(res)  # again: it checks the TVC peaks just reported
    res.check_requirements()
    return res
