"""Ascent engine: pure numerics for launcher trajectory and GNC analysis.

``import engine`` is cheap: the heavy entry points load on first use.
"""

from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "simulate": ("engine.simulation.run", "simulate"),
    "SimulationResult": ("engine.results", "SimulationResult"),
    "load_scenario": ("engine.spec", "load_scenario"),
    "Scenario": ("engine.spec", "Scenario"),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        return getattr(importlib.import_module(module), attr)
    raise AttributeError(f"module 'engine' has no attribute {name!r}")


__all__ = list(_LAZY) + ["__version__"]
