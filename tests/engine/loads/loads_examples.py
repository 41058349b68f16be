"""The bundled examples as scenario data for the loads tests (interpreted step functions)."""

from __future__ import annotations

import json
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example(name: str) -> dict:
    data = json.loads((EXAMPLES / name).read_text())
    data["simulation"] = {**data.get("simulation", {}), "compiled": False}
    return data
