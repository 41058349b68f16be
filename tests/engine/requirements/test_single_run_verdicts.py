"""Requirement verdicts on one run: value, limit, margin and verdict for every requirement.

The dashboard's Value and Limit columns showed "-" (loads verdicts carried only ``values``), and
a simulate job returned no verdicts at all. The measured side of an expression is its
non-literal operand; the limit its literal(s), a range's two ends as [low, high].
"""

from __future__ import annotations

from pathlib import Path

import pytest

import engine
from engine.requirements.evaluate import Namespace, check_all, evaluate_expression
from engine.spec.requirements import Requirement

NS = Namespace({"injection.perigee_alt_m": 495e3, "injection.inclination_deg": 97.42,
                "max_q.value_Pa": 41e3})


def test_range_value_and_limits():
    d = evaluate_expression("470 km <= injection.perigee_alt_m <= 520 km", NS).as_dict()
    assert d["value"] == pytest.approx(495.0) and d["limit"] == [470.0, 520.0]
    assert d["margin"] == pytest.approx(25.0) and d["unit"] == "km" and d["verdict"] == "met"


def test_limit_on_the_left_and_a_function():
    d = evaluate_expression("45 kPa >= max_q.value_Pa", NS).as_dict()
    assert d["value"] == pytest.approx(41.0) and d["limit"] == 45.0
    d = evaluate_expression("abs(injection.inclination_deg - 97.4) < 0.01", NS).as_dict()
    assert d["value"] == pytest.approx(0.02) and d["limit"] == 0.01 and d["verdict"] == "not met"


def test_a_requirement_the_run_cannot_answer_is_an_error_not_a_crash():
    reqs = [Requirement(name="ok", expression="injection.perigee_alt_m >= 400 km"),
            Requirement(name="bad", expression="loads.max_indicator <= 1")]
    out = check_all(reqs, NS)
    assert [v["verdict"] for v in out] == ["met", "error"]
    assert "loads.max_indicator" in out[1]["message"]


def test_every_simulation_carries_its_requirements():
    """The 3-DoF summary of an example with requirements lists each of them, evaluated."""
    scn = engine.load_scenario(
        str(Path(__file__).resolve().parents[3] / "examples" / "small_launcher_montecarlo.json"))
    res = engine.simulate(scn)
    got = res.summary["requirements"]
    assert [v["name"] for v in got] == [r.name for r in scn.requirements]
    assert all(v["verdict"] in ("met", "not met") and v["value"] is not None for v in got)
