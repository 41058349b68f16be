"""The small example as data, for the scenario-schema tests."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture()
def data() -> dict:
    return json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
