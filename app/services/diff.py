"""Structural diff of two JSON documents, addressed by scenario field paths."""

from __future__ import annotations

from typing import Any


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def json_diff(a: Any, b: Any, path: str = "") -> list[dict[str, Any]]:
    """Changes from ``a`` to ``b``: ``{path, op: added|removed|changed, a?, b?}``, in order."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[dict[str, Any]] = []
        for k in a:
            if k not in b:
                out.append({"path": _join(path, k), "op": "removed", "a": a[k]})
            else:
                out += json_diff(a[k], b[k], _join(path, k))
        out += [{"path": _join(path, k), "op": "added", "b": b[k]} for k in b if k not in a]
        return out
    if isinstance(a, list) and isinstance(b, list):
        out = []
        for i in range(max(len(a), len(b))):
            if i >= len(b):
                out.append({"path": _join(path, i), "op": "removed", "a": a[i]})
            elif i >= len(a):
                out.append({"path": _join(path, i), "op": "added", "b": b[i]})
            else:
                out += json_diff(a[i], b[i], _join(path, i))
        return out
    if a == b and type(a) is type(b):
        return []
    return [{"path": path, "op": "changed", "a": a, "b": b}]
