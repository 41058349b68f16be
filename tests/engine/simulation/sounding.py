"""A small solid sounding rocket, written as a plain dict (6-DoF stepping tests)."""

from __future__ import annotations

import numpy as np

from engine.spec import Scenario, scenario_from_dict

G0 = 9.80665
ISP_S = 230.0
TIME_S = [0.0, 0.047, 0.273, 2.254, 2.4235]  # corners off the 0.01 s grid
THRUST_N = [2500.0, 3300.0, 2900.0, 2400.0, 0.0]
MASS_KG = 14.0


def table_impulse(t_to: float | None = None) -> float:
    """Vacuum impulse of the thrust table from ignition to t_to (N s): the trapezoid over its
    points up to t_to, which is the exact integral of the piecewise-linear table."""
    t_to = TIME_S[-1] if t_to is None else min(t_to, TIME_S[-1])
    ts = [t for t in TIME_S if t < t_to] + [t_to]
    return float(np.trapezoid(np.interp(ts, TIME_S, THRUST_N), ts))


def sounding_rocket(aero: bool = True) -> Scenario:
    """14 kg at lift-off, its propellant exactly the table's impulse over Isp g0, flown
    vertically with its inertial attitude held (no gimbal), then coasting to apogee."""
    prop = table_impulse() / (ISP_S * G0)
    elements = [
        {"name": "motor", "dry_mass_kg": MASS_KG - prop - 4.0, "propellant_mass_kg": prop,
         "solid_motor": {"time_s": TIME_S, "thrust_vac_N": THRUST_N, "isp_vac_s": ISP_S},
         "length_m": 1.6, "diameter_m": 0.1,
         "mass_properties": {"dry_cg_m": 1.5, "dry_ixx_kg_m2": 0.009, "dry_iyy_kg_m2": 1.5,
                             "propellant": {"kind": "solid", "top_m": 0.7, "bottom_m": 2.1,
                                            "outer_radius_m": 0.045, "bore_radius_m": 0.015}}},
        {"name": "payload", "kind": "payload", "dry_mass_kg": 4.0, "length_m": 0.6,
         "diameter_m": 0.1,
         "mass_properties": {"dry_cg_m": 0.35, "dry_ixx_kg_m2": 0.005, "dry_iyy_kg_m2": 0.12}}]
    aero_models = [{"name": "body", "reference_area_m2": 0.00785, "reference_length_m": 2.2,
                    "slope": {"mach": [0.0, 0.8, 1.2, 3.0], "ca": [0.35, 0.4, 0.6, 0.45],
                              "cn_alpha_per_rad": [8.0, 8.0, 8.0, 8.0],
                              "x_cp_m": [1.7, 1.7, 1.7, 1.7]}}]
    data = {
        "name": "solid sounding rocket",
        "environment": {"gravity": {"model": "j2"}, "atmosphere": {"model": "us76"}},
        "vehicle": {"elements": elements, "aerodynamics": aero_models if aero else [],
                    "configurations": [{"name": "all", "elements": ["motor", "payload"],
                                        "aerodynamics": "body" if aero else None}]},
        "mission": {
            "launch_site": {"latitude_deg": 69.29, "longitude_deg": 16.02, "altitude_m": 0.0},
            "launch_azimuth_deg": 0.0,
            "phases": [
                {"name": "burn", "configuration": "all", "burning": ["motor"],
                 "attitude": {"law": "vertical"},
                 "end": {"condition": {"kind": "burnout", "element": "motor"}}},
                {"name": "coast", "configuration": "all", "attitude": {"law": "gravity_turn"},
                 "end": {"condition": {"kind": "apoapsis"}, "backup_time_s": 200.0}}],
            "max_duration_s": 300.0,
        },
        "gnc": {"rcs": {"torque_max_Nm": 0.0}},  # fin-stabilized, uncontrolled
        "simulation": {"rtol": 1e-10, "output_step_s": 0.1, "compiled": False},
    }
    return scenario_from_dict(data)
