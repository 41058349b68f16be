"""The transcription grid (``optimization.mesh``): 5 s intervals where the atmosphere's kinks
make the accuracy first order, 20 s in vacuum, and a boundary on every solid-motor thrust-table
breakpoint."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from engine.optimization.problem import build_problem
from engine.optimization.run import optimize
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _grid(name: str) -> dict[str, tuple[np.ndarray, float]]:
    prob = build_problem(load_scenario(EXAMPLES / name))
    return {ph.name: (ph.boundaries, float(ph.guess.t[-1] - ph.guess.t[0]))
            for ph in prob.ocp.phases}


def test_vacuum_burns_take_longer_intervals_than_atmospheric_ones():
    small = _grid("small_launcher_2stage.json")
    for name in ("stage 2", "circularization"):  # dynamic pressure under 10 Pa
        b, T = small[name]
        assert len(b) - 1 == math.ceil(T / 20.0), name
    b, T = small["gravity turn"]  # through max q
    assert len(b) - 1 == math.ceil(T / 5.0)
    assert np.allclose(np.diff(b), np.diff(b)[0])  # liquid engines: no kinks, a uniform grid


def test_solid_motor_breakpoints_are_interval_boundaries():
    """The boosted example's stage 3 (a solid motor igniting at the phase start, table times
    0, 2, 30, 60, 80, 87, 90 s) and its ground-lit boosters (igniting at lift-off, table times
    20, 40, 55 and 63.3 s falling in the 14-66 s ground-lit phase)."""
    boosted = _grid("boosted_3stage.json")
    b, T = boosted["stage 3 burn"]
    for t in (2, 30, 60, 80, 87):
        assert np.min(np.abs(b * T - t)) < 1e-9, t
    assert np.max(np.diff(b)) * T <= 20.0 + 1e-9  # in vacuum
    b, T = boosted["ground-lit burn"]
    for t in (20, 40, 55, 63.3):
        assert np.min(np.abs(14.0 + b * T - t)) < 1e-9, t
    assert np.max(np.diff(b)) * T <= 5.0 + 1e-9  # in the atmosphere


def _with_vacuum_interval(seconds: float):
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    ts = scn.optimization.transcription.model_copy(update={"max_interval_vacuum_s": seconds})
    return scn.model_copy(update={"optimization": scn.optimization.model_copy(
        update={"transcription": ts})})


def test_the_coarser_vacuum_grid_keeps_the_optimum():
    """Mesh refinement as the second method: with 5 s intervals in the vacuum burns too (four
    times the nodes there), the two-stage optimum moves by less than 1e-6."""
    coarse = optimize(_with_vacuum_interval(20.0), resimulate=False)
    fine = optimize(_with_vacuum_interval(5.0), resimulate=False)
    assert coarse.converged and fine.converged
    assert coarse.report.objective == pytest.approx(fine.report.objective, rel=1e-6)


def test_the_ends_of_a_free_kicks_rate_ramps_are_interval_boundaries():
    """The two-stage example's free kick over its 6 s phase ramps its rate up over the 2 s
    onset, holds it, and ramps it down over the last 2 s (``attitude_laws.kick_angle``): the
    law changes expression at 2 and 4 s, where the grid puts boundaries (the 5 s limit alone
    gives two 3 s intervals)."""
    b, T = _grid("small_launcher_2stage.json")["pitch-over"]
    assert T == pytest.approx(6.0)
    assert b * T == pytest.approx([0.0, 2.0, 4.0, 6.0])
