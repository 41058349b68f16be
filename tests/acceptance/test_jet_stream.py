"""The small example reaches its orbit through a jet stream peaking at 20 m/s (issue "Whole
missions right", item 6), flown whole in 3-DoF (head, tail and cross wind) and in 6-DoF (head
wind), within the example's own requirements and with an audit free of errors.

The jet stream: a triangular profile, calm at the ground, 20 m/s at 11 km (the tropopause,
where the subtropical and polar jets sit), calm again from 22 km. The example's first stage
flies a gravity turn. Steered onto the air-relative velocity, that turn amplified the wind's
tilt of the velocity at low speed (a perturbation of the flight-path angle grows at the rate
g sin(gamma)/V, about 0.1 /s at 100 m/s): the stage-1 burnout pitch moved from 29.3 deg to
10.0 deg in the head wind and 57.7 deg in the tail wind, and the PEG-guided second stage could
not recover (perigee -1,900 km; impact at 687 s; the cross wind 96.1 deg of inclination against
97.4). Flown on its calm-air program (``engine.simulation.program``), as a launcher flies its
atmospheric phase, the burnout flight-path angle stays within 0.2 deg of the calm flight's
(measured 0.01-0.11 deg), which is what this module checks besides the requirements.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import engine
from engine.audit import audit_flight
from engine.requirements import evaluate_all

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "small_launcher_2stage.json"
JET = {"altitude_m": [0.0, 11000.0, 22000.0], "speed_m_s": [0.0, 20.0, 0.0]}
# the direction the wind blows from, relative to the launch azimuth
WINDS = {"head": 0.0, "tail": 180.0, "cross": 90.0}


def _with_wind(scn, relative_deg: float):
    data = scn.model_dump(mode="json")
    frm = (scn.mission.launch_azimuth_deg + relative_deg) % 360.0
    data["environment"]["wind"] = dict(JET, direction_deg=[frm] * 3)
    return engine.Scenario.model_validate(data)


@pytest.fixture(scope="module")
def calm():
    scn = engine.load_scenario(str(EXAMPLE))
    return scn, engine.simulate(scn)


def _burnout_fpa_deg(res) -> float:
    rows = np.nonzero(res.phase_index == 2)[0]  # the gravity turn, to stage-1 burnout
    return float(res.channel("flight_path_angle_I_deg")[rows[-1]])


def _check(scn, res) -> None:
    assert res.summary["status"] == "completed"
    failed = [(v.name, v.values) for v in evaluate_all(scn.requirements, res) if not v.passed]
    assert not failed, failed
    errors = [(f.code, f.message) for f in audit_flight(res) if f.severity == "error"]
    assert not errors, errors


@pytest.fixture(scope="module")
def flights(calm):
    """The 3-DoF flight through each wind (flown on first use)."""
    cache: dict = {}

    def get(wind: str):
        if wind not in cache:
            scn = _with_wind(calm[0], WINDS[wind])
            cache[wind] = (scn, engine.simulate(scn))
        return cache[wind]

    return get


@pytest.mark.parametrize("wind", list(WINDS))
def test_3dof_reaches_orbit_through_the_jet_stream(calm, flights, wind):
    scn, res = flights(wind)
    res0 = calm[1]
    assert res.stats["calm_air_program"] == ["gravity turn"]
    assert res0.stats["calm_air_program"] == []  # without wind, the law as written
    _check(scn, res)
    assert abs(_burnout_fpa_deg(res) - _burnout_fpa_deg(res0)) < 0.2


@pytest.mark.parametrize("wind", ["head", "tail"])
def test_the_wind_shows_as_angle_of_attack(calm, flights, wind):
    """On its program the vehicle keeps the calm flight's attitude, and the wind shows as angle
    of attack: at the jet's core the angle between the axis and the air-relative velocity of
    the wind triangle v_air = v_E - w (from the flight-path angle and speed over the ground,
    the wind in the trajectory plane). The program is stable where the velocity-following turn
    was not: the velocity, lifted 0.8 deg off the axis in the jet, relaxes back toward the
    thrust at about F/(m V) (0.04 /s), so the burnout flight-path angle is the calm one."""
    scn, res = flights(wind)
    k = int(np.argmin(np.abs(res.channel("alt_m") - 11000.0)))
    k0 = int(np.argmin(np.abs(calm[1].time_s - res.time_s[k])))
    assert res.channel("pitch_deg")[k] == pytest.approx(calm[1].channel("pitch_deg")[k0],
                                                       abs=1e-3)
    gamma = np.radians(res.channel("flight_path_angle_deg")[k])
    v = res.channel("speed_E_m_s")[k]
    w = 20.0 if wind == "head" else -20.0  # air moving back along the track: a head wind
    gamma_air = np.degrees(np.arctan2(v * np.sin(gamma), v * np.cos(gamma) + w))
    # the axis's pitch is in the launch frame, 0.1 deg off the local horizon here
    expected = abs(res.channel("pitch_deg")[k] - gamma_air)
    assert expected > 0.5  # 1.2 deg in either wind
    assert res.channel("alpha_deg")[k] == pytest.approx(expected, abs=0.15)


def test_6dof_reaches_orbit_through_the_head_wind(calm):
    """The 6-DoF flies the tables of its 3-DoF run, which flew the calm-air program."""
    scn = _with_wind(calm[0], WINDS["head"])
    res = engine.simulate6(scn)
    _check(scn, res)
    assert res.summary["guidance_margin_s"] >= 2.0
