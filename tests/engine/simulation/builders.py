"""Small scenarios for reference cases, written as plain dicts."""

from __future__ import annotations

from engine.spec import Scenario, scenario_from_dict

G0 = 9.80665


def one_stage(*, thrust=1.0e5, isp=300.0, dry=1000.0, prop=4000.0, payload=0.0,
              planet=None, gravity="point", phases=None, rtol=1e-10, output_step=1.0,
              lat=0.0, azimuth=90.0) -> Scenario:
    """A single liquid stage (plus an optional payload) flying without aerodynamics."""
    elements = [{"name": "stage", "dry_mass_kg": dry, "propellant_mass_kg": prop,
                 "engines": [{"thrust_vac_N": thrust, "isp_vac_s": isp}]}]
    names = ["stage"]
    if payload:
        elements.append({"name": "payload", "kind": "payload", "dry_mass_kg": payload})
        names.append("payload")
    configs = [{"name": "all", "elements": names}]
    if payload:
        configs.append({"name": "payload", "elements": ["payload"]})
    data = {
        "name": "reference case",
        "environment": {"planet": planet or {}, "gravity": {"model": gravity}},
        "vehicle": {"elements": elements, "configurations": configs},
        "mission": {
            "launch_site": {"latitude_deg": lat, "longitude_deg": 0.0, "altitude_m": 0.0},
            "launch_azimuth_deg": azimuth,
            "phases": phases or [
                {"name": "burn", "configuration": "all", "burning": ["stage"],
                 "attitude": {"law": "vertical"},
                 "end": {"condition": {"kind": "burnout", "element": "stage"}}},
            ],
            "max_duration_s": 1.0e6,
        },
        "simulation": {"rtol": rtol, "output_step_s": output_step, "compiled": False},
    }
    return scenario_from_dict(data)


def coast(duration_s: float, gravity="point", rtol=1e-12, output_step=10.0) -> Scenario:
    """A passive payload coasting for a fixed time (start it with an explicit x0)."""
    data = {
        "name": "coast",
        "environment": {"gravity": {"model": gravity}},
        "vehicle": {"elements": [{"name": "sat", "kind": "payload", "dry_mass_kg": 100.0}],
                    "configurations": [{"name": "sat", "elements": ["sat"]}]},
        "mission": {
            "launch_site": {"latitude_deg": 0.0, "longitude_deg": 0.0},
            "launch_azimuth_deg": 90.0,
            "phases": [{"name": "coast", "configuration": "sat", "attitude": {"law": "coast"},
                        "end": {"condition": {"kind": "time", "value": duration_s}},
                        "max_duration_s": duration_s}],  # orbits, past the default hour
            "max_duration_s": duration_s + 10.0,
        },
        "simulation": {"rtol": rtol, "output_step_s": output_step, "max_step_s": 60.0,
                       "compiled": False},
    }
    return scenario_from_dict(data)
