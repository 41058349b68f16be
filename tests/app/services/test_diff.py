from __future__ import annotations

from app.services.diff import json_diff


def test_paths():
    a = {"v": {"e": [{"m": 1}, {"m": 2}]}, "gone": 1}
    b = {"v": {"e": [{"m": 1}, {"m": 3}, {"m": 4}]}, "new": True}
    assert json_diff(a, b) == [
        {"path": "v.e[1].m", "op": "changed", "a": 2, "b": 3},
        {"path": "v.e[2]", "op": "added", "b": {"m": 4}},
        {"path": "gone", "op": "removed", "a": 1},
        {"path": "new", "op": "added", "b": True},
    ]
    assert json_diff({"x": 1}, {"x": 1.0})[0]["op"] == "changed"
