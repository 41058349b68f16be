"""Ascent engine: pure numerics for launcher trajectory and GNC analysis.

``import engine`` is cheap: the heavy entry points load on first use.
"""

from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "simulate": ("engine.simulation.run", "simulate"),
    "simulate6": ("engine.simulation.sixdof.run", "simulate6"),
    "Simulator6": ("engine.simulation.sixdof.run", "Simulator6"),
    "optimize": ("engine.optimization.run", "optimize"),
    "compute_loads": ("engine.loads.run", "compute_loads"),
    "linearize": ("engine.linearization.run", "linearize"),
    "LinearizationResult": ("engine.linearization.run", "LinearizationResult"),
    "LoadsResult": ("engine.loads.result", "LoadsResult"),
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
