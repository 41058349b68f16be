"""Launcher linearization and control analysis (reference 000 §4.1-4.2).

- ``PlantPoint`` (+ effect data) and ``Effects`` -> ``build_linear_model`` -> ``LinearModel``;
- ``AutopilotPoint`` -> ``analyze_point`` / ``analyze_points`` -> ``MarginsResult``;
- ``points_of_interest`` for the time grid;
- ``linearize(scenario)`` -> ``LinearizationResult``: the 6-DoF trajectory (``fly``), the
  points of interest at exact times over the gimballed burns (``poi_requests``,
  ``states_at``), their plant data (``PointBuilder``), analytic and Jacobian models (``JacobianLinearizer``), margins,
  frozen-point and LTV verification (``verify``).

Imports are lazy: ``import engine.linearization`` loads nothing heavy.
"""

from typing import Any

_LAZY = {
    "PlantPoint": "point", "BendingMode": "point", "SloshMass": "point", "TvcEngine": "point",
    "Actuator": "point", "AeroStation": "point",
    "Effects": "effects",
    "LinearModel": "linear_model", "Signal": "linear_model", "save_grid": "linear_model",
    "build_linear_model": "builder", "linearize_points": "builder",
    "AutopilotPoint": "autopilot", "AxisAutopilot": "autopilot", "AxisGains": "autopilot",
    "DiscreteFilter": "autopilot", "GainSchedule": "autopilot",
    "LoopSystem": "loop", "closed_loop": "loop", "open_loop": "loop",
    "loop_margins": "margins", "LoopMargins": "margins", "FrequencyResponse": "margins",
    "BendingMargin": "margins",
    "analyze_point": "analysis", "analyze_points": "analysis", "PointAnalysis": "analysis",
    "MarginsResult": "analysis",
    "points_of_interest": "poi",
    "Trajectory6": "trajectory", "fly": "trajectory", "states_at": "trajectory",
    "PointBuilder": "from_trajectory", "effects_for": "from_trajectory",
    "effects_at": "from_trajectory", "poi_requests": "from_trajectory",
    "autopilot_point": "from_trajectory",
    "JacobianLinearizer": "jacobian", "coordinate_map": "jacobian", "CoordinateMap": "jacobian",
    "frozen_point": "verify", "ltv_closed_loop": "verify", "FrozenPointResult": "verify",
    "LtvResult": "verify",
    "linearize": "run", "LinearizationResult": "run",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = list(_LAZY)
