"""What a flat planet (``environment.planet.model: "flat"``) and constant gravity cannot do.

A flat, non-rotating Earth has no orbits: orbital targets, orbital end conditions, PEG and the
optimizer (which scales by the planet's radius and circular speed and meets orbit targets)
are refused with the field that asks for them. The strapdown navigation integrates a zonal
gravity model, so it needs one. A start away from the launch site is written in the rotating
Earth's inertial frame, so it is refused too. Everything else (3-DoF and 6-DoF simulation,
compiled or not, with the pad hold-down and its rail, Monte Carlo, linearization) flies a flat
planet.
"""

from __future__ import annotations

from typing import Any

from .mission import AllOf, AnyOf, Condition

ORBITAL_CONDITIONS = ("apogee_altitude", "perigee_altitude", "semi_major_axis")


def _leaves(c) -> list[Condition]:
    if isinstance(c, Condition):
        return [c]
    children = c.any if isinstance(c, AnyOf) else c.all if isinstance(c, AllOf) else []
    return [leaf for child in children for leaf in _leaves(child)]


def check_flat(s: Any) -> None:
    """Raise ``path: message`` for the first feature a flat planet or constant gravity lacks
    in the Scenario ``s`` (called by its validator, so not typed by it: no import cycle)."""
    env = s.environment
    if env.gravity.model == "constant" and s.gnc.sensors.navigation.mode != "ideal":
        raise ValueError(
            "gnc.sensors.navigation.mode: the strapdown navigation needs a zonal "
            "gravity model (environment.gravity.model is 'constant')"
        )
    if not env.planet.flat:
        return
    start = getattr(s.mission, "start", None)
    if start is not None and start.kind != "launch_site":
        raise ValueError("mission.start.kind: a state or a recorded trajectory is given in the "
                         "Earth's inertial frame; a flat planet starts at its launch site")
    why = "a flat planet (environment.planet.model) has no orbits"
    if s.mission.target_orbit is not None:
        raise ValueError(f"mission.target_orbit: {why}")
    if s.optimization is not None:
        raise ValueError(
            "optimization: the optimizer scales by the planet's radius and "
            f"circular speed and targets orbits; {why} (simulate it instead)"
        )
    for i, ph in enumerate(s.mission.phases):
        for c in _leaves(ph.end.condition):
            if c.kind in ORBITAL_CONDITIONS:
                raise ValueError(f"mission.phases[{i}].end.condition: {c.kind} is undefined: {why}")
    for j, pg in enumerate(s.gnc.guidance.phases):
        if pg.mode == "peg":
            raise ValueError(f"gnc.guidance.phases[{j}].mode: PEG steers to an orbit; {why}")
