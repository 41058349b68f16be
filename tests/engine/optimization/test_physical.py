"""Optimizer results must be physical: no drag-free flight in the air, an objective with its
unit, and violations ranked as the NLP measures them (issue 18, "optimizer results that are
physical"). The whole-flight checks of the bundled examples' optima live beside their fixtures
in ``test_optimize_examples``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from engine.optimization import air
from engine.optimization.problem import build_problem
from engine.optimization.solve import violations
from engine.optimization.targets import OBJECTIVES, objective_value
from engine.optimization.transcription.base import NLP, Block
from engine.spec import scenario_from_dict
from engine.spec.optimization import Optimization

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _small(mutate) -> dict:
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    mutate(data)
    return data


def test_an_upper_stage_without_aerodynamics_lit_in_the_air_is_an_error_with_its_paths():
    """The small launcher's stage 2 lights at stage-1 burnout, at about 67 km and 2.6 km/s,
    in the configuration 'upper'. Without an aerodynamic model it would fly drag-free through
    hundreds of pascals: q = rho V^2 / 2 > 250 Pa with the US 1976 density at 70 km, 8.28e-5
    kg/m^3 (NOAA-S/T 76-1562, Table 1; it is larger below) and V > 2.5 km/s. The optimizer
    refuses, naming the phase and the configuration by their paths, before any solve."""
    def strip(d):
        d["vehicle"]["configurations"][1].pop("aerodynamics")

    scn = scenario_from_dict(_small(strip))
    with pytest.raises(ValueError) as err:
        build_problem(scn)
    msg = str(err.value)
    assert "mission.phases[3] ('stage 2 early')" in msg
    assert "vehicle.configurations[1] ('upper')" in msg and "no aerodynamics" in msg
    q = float(msg.split("at q = ")[1].split(" Pa")[0])
    assert q > 250.0 > air.NO_AERO_Q_PA


def test_the_error_threshold_follows_a_larger_scenario_limit():
    """A scenario may accept more drag-free air than the default (its own limit); the error
    threshold is then its limit, never less than NO_AERO_Q_PA."""
    opt = Optimization.model_validate({"path": {"max_q_no_aero_Pa": 50.0}})
    assert air.error_threshold(opt) == 50.0
    assert air.error_threshold(Optimization()) == air.NO_AERO_Q_PA
    assert Optimization().path.max_q_no_aero_Pa == 1.0


def test_the_no_aero_limit_is_in_the_schema_with_its_unit():
    schema = Optimization.model_json_schema()
    field = schema["$defs"]["PathLimits"]["properties"]["max_q_no_aero_Pa"]
    assert field["unit"] == "Pa" and "no aerodynamics" in field["description"]


def test_the_objective_is_given_in_its_physical_unit():
    """quantity = sign * scale * f: the NLP minimizes -payload / (0.01 m0) for max_payload, so
    f = -0.9498 with m0 = 231,640 kg is a 2,200 kg payload."""
    opt = Optimization.model_validate({"objective": "max_payload", "payload_element": "p"})
    v = objective_value(opt, -0.9497634593, 0.01 * 231640.146)
    assert v == {"name": "max_payload", "quantity": "payload mass", "unit": "kg",
                 "value": pytest.approx(2200.0, abs=0.5)}
    assert objective_value(Optimization(objective="min_time"), 6.2, 100.0)["value"] == \
        pytest.approx(620.0)
    assert {u for _, u, _ in OBJECTIVES.values()} == {"kg", "s"}


def test_violations_are_ranked_on_the_nlps_scaled_values():
    """A terminal h.h of 4.5e21 m^4/s^2 off by 2.65e10 (6e-12 of itself, issue 18) against a
    collocation defect of 0.5 m scaled by a 10 km unit (5e-5): raw values rank h.h first,
    the NLP's scaling ranks the defect first. Both keep their physical value."""
    nlp = NLP(blocks=[Block("target.h2", 0, 1, np.array([4.5e21])),
                      Block("coast.collocation", 1, 3, np.array([1e4, 1e4]))])
    h2 = 4.5e21
    g = np.array([(h2 + 2.65e10) / 4.5e21, 0.5 / 1e4, 0.0])
    lbg = ubg = np.array([h2 / 4.5e21, 0.0, 0.0])
    raw_first = max(("target.h2", 2.65e10), ("coast.collocation", 0.5), key=lambda r: r[1])[0]
    out = violations(nlp, g, lbg, ubg)
    assert raw_first == "target.h2" and out[0]["name"] == "coast.collocation"
    assert out[0]["violation"] == pytest.approx(0.5) and out[0]["violation_scaled"] == \
        pytest.approx(5e-5)
    assert out[1]["violation"] == pytest.approx(2.65e10, rel=1e-3)
    assert out[1]["violation_scaled"] == pytest.approx(2.65e10 / 4.5e21, rel=1e-3)
