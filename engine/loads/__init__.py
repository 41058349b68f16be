"""Ascent structural loads: station axial, shear and bending loads on a simulated trajectory,
gust, buffet and thrust-oscillation cases, their combination (reference 002 eq. 3 or 4) and
load indicators against the allowables.

``import engine.loads`` is cheap; ``compute_loads`` loads its modules on first use.
"""

from typing import Any

_LAZY = {
    "compute_loads": ("engine.loads.run", "compute_loads"),
    "LoadsResult": ("engine.loads.result", "LoadsResult"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'engine.loads' has no attribute {name!r}")


__all__ = list(_LAZY)
