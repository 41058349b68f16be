"""Scenario validation: every problem is reported with its field path, never a traceback."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from pydantic import ValidationError

from engine.spec import ScenarioError, json_schema, load_scenario, scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture()
def data() -> dict:
    return json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())


def problems(d) -> list[str]:
    with pytest.raises(ScenarioError) as exc:
        scenario_from_dict(d)
    return [str(p) for p in exc.value.problems]


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.json")))
def test_examples_are_valid(name):
    scn = load_scenario(EXAMPLES / name)
    assert scn.mission.phases
    assert len(scn.content_hash()) == 64


def test_negative_isp_has_field_path(data):
    data["vehicle"]["elements"][1]["engines"][0]["isp_vac_s"] = -5
    assert "vehicle.elements[1].engines[0].isp_vac_s: must be >= 1" in problems(data)


def test_negative_mass(data):
    data["vehicle"]["elements"][0]["dry_mass_kg"] = -1
    assert "vehicle.elements[0].dry_mass_kg: must be >= 0" in problems(data)


def test_every_problem_is_listed(data):
    data["vehicle"]["elements"][0]["dry_mass_kg"] = -1
    data["vehicle"]["elements"][1]["engines"][0]["thrust_vac_N"] = "lots"
    del data["mission"]["launch_azimuth_deg"]
    got = problems(data)
    assert "vehicle.elements[0].dry_mass_kg: must be >= 0" in got
    assert any(p.startswith("vehicle.elements[1].engines[0].thrust_vac_N:") for p in got)
    assert "mission.launch_azimuth_deg: field required" in got


def test_phase_naming_missing_element(data):
    data["mission"]["phases"][0]["burning"] = ["stage9"]
    got = problems(data)
    assert any(p.startswith("mission.phases[0].burning[0]:") and "stage9" in p for p in got)


def test_configuration_naming_missing_element(data):
    data["vehicle"]["configurations"][0]["elements"].append("booster")
    j = len(data["vehicle"]["configurations"][0]["elements"]) - 1
    got = problems(data)
    assert any(p.startswith(f"vehicle.configurations[0].elements[{j}]:") for p in got)


def test_phase_naming_missing_configuration(data):
    data["mission"]["phases"][2]["configuration"] = "nope"
    assert any(p.startswith("mission.phases[2].configuration:") for p in problems(data))


def test_drop_must_match_next_configuration(data):
    data["mission"]["phases"][2]["event"]["drop"] = []
    assert any(p.startswith("mission.phases[3].configuration:") for p in problems(data))


def test_wrong_type_and_unknown_field(data):
    data["mission"]["launch_site"]["latitude_deg"] = "north"
    data["vehicle"]["elements"][0]["colour"] = "white"
    got = problems(data)
    assert any(p.startswith("mission.launch_site.latitude_deg:") for p in got)
    assert "vehicle.elements[0].colour: unknown field" in got


def test_burnout_of_unattached_element(data):
    data["mission"]["phases"][5]["end"]["condition"] = {"kind": "burnout", "element": "stage1"}
    assert any(p.startswith("mission.phases[5].end.condition.element:") for p in problems(data))


def test_not_an_object():
    assert problems([1, 2]) == ["a scenario must be a JSON/YAML object"]


def test_bad_json_file(tmp_path):
    f = tmp_path / "bad.json"
    f.write_text("{ not json")
    with pytest.raises(ScenarioError) as exc:
        load_scenario(f)
    assert "cannot parse JSON" in str(exc.value)


def test_yaml_round_trip(tmp_path, data):
    import yaml

    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(data))
    assert load_scenario(f) == scenario_from_dict(copy.deepcopy(data))


def test_frozen(data):
    scn = scenario_from_dict(data)
    with pytest.raises(ValidationError):
        scn.name = "other"  # type: ignore[misc]


def _numeric_fields(schema: dict, defs: dict, path: str = ""):
    props = schema.get("properties", {})
    for name, prop in props.items():
        yield from _walk(prop, defs, f"{path}.{name}")


def _walk(prop: dict, defs: dict, path: str):
    if "$ref" in prop:
        yield from _numeric_fields(defs[prop["$ref"].split("/")[-1]], defs, path)
        return
    for key in ("anyOf", "oneOf", "allOf"):
        for sub in prop.get(key, []):
            yield from _walk({**sub, **{k: v for k, v in prop.items() if k not in (key,)}}, defs, path)
    typ = prop.get("type")
    items = prop.get("items", {})
    if typ in ("number", "integer") or (typ == "array" and items.get("type") in ("number",)):
        yield path, prop
    if typ == "array" and "$ref" in items:
        yield from _walk(items, defs, path + "[]")


def test_schema_numbers_carry_unit_and_description():
    schema = json_schema()
    defs = schema["$defs"]
    seen = 0
    for path, prop in _numeric_fields(schema, defs):
        seen += 1
        if path.endswith((".count", ".schema_version")):
            continue
        assert "unit" in prop, f"{path} has no unit"
        assert prop.get("description"), f"{path} has no description"
    assert seen > 40
