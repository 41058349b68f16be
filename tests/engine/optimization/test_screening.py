"""Path constraints screened out where the guess keeps far inside them, and verified at the
solution: one that comes close is imposed after all (the problem is solved again)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.optimization import screening
from engine.optimization.ocp import PathConstraint
from engine.optimization.run import optimize
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _pc(name, lb, ub):
    return PathConstraint(name, None, np.array([lb]), np.array([ub]), np.array([1.0]))


def test_only_upper_bounds_far_inside_along_the_guess_are_screened():
    guess = {"q_Pa": np.array([100.0, 5_000.0, 5_900.0]), "n_axial_g": np.array([1.0, 5.0]),
             "alt_m": np.array([1e5, 2e5])}
    pairs = [(_pc("max_q", -np.inf, 60_000.0), "q_Pa"),  # 9.8 % of the bound: screened
             (_pc("max_axial_g", -np.inf, 6.0), "n_axial_g"),  # 83 %: kept
             (_pc("min_altitude", 5e4, np.inf), "alt_m")]  # a lower bound: kept
    kept, out = screening.screen(pairs, guess.__getitem__, 3)
    assert [pc.name for pc in kept] == ["max_axial_g", "min_altitude"]
    assert out == [screening.Screened(3, "max_q", "q_Pa", 60_000.0)]
    kept, out = screening.screen(pairs, None, 3)
    assert len(kept) == 3 and out == []


def test_a_screened_constraint_near_its_bound_at_the_solution_is_imposed(monkeypatch):
    """With a screening threshold of 90 %, the two-stage example's gravity-turn max q (about
    42 kPa against 60 kPa) is screened out; at the solution it is above half its bound, so the
    problem is solved again with it imposed, to the same optimum."""
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    normal = optimize(scn, resimulate=False)
    row = next(c for c in normal.constraints if c["name"] == "gravity turn.max_q")
    assert not row.get("screened") and row["value"] > 0.5 * row["upper"]
    assert any(c.get("screened") for c in normal.constraints)  # the upper phases are
    assert all(c["satisfied"] for c in normal.constraints)
    monkeypatch.setattr(screening, "SCREEN_FRACTION", 0.9)
    again = optimize(scn, resimulate=False)
    assert any("solved again with every path constraint" in n for n in again.notes)
    rows = {c["name"]: c for c in again.constraints}
    assert not any(c.get("screened") for c in again.constraints)
    assert "gravity turn.max_q" in rows and "stage 2.max_q" in rows
    assert abs(again.report.objective - normal.report.objective) < 1e-6
