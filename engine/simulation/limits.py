"""Runaway guards of the simulators: how long a phase may fly, how many steps it may take.

A phase ends on its end condition; a scenario whose condition never fires would otherwise fly
until the mission's maximum duration, and a stiff or discontinuous right-hand side (a vehicle
falling tail first through dense air, where the normal force flips direction at 180 deg of
angle of attack) drives the adaptive step down to microseconds, millions of steps for seconds
of flight. Both pin a worker for as long as the job's time limit allows. So:

- a phase flies at most its ``Mission.phase_limit`` (default an hour); reaching it stops the
  flight with the reason ``phase_limit`` (an error finding of the flight audit names the
  field), unless the mission's own maximum duration comes first, which stays a deliberate
  truncation;
- the 3-DoF integrator takes at most ``simulation.max_steps_per_s`` steps (accepted or
  rejected) per second of the phase's flight, after a grace of ``GRACE_S`` seconds' worth,
  plus one per known kink it must stop on; past that it raises ``RunawayError`` naming the
  phase. The 6-DoF steps at fixed rates, which the schema bounds (``gnc.sixdof``), so its
  steps per second are bounded by construction and its phases by the phase limit.

Errors a phase's flight raises (a step size underflow, an input no guidance can fly) are
raised again as ``SimulationError`` naming the phase (``mission.phases[i] ('name')``).
"""

from __future__ import annotations

from dataclasses import dataclass

from engine.spec import Scenario

STOPS = ("impact", "max_duration", "phase_limit")
"""Phase-end reasons that end the flight (no later phase is flown)."""

REASON_TEXT = {"backup": "back-up timer", "impact": "impact",
               "max_duration": "maximum mission duration",
               "phase_limit": "maximum phase duration", "guidance": "guidance cutoff"}
"""The ``reason`` of a phase-end event for each phase-end reason but its end condition."""

GRACE_S = 60.0
"""Seconds' worth of steps a phase may take before the per-second bound applies: its first
steps after a separation or an ignition are short, and a phase may last a fraction of a
second (the slowest example phase takes 166 steps, a power-on fall off the pad 23,000)."""


class SimulationError(ValueError):
    """A flight the simulator cannot fly, with the phase (and field) it comes from. A
    ValueError: it comes from the scenario's values, not from a fault of the program."""


class RunawayError(SimulationError):
    """The integrator took more steps than its runaway guard allows."""


def phase_path(scn: Scenario, i: int) -> str:
    """``mission.phases[i] ('name')``: how errors and findings name a phase."""
    return f"mission.phases[{i}] ('{scn.mission.phases[i].name}')"


def phase_stop(scn: Scenario, i: int, t_start: float) -> tuple[float, str]:
    """(mission time where phase i stops at the latest, the reason then): the phase's limit
    from its start, or the mission's maximum duration when that comes first (or together:
    a run the user cut short on purpose is truncated, not a runaway)."""
    limit, _ = scn.mission.phase_limit(i)
    if t_start + limit < scn.mission.max_duration_s:
        return t_start + limit, "phase_limit"
    return scn.mission.max_duration_s, "max_duration"


@dataclass
class StepBudget:
    """The steps phase ``what`` (its ``phase_path``) may take from ``t_start``: ``per_s`` per
    second of flight after ``GRACE_S`` seconds' worth, plus ``extra`` (its kinks)."""

    what: str
    t_start: float
    per_s: float
    extra: int = 0
    used: int = 0

    def spend(self, t: float, h: float) -> None:
        """Count one step attempt at time t (step h); raise RunawayError past the bound."""
        self.used += 1
        if self.used > self.per_s * (t - self.t_start + GRACE_S) + self.extra:
            raise RunawayError(
                f"{self.what}: the integrator ran away: {self.used} steps in "
                f"{t - self.t_start:.6g} s of the phase (t = {t:.6g} s, step {h:.3g} s), more "
                f"than simulation.max_steps_per_s = {self.per_s:g} per second of flight after "
                f"{GRACE_S:g} s of grace; the dynamics are stiff or discontinuous there (such "
                "as a vehicle falling tail first through the air)")
