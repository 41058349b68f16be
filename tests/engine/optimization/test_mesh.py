"""The transcription grid: 5 s intervals where atmosphere or thrust-table kinks make the
accuracy first order, 20 s where the dynamics are smooth (``problem._intervals``)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from engine.optimization.problem import build_problem
from engine.optimization.run import optimize
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _grid(name: str) -> dict[str, tuple[int, float]]:
    prob = build_problem(load_scenario(EXAMPLES / name))
    return {ph.name: (ph.n_intervals, float(ph.guess.t[-1] - ph.guess.t[0]))
            for ph in prob.ocp.phases}


def test_vacuum_burns_take_longer_intervals_than_atmospheric_and_solid_ones():
    small = _grid("small_launcher_2stage.json")
    for name in ("stage 2", "circularization"):  # liquid, dynamic pressure under 10 Pa
        n, T = small[name]
        assert n == math.ceil(T / 20.0), name
    n, T = small["gravity turn"]  # through max q
    assert n == math.ceil(T / 5.0)
    boosted = _grid("boosted_3stage.json")
    n, T = boosted["stage 3 burn"]  # in vacuum, but a solid motor's thrust table has kinks
    assert n == math.ceil(T / 5.0)
    n, T = boosted["stage 2 to parking orbit"]
    assert n == math.ceil(T / 20.0)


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
