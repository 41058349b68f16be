"""Short 6-DoF trajectories of the two-stage example for the linearization tests (40 s of
powered, controlled flight, interpreted CasADi functions)."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"
RIGID_BLOCKS = {"slosh": False, "bending": False, "tail_wags_dog": False,
                "inertia_rate": False, "actuator": False, "rate_alpha": False}


def short_example(duration_s: float = 40.0, blocks: dict | None = None) -> dict:
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = duration_s
    data["simulation"] = {"compiled": False}
    if blocks is not None:
        data["gnc"] = {"sixdof": {"blocks": blocks}}
    return data


@lru_cache(maxsize=4)
def trajectory(rigid: bool = False):
    from engine.linearization.trajectory import fly

    return fly(scenario_from_dict(short_example(blocks=RIGID_BLOCKS if rigid else None)))
