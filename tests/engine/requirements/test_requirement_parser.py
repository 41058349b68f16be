"""The requirement language: safe parsing, clear errors, units, margins."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from engine.requirements import RequirementSyntaxError, parse
from engine.requirements.evaluate import (
    Namespace,
    RequirementError,
    evaluate_expression,
    flatten_summary,
)
from engine.spec import ScenarioError, scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def ns() -> Namespace:
    t = np.linspace(0.0, 100.0, 101)
    q = 41582.0 * np.exp(-((t - 60.0) / 20.0) ** 2)
    summary = {
        "injection": {"perigee_alt_m": 495e3, "apogee_alt_m": 525.5e3, "inclination_deg": 97.43,
                      "orbit_closed": True},
        "guidance_margin_s": 1.5,
        "propellant_remaining_kg": {"kick stage": 33.6},
        "events": [{"name": "stage 1 separation", "time_s": 131.6}],
        "status": "completed",
    }
    return Namespace(flatten_summary(summary), {"time_s": t, "q_Pa": q, "alt_m": 100.0 * t},
                     {"time_s": "s", "q_Pa": "Pa", "alt_m": "m"})


@pytest.mark.parametrize("text, fragment", [
    ("__import__('os').system('x') < 1", "names starting with '_'"),
    ("injection.__class__ < 1", "names starting with '_'"),
    ("abs(guidance_margin_s).real < 1", "attribute access is not allowed"),
    ("(guidance_margin_s).__class__ < 1", "attribute access is not allowed"),
    ("eval(guidance_margin_s) < 1", "unknown function 'eval'"),
    ("'a' < 1", "unexpected character"),
    ("guidance_margin_s == 1", "equality of real numbers"),
    ("guidance_margin_s + 1", "must compare"),
    ("max(q) <= 45 furlong", "unknown unit"),
    ("max(q) <= 45 kPa 3", "unexpected text after the requirement"),
    ("1 < x < 2 < 3", "at most a range"),
    ("1 < x > 2", "a range must be"),
    ("max(q + 1) < 3", "takes a channel name"),
    ("x" * 501 + " < 1", "expression too long"),
    ("(" * 30 + "x" + ")" * 30 + " < 1", "nested too deeply"),
    ("1 +" * 120 + " 1 < 2", "more than 200 tokens"),
    ("max(q) <= 1e999", "'1e999' at character 11 is out of range (not a finite number)"),
    ("max(q) <= 1e306 kPa", "1e306 kPa is out of range"),
])
def test_parser_rejects_with_a_clear_message(text, fragment):
    with pytest.raises(RequirementSyntaxError) as err:
        parse(text)
    assert fragment in str(err.value)


def test_unknown_names_are_reported_by_name():
    with pytest.raises(RequirementError, match="unknown name 'injection.perigee'") as err:
        evaluate_expression("injection.perigee < 1", ns())
    assert "injection.perigee_alt_m" in str(err.value)  # a hint of what is known
    with pytest.raises(RequirementError, match="unknown channel 'nope'"):
        evaluate_expression("max(nope) < 1", ns())
    with pytest.raises(RequirementError, match="is a time series; use max"):
        evaluate_expression("q < 1", ns())


def test_units_convert_and_margins_are_in_the_written_unit():
    v = evaluate_expression("max(q) <= 45 kPa", ns())
    assert v.passed and v.unit == "kPa"
    assert v.margin == pytest.approx(45.0 - 41.582, abs=1e-9)
    v = evaluate_expression("max(q_Pa) <= 40000", ns())  # bare number: the unit of q (Pa)
    assert not v.passed and v.unit == "Pa" and v.margin == pytest.approx(40000 - 41582.0)
    v = evaluate_expression("abs(injection.inclination_deg - 97.4) < 0.05", ns())
    assert v.passed and v.unit == "deg" and v.margin == pytest.approx(0.05 - 0.03, abs=1e-12)
    v = evaluate_expression("480 km <= injection.perigee_alt_m <= 520 km", ns())
    assert v.passed and v.unit == "km" and v.margin == pytest.approx(15.0)
    v = evaluate_expression("guidance_margin_s >= 1", ns())
    assert v.passed and v.unit == "s" and v.margin == pytest.approx(0.5)
    v = evaluate_expression("events.stage_1_separation.time_s > 2 min", ns())
    assert v.passed and v.unit == "min" and v.margin == pytest.approx(131.6 / 60 - 2)
    v = evaluate_expression("propellant_remaining_kg.kick_stage >= 0.03 t", ns())
    assert v.passed and v.margin == pytest.approx(0.0036)
    v = evaluate_expression("-max(q) > -50 kPa", ns())
    assert v.passed and v.margin == pytest.approx(50 - 41.582)
    v = evaluate_expression("min(injection.perigee_alt_m, injection.apogee_alt_m) >= 495 km", ns())
    assert v.passed and v.margin == pytest.approx(0.0, abs=1e-9)
    v = evaluate_expression("injection.orbit_closed >= 1", ns())
    assert v.passed and v.unit == ""


def test_mixed_units_are_errors():
    with pytest.raises(RequirementError, match="cannot compare pressure"):
        evaluate_expression("max(q) <= 45 km", ns())
    with pytest.raises(RequirementError, match="cannot subtract"):
        evaluate_expression("injection.perigee_alt_m - 3 s > 0", ns())
    with pytest.raises(RequirementError, match="cannot multiply"):
        evaluate_expression("injection.perigee_alt_m * max(q) > 0", ns())


def test_nan_fails_with_nan_margin():
    n = ns()
    n.scalars["injection.perigee_alt_m"] = float("nan")
    v = evaluate_expression("injection.perigee_alt_m >= 100 km", n)
    assert not v.passed and np.isnan(v.margin)


def test_scenario_rejects_bad_expressions_at_the_field():
    data = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())
    bad = copy.deepcopy(data)
    bad["requirements"][1]["expression"] = "__import__('os') < 1"
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(bad)
    assert any(p.path == "requirements[1].expression" and "'_'" in p.message
               for p in err.value.problems)
    dup = copy.deepcopy(data)
    dup["requirements"][1]["name"] = dup["requirements"][0]["name"]
    with pytest.raises(ScenarioError, match=r"requirements\[1\].name: duplicate"):
        scenario_from_dict(dup)
