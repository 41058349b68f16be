"""The pad hold-down and the rail in the optimization: the OCP starts where the vehicle is free.

Mission time 0 is ignition (``engine.dynamics.pad``). Until the release the vehicle sits on
the pad, burning at its pad thrust's mass flow, and nothing the optimizer decides moves it:
the held segment is fixed data, not a decision. So the first OCP phase starts at the release,
from the released state, with the phase's start and the first stage's ignition kept at mission
time 0 (its timers and thrust tables count from ignition). That state is the initial guess's:
the simulator's own pad segment (``engine.simulation.pad_run.fly_pad``), so that the
optimum's re-simulation flies the same pad. The release of "thrust_exceeds_weight" is thus
found once, at the nominal vehicle (a free payload mass moves it in the re-simulation; the
release of "time" does not move).

A rail is flown alike: the OCP starts at its exit, from the guess's exit state (the exit is
located there to 1e-7 s). On the rail the vehicle's axis is the rail's, so nothing the
optimizer decides steers it; in the dynamics the rail's constraint is a switch at a
state-dependent time inside a collocation interval, which a polynomial does not represent (an
88 deg, 30 m rail gave an optimum 5 kg lighter whose re-simulation missed its perigee by
2,100 km). So the OCP's functions are built without the pad (``without_pad``): past
the start the vehicle is free. The rail's flight does depend on the vehicle's mass and on the rail's azimuth, so
a free payload mass, or a free launch azimuth with the rail's azimuth defaulting to it, is
refused with the rail's field.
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
    """The guess's state where the vehicle is free, at the release or the rail's exit, as a
    start (None: neither a hold-down nor a rail)."""
    site = scn.mission.launch_site
    if site.hold_down is None and site.rail is None:
        return None
    field = "hold_down" if site.rail is None else "rail"
    if site.rail is not None:
        _check_rail(scn)
        t_free = float(guess.summary["pad"]["rail_exit_time_s"])
    else:
        t_free = float(guess.params[model.layout.g("release_time_s")])
    rows = np.nonzero((guess.phase_index == 0)
                      & (np.abs(guess.time_s - t_free) <= TIME_MATCH_S * max(1.0, t_free)))[0]
    if not rows.size:
        raise ValueError(f"mission.launch_site.{field}: the initial guess has no sample where "
                         f"the vehicle is free ({t_free:.9g} s) in the first phase")
    ign = {k: 0.0 for k in model.phase(0).burning}
    return StartPoint(0, t_free, guess.states[rows[-1]].astype(float).copy(), 0.0, ign)


def _check_rail(scn: Scenario) -> None:
    """Refuse the decisions that would move the rail's flight (module docstring)."""
    opt, rail = scn.optimization, scn.mission.launch_site.rail
    if opt is None:
        return
    if opt.objective == "max_payload":
        raise ValueError("mission.launch_site.rail: the optimizer starts at the rail's exit, "
                         "whose state depends on the vehicle's mass; a free payload mass "
                         "(optimization.objective 'max_payload') would move it")
    if opt.free_launch_azimuth and rail.azimuth_deg is None:
        raise ValueError("mission.launch_site.rail.azimuth_deg: the rail points along the "
                         "launch azimuth, which optimization.free_launch_azimuth frees; give "
                         "the rail's azimuth (the optimizer starts at the rail's exit)")


def without_pad(scn: Scenario) -> Scenario:
    """The scenario without its hold-down and rail, for the OCP's functions past the start
    (the problem keeps the scenario itself, whose re-simulation flies the pad)."""
    site = scn.mission.launch_site.model_copy(update={"hold_down": None, "rail": None})
    mission = scn.mission.model_copy(update={"launch_site": site})
    return scn.model_copy(update={"mission": mission})
