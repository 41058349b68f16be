"""The transcription grid of a phase: its interval boundaries, as fractions of its duration.

A collocation polynomial (or an RK4 step) is accurate to high order only where the dynamics
are smooth. Two kinds of kinks break that:
- the atmosphere's layers and the aerodynamic tables, felt where the dynamic pressure is not
  negligible: the intervals there stay short (``max_interval_burn_s``), as the accuracy is first
  order in their length;
- the breakpoints of a solid motor's thrust table, at known times after its ignition: the grid
  puts an interval boundary on each, so its thrust and mass flow are linear inside every
  interval. Off the grid, the kinks of the three-stage example's boosters had cost the
  transcription 10 kg of propellant against the simulator by the end of the ground-lit burn;
- the ends of a pitch kick's rate ramps (``kick_kinks``), where its attitude law changes
  expression. Inside intervals, they cost the boosted example's kick 0.09 m/s against the
  simulator by its end, and the open-loop replay 388 km of GTO apogee before re-targeting.

In vacuum (dynamic pressure under ``VACUUM_Q_PA`` along the initial guess) the intervals may be
longer (``max_interval_vacuum_s``); a coast has its own limit (``max_interval_coast_s``).
"""

from __future__ import annotations

import math

import numpy as np

from engine.gnc.attitude_laws import kick_onset_s
from engine.results import SimulationResult
from engine.spec import Scenario
from engine.spec.optimization import TranscriptionSettings

VACUUM_Q_PA = 10.0  # drag under it is below 1e-3 of a small upper stage's thrust
_MERGE = 1e-3  # breakpoints closer than this fraction of the phase to a boundary are merged


def thrust_kinks(scn: Scenario, guess: SimulationResult, mi: int) -> list[float]:
    """Times along the guess of the thrust-table breakpoints of the solid motors that burn in
    mission phase ``mi`` (each ignites at the start of the first phase it burns in)."""
    phases = scn.mission.phases
    out: list[float] = []
    for el in scn.vehicle.elements:
        if el.solid_motor is None or el.name not in phases[mi].burning:
            continue
        first = next(i for i, ph in enumerate(phases) if el.name in ph.burning)
        t_ignition = float(guess.time_s[guess.phase_index == first][0])
        out += [t_ignition + float(t) for t in el.solid_motor.time_s]
    return out


def kick_kinks(scn: Scenario, guess: SimulationResult, mi: int, free: bool) -> list[float]:
    """Times along the guess where the pitch kick of mission phase ``mi`` ends its rate's rise,
    starts its fall and ends it (``engine.gnc.attitude_laws.kick_angle``). A free kick in a
    time-ended phase reaches its angle at the phase end whatever the angle, so its ramps are
    fixed in the phase; another kick's are those of its stated angle and rate."""
    ph = scn.mission.phases[mi]
    law = ph.attitude
    if law.law != "kick" or (onset := kick_onset_s(ph)) <= 0:
        return []
    t0 = float(guess.time_s[guess.phase_index == mi][0])
    if free and getattr(ph.end.condition, "kind", None) == "time":
        hold = ph.end.condition.value - onset
    else:
        hold = law.kick_deg / law.rate_deg_s
    return [t0 + onset, t0 + hold, t0 + hold + onset]


def phase_mesh(ts: TranscriptionSettings, t0: float, t1: float, burning: bool, q_max: float,
               kinks: list[float], minimum: int) -> np.ndarray:
    """Boundaries (0 = b_0 < ... < b_N = 1) of a phase flown from t0 to t1 along the guess: a
    boundary at each thrust kink inside it, each piece between them cut into equal intervals
    no longer than the phase's limit, at least ``minimum`` intervals in all."""
    T = t1 - t0
    if not burning:
        longest = ts.max_interval_coast_s
    elif q_max < VACUUM_Q_PA:
        longest = ts.max_interval_vacuum_s
    else:
        longest = ts.max_interval_burn_s
    edges = [0.0]
    for f in sorted((t - t0) / T for t in kinks) if T > 0 else []:
        if _MERGE < f < 1 - _MERGE and f - edges[-1] > _MERGE:
            edges.append(f)
    edges.append(1.0)
    lengths = np.diff(edges)
    count = np.array([max(1, math.ceil(L * T / longest - 1e-9)) for L in lengths])
    while count.sum() < minimum:
        count[int(np.argmax(lengths / count))] += 1
    pieces = [np.linspace(a, b, n + 1)[:-1] for a, b, n in zip(edges[:-1], edges[1:], count,
                                                                  strict=True)]
    return np.append(np.concatenate(pieces), 1.0)
