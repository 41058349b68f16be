"""Small 6-DoF scenarios for the dynamics-block tests."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example(name: str = "small_launcher_2stage.json") -> dict:
    return json.loads((EXAMPLES / name).read_text())


def twin_engine_stage(thrust_N: float = 2.0e5, first_moment: float = 40.0, arm: float = 0.5,
                      wn: float = 3000.0, tank: dict | None = None) -> dict:
    """One stage, two gimballed engines with a roll arm, no aerodynamics (a vacuum test rig)."""
    eng = {"name": "engine", "count": 2, "thrust_vac_N": thrust_N / 2, "isp_vac_s": 300.0,
           "gimbal": {"hinge_m": 9.0, "engine_mass_kg": 80.0, "first_moment_kg_m": first_moment,
                      "inertia_kg_m2": 10.0, "roll_arm_m": arm, "max_deflection_deg": 10.0}}
    stage = {"name": "stage", "dry_mass_kg": 2000.0, "propellant_mass_kg": 8000.0,
             "engines": [eng], "length_m": 10.0, "diameter_m": 1.5,
             "mass_properties": {"dry_cg_m": 6.0, "dry_ixx_kg_m2": 600.0,
                                 "dry_iyy_kg_m2": 15000.0,
                                 "propellant": tank or {"kind": "liquid", "top_m": 1.0,
                                                        "bottom_m": 8.0, "radius_m": 0.7}}}
    return {
        "name": "rig", "vehicle": {"elements": [stage], "configurations": [
            {"name": "stage", "elements": ["stage"]}]},
        "mission": {"launch_site": {"latitude_deg": 0.0, "longitude_deg": 0.0, "altitude_m": 0},
                    "launch_azimuth_deg": 90.0,
                    "phases": [{"name": "burn", "configuration": "stage", "burning": ["stage"],
                                "attitude": {"law": "vertical"},
                                "end": {"condition": {"kind": "time", "value": 30.0}}}]},
        "gnc": {"actuator": {"natural_frequency_rad_s": wn, "damping": 0.7,
                             "rate_limit_deg_s": 1.0e5},
                "sixdof": {"blocks": {"jet_damping": False, "inertia_rate": False}}},
    }


def with_(data: dict, **sections) -> dict:
    out = copy.deepcopy(data)
    out.update(sections)
    return out


def rk4(f, t0: float, x0: np.ndarray, h: float, n: int, u=None):
    """Classical RK4 of xdot = f(t, x, u(t)); returns times and states."""
    x, t = np.array(x0, dtype=float), t0
    ts, xs = [t], [x.copy()]
    for _ in range(n):
        uu = (lambda s: u(s)) if u is not None else (lambda s: None)
        k1 = f(t, x, uu(t))
        k2 = f(t + h / 2, x + h / 2 * k1, uu(t + h / 2))
        k3 = f(t + h / 2, x + h / 2 * k2, uu(t + h / 2))
        k4 = f(t + h, x + h * k3, uu(t + h))
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
        ts.append(t)
        xs.append(x.copy())
    return np.array(ts), np.array(xs)
