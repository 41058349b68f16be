"""The pad hold-down in the optimization: the OCP starts at the release.

Mission time 0 is ignition (``engine.dynamics.pad``). Until the release the vehicle sits on
the pad, burning at its pad thrust's mass flow, and nothing the optimizer decides moves it:
the held segment is fixed data, not a decision. So the first OCP phase starts at the release,
from the released state, with the phase's start and the first stage's ignition kept at mission
time 0 (its timers and thrust tables count from ignition). That state is the initial guess's:
the simulator's own pad segment (``engine.simulation.pad_run.fly_pad``), so that the
optimum's re-simulation flies the same pad. The release of "thrust_exceeds_weight" is thus
found once, at the nominal vehicle (a free payload mass moves it in the re-simulation; the
release of "time" does not move). A rail is not cut off: the vehicle on it is free in the
optimization as in the simulator, through the shared dynamics (``constrained_acceleration``).
"""

from __future__ import annotations

import numpy as np

from engine.results import SimulationResult
from engine.simulation.start_point import StartPoint
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

TIME_MATCH_S = 1e-9


def release_start(scn: Scenario, model: VehicleModel, guess: SimulationResult
                  ) -> StartPoint | None:
    """The released state of the guess's first phase as a start (None: no hold-down)."""
    if scn.mission.launch_site.hold_down is None:
        return None
    t_rel = float(guess.params[model.layout.g("release_time_s")])
    rows = np.nonzero((guess.phase_index == 0)
                      & (np.abs(guess.time_s - t_rel) <= TIME_MATCH_S * max(1.0, t_rel)))[0]
    if not rows.size:
        raise ValueError("mission.launch_site.hold_down: the initial guess has no sample at "
                         f"its release ({t_rel:.9g} s) in the first phase")
    ign = {k: 0.0 for k in model.phase(0).burning}
    return StartPoint(0, t_rel, guess.states[rows[-1]].astype(float).copy(), 0.0, ign)
