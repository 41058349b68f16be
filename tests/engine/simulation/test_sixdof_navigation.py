"""Navigation in the 6-DoF loop: the INS fed by the simulated IMU increments."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def _scenario(duration_s: float, gyro: dict | None = None):
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = duration_s
    data["simulation"] = {"compiled": False}
    data["gnc"]["sensors"] = {"navigation": {"mode": "ins"},
                              "imu": {"gyro": gyro or {}}}
    data["gnc"]["guidance"] = {"phases": []}
    return scenario_from_dict(data)


def test_ins_with_perfect_sensors_tracks_truth_to_1_m():
    """Issue acceptance: with the IMU errors off, the strapdown INS (Savage 1998) fed with the
    exact attitude and velocity increments of every control period stays within 1 m of the
    true trajectory through the first-stage ascent and into the second-stage burn."""
    res = Simulator6(_scenario(200.0)).run()
    err = res.channel("nav_err_pos_m")
    assert res.time_s[-1] >= 199.0
    assert np.all(np.isfinite(err)) and err.max() < 1.0, err.max()
    assert res.channel("nav_err_vel_m_s").max() < 0.05


def test_gyro_bias_makes_the_attitude_error_grow_as_bias_times_time():
    """A constant gyro bias b integrates into an attitude error b t (Titterton & Weston,
    "Strapdown Inertial Navigation Technology", §12.3), here about the body pitch axis, and
    the autopilot, which senses the navigated attitude, flies the vehicle off by that much."""
    b = 2e-5
    res = Simulator6(_scenario(60.0, {"bias_rad_s": [0.0, b, 0.0]})).run()
    t = res.time_s
    err_y = np.radians(res.channel("nav_err_att_y_deg"))
    late = t > 20.0
    ratio = np.abs(err_y[late]) / (b * t[late])
    assert np.all(np.abs(ratio - 1) < 0.05), (ratio.min(), ratio.max())
