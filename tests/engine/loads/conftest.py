"""Loads fixtures: the bundled examples simulated once per session (interpreted, 3-DoF)."""

from __future__ import annotations

import pytest
from loads_examples import example

from engine.spec import scenario_from_dict


@pytest.fixture(scope="session")
def example_runs():
    """name -> (scenario, trajectory) for both examples with a loads section."""
    from engine.simulation.run import simulate

    out = {}
    for name in ("small_launcher_2stage.json", "boosted_3stage.json"):
        scn = scenario_from_dict(example(name))
        out[name] = (scn, simulate(scn))
    return out
