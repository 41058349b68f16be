"""Analytic plants for the robust-analysis tests: a launcher at maximum dynamic pressure
(aerodynamically unstable: the centre of pressure 4 m ahead of the CG), as a family of
loops in a few of its coefficients."""

from __future__ import annotations

import json
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from engine.linearization import (
    Actuator,
    AutopilotPoint,
    AxisAutopilot,
    AxisGains,
    BendingMode,
    Effects,
    PlantPoint,
    build_linear_model,
)
from engine.robust.margins import loops_of

POINT = PlantPoint(time_s=50.0, mass_kg=20000.0, pitch_inertia_kg_m2=1.5e5,
                   yaw_inertia_kg_m2=1.5e5, cg_station_m=10.0, thrust_n=3.0e5,
                   hinge_station_m=17.0, dynamic_pressure_pa=3.0e4, speed_m_s=400.0,
                   reference_area_m2=1.13, cn_alpha_per_rad=2.5, cp_station_m=6.0,
                   sensor_station_m=12.0, actuator=Actuator(60.0, 0.7),
                   bending=(BendingMode(40.0, 0.01, 500.0, (0.0, 10.0, 20.0), (1.0, -0.5, 1.0),
                                        (-0.1, 0.05, -0.2)),))
GAINS = AxisGains(kp=2.0, kd=0.6)


def autopilot(k: float = 1.0, kp: float = GAINS.kp) -> AutopilotPoint:
    return AutopilotPoint(0.01, AxisAutopilot(AxisGains(k * kp, k * GAINS.kd)))


def rigid_loops(thetas: np.ndarray) -> list:
    """theta = [C_N_alpha]: the rigid model of equations (1)-(9), PD autopilot at 100 Hz."""
    pairs = [(build_linear_model(replace(POINT, cn_alpha_per_rad=float(t[0])),
                                 Effects(aero_damping=False)), autopilot()) for t in thetas]
    return loops_of(pairs)


def gain_loops(thetas: np.ndarray) -> list:
    """theta = [k]: the autopilot's gains all scaled by k (the loop scaled by k)."""
    m = build_linear_model(POINT, Effects(actuator=True))
    return loops_of([(m, autopilot(float(t[0]))) for t in thetas])


FLEX = Effects(actuator=True, bending=True, sensor=True)


def flexible_loops(thetas: np.ndarray) -> list:
    """theta = [C_N_alpha, x_cp (m), actuator omega_n (rad/s), bending omega (rad/s), kp]."""
    out = []
    for c, x, wn, wb, kp in thetas:
        mode = replace(POINT.bending[0], frequency_rad_s=float(wb))
        pt = replace(POINT, cn_alpha_per_rad=float(c), cp_station_m=float(x),
                     actuator=Actuator(float(wn), 0.7), bending=(mode,))
        out.append((build_linear_model(pt, FLEX), autopilot(kp=float(kp))))
    return loops_of(out)


EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def short_example(duration_s: float = 40.0) -> dict:
    """The two-stage example cut after 40 s of powered flight, interpreted CasADi."""
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = duration_s
    data["simulation"] = {"compiled": False}
    return data


@lru_cache(maxsize=1)
def short_trajectory():
    from engine.linearization.trajectory import fly
    from engine.spec import scenario_from_dict

    return fly(scenario_from_dict(short_example()))


def delay_loops(thetas: np.ndarray) -> list:
    """theta = [C_N_alpha, latency delay_s (s)]: the rigid model with its actuator, PD at
    100 Hz, the latency as ``gnc.autopilot.delay_s`` gives it (``autopilot_point``)."""
    out = []
    for c, tau in thetas:
        m = build_linear_model(replace(POINT, cn_alpha_per_rad=float(c)), Effects(actuator=True))
        out.append((m, replace(autopilot(), delay_s=float(tau))))
    return loops_of(out)
