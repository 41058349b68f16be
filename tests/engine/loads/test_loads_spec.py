"""The loads section of the scenario: defaults, field paths of errors, cross-references."""

from __future__ import annotations

import copy

import pytest
from loads_examples import example

from engine.spec import ScenarioError, scenario_from_dict

BASE = example("small_launcher_2stage.json")


def _problems(change) -> list[str]:
    data = copy.deepcopy(BASE)
    change(data["loads"])
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    return [str(p) for p in err.value.problems]


def test_example_loads_section_validates_with_defaults():
    scn = scenario_from_dict(copy.deepcopy(BASE))
    kinds = [g.kind for g in scn.loads.gusts]
    assert kinds == ["nasa_discrete", "tuned_1cos", "von_karman"]
    assert scn.loads.times.max_q and scn.loads.times.staging
    assert scn.loads.combination.rule == "jsc_65829"


@pytest.mark.parametrize("change, expected", [
    (lambda L: L["structure"][0].update(element="nope"),
     "loads.structure[0].element: no element named 'nope'"),
    (lambda L: L.update(structure=[s for s in L["structure"] if s["element"] != "fairing"]),
     "loads.structure: no segment holds the dry mass of element 'fairing'"),
    (lambda L: L["tanks"][1].update(share=0.5), "loads.tanks: the tank shares of element"),
    (lambda L: L["thrust_points"].pop(), "loads.thrust_points: element 'stage1' needs exactly"),
    (lambda L: L["allowables"].update(radius_m=[1.0]),
     "loads.allowables.radius_m: must have 10 entries like station_m"),
    (lambda L: L["structure"][1].update(x_end_m=99.0), "loads.structure[1].x_end_m: beyond"),
    (lambda L: L["aero"].update(drag_fraction=[0.5, 0.2]), "loads.aero.drag_fraction: entries"),
])
def test_errors_name_the_field_path(change, expected):
    assert any(p.startswith(expected) for p in _problems(change))


def test_configuration_without_aero_distribution_is_an_error():
    problems = _problems(lambda L: L["aero"].update(components=[]))
    assert any(p.startswith("loads.aero: configuration 'lift-off'") for p in problems)
