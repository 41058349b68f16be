"""Finite numbers only, and a sane largest magnitude per physical unit, with field paths."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from engine.spec import json_schema, load_scenario
from engine.spec.base import MAX_MAGNITUDE
from support.scenarios import problems_of

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nonfinite_numbers_are_refused_at_their_path(data, bad):
    """NaN and infinity passed validation (a job on one failed with a step size underflow)."""
    data["vehicle"]["elements"][1]["engines"][0]["thrust_vac_N"] = bad
    data["mission"]["launch_site"]["latitude_deg"] = bad
    assert sorted(problems_of(data)) == [
        "mission.launch_site.latitude_deg: must be a finite number",
        "vehicle.elements[1].engines[0].thrust_vac_N: must be a finite number"]


@pytest.mark.parametrize("field, value, message", [
    ("dry_mass_kg", 1e308, "must be at most 1e+08 kg in magnitude"),
    ("propellant_mass_kg", 2e8, "must be at most 1e+08 kg in magnitude"),
])
def test_masses_are_bounded(data, field, value, message):
    """A dry mass of 1e308 kg "succeeded"; the heaviest flown stack is about 5e6 kg."""
    data["vehicle"]["elements"][0][field] = value
    assert problems_of(data) == [f"vehicle.elements[0].{field}: {message}"]


def test_thrust_isp_and_durations_are_bounded(data):
    """An Isp of 1e308 s failed with a bare ZeroDivisionError; 1e4 s is past any rocket."""
    eng = data["vehicle"]["elements"][1]["engines"][0]
    eng["isp_vac_s"] = 1e308
    assert problems_of(data) == [
        "vehicle.elements[1].engines[0].isp_vac_s: must be at most 10000 s in magnitude"]
    eng["isp_vac_s"] = 340.0
    eng["thrust_vac_N"] = 1e10
    assert problems_of(data) == [
        "vehicle.elements[1].engines[0].thrust_vac_N: must be at most 1e+09 N in magnitude"]
    eng["thrust_vac_N"] = 1e5
    data["mission"]["max_duration_s"] = 1e308
    assert problems_of(data) == ["mission.max_duration_s: must be at most 1e+06 s in magnitude"]


def test_the_schema_states_the_bounds():
    defs = json_schema()["$defs"]
    assert defs["Element"]["properties"]["dry_mass_kg"]["maximum"] == MAX_MAGNITUDE["kg"]
    assert defs["Element"]["properties"]["dry_mass_kg"]["minimum"] == 0  # its own ge=0 stays
    assert defs["Engine"]["properties"]["isp_vac_s"]["maximum"] == 1e4
    items = defs["SolidMotor"]["properties"]["thrust_vac_N"]["items"]
    assert items["maximum"] == MAX_MAGNITUDE["N"] and items["minimum"] == -MAX_MAGNITUDE["N"]


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.json")))
def test_examples_stay_within_the_bounds(name):
    load_scenario(EXAMPLES / name)
