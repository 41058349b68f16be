"""IMU error model: pulse quantisation (reference 001, sec. 5), error terms, lever arm, spec."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.spatial.transform import Rotation

from engine.gnc.navigation import AscentProfile, ImuModel, PulseQuantiser, ascent_truth
from engine.gnc.navigation.imu import lever_arm_dv_B
from engine.spec.sensors import Imu, Sensors


def test_quantiser_carries_residual_and_stays_within_one_pulse():
    """Reference 001 sec. 5: increments leave the IMU as whole pulse counts with the fraction
    kept, so the quantisation error is less than one pulse and does not accumulate.
    Independent closed form: with the residual carried, the accumulated output equals the
    accumulated input rounded to whole pulses, w * rint(S_k / w)."""
    rng = np.random.default_rng(3)
    w = 1e-4
    x = rng.normal(2e-4, 3e-4, size=(20000, 3))  # a few counts per period, both signs
    q = PulseQuantiser(w)
    out = np.array([q(xi) for xi in x])
    s_in, s_out = np.cumsum(x, axis=0), np.cumsum(out, axis=0)
    assert np.max(np.abs(s_out - s_in)) <= w  # one pulse (rounding gives half a pulse)
    assert np.max(np.abs(s_out - s_in)) <= 0.5 * w * (1 + 1e-6)
    np.testing.assert_allclose(s_out, w * np.rint(s_in / w), atol=1e-9 * w * len(x))
    counts = out / w
    np.testing.assert_allclose(counts, np.rint(counts), atol=1e-6)  # whole counts
    # without the carry, the accumulated error is a random walk far beyond one pulse
    naive = np.cumsum(w * np.rint(x / w), axis=0)
    assert np.max(np.abs(naive - s_in)) > 5 * w


def test_quantised_angle_over_the_ascent_never_exceeds_one_pulse():
    """The accumulated quantised angle of the IMU along an ascent stays within one pulse of
    the true accumulated angle at every period (reference 001 sec. 5)."""
    truth = ascent_truth(AscentProfile(duration_s=60.0, rate_hz=100.0))
    pulse = 2.0e-5  # rad per count: ~0.05 deg/s per count at 100 Hz, coarse on purpose
    imu = ImuModel(Imu.model_validate({"gyro": {"pulse_rad": pulse},
                                       "accel": {"pulse_m_s": 0.01}}), np.random.default_rng(0))
    out = np.array([imu.measure(a, v, 0.01)[0] for a, v in zip(truth.dtheta_B, truth.dv_B, strict=True)])
    err = np.cumsum(out, axis=0) - np.cumsum(truth.dtheta_B, axis=0)
    assert np.max(np.abs(err)) <= pulse
    assert np.max(np.abs(err)) > 0.3 * pulse  # quantisation is really active


def test_bias_noise_scale_factor_and_misalignment():
    """Sample statistics against the error model: mean rate error = bias, its standard
    deviation = ARW / sqrt(dt) (white noise); scale factor and misalignment against scipy's
    rotation of the vector by -mu (first order in the small angles, Titterton & Weston 2004,
    sec. 8.4)."""
    dt, n = 0.01, 40000
    spec = Imu.model_validate({"gyro": {"bias_rad_s": [1e-4, -2e-4, 3e-4],
                                        "angle_random_walk_rad_sqrt_s": 1e-4}})
    imu = ImuModel(spec, np.random.default_rng(7))
    zero = np.zeros(3)
    err = np.array([imu.measure(zero, zero, dt)[0] for _ in range(n)]) / dt
    sigma = 1e-4 / np.sqrt(dt)
    np.testing.assert_allclose(err.mean(axis=0), [1e-4, -2e-4, 3e-4], atol=4 * sigma / np.sqrt(n))
    np.testing.assert_allclose(err.std(axis=0), sigma, rtol=0.03)

    mis_deg = [0.05, -0.03, 0.08]
    spec = Imu.model_validate({"accel": {"scale_factor_ppm": [500, -300, 1000],
                                         "misalignment_deg": mis_deg}})
    x = np.array([30.0, -2.0, 5.0])
    _, y = ImuModel(spec, np.random.default_rng(0)).measure(zero, x, dt)
    rotated = Rotation.from_rotvec(-np.radians(mis_deg)).as_matrix() @ x
    expected = (1 + 1e-6 * np.array([500, -300, 1000])) * rotated
    np.testing.assert_allclose(y, expected, atol=np.max(np.radians(mis_deg)) ** 2 * 30)
    assert np.max(np.abs(y - x)) > 1e-3  # the errors are really applied


def test_lever_arm_centripetal_specific_force():
    """Rigid rotation at a constant rate omega about z: an IMU at r on body x senses the
    centripetal specific force -omega^2 r along x (analytic); omegadot adds the tangential
    omegadot * r along y."""
    dt, w, r = 0.01, 0.3, 2.5
    dv = lever_arm_dv_B([0.0, 0.0, w], None, np.array([r, 0.0, 0.0]), dt)
    np.testing.assert_allclose(dv, [-w * w * r * dt, 0.0, 0.0], atol=1e-15)
    dv = lever_arm_dv_B([0.0, 0.0, 0.0], [0.0, 0.0, 0.5], np.array([r, 0.0, 0.0]), dt)
    np.testing.assert_allclose(dv, [0.0, 0.5 * r * dt, 0.0], atol=1e-15)
    imu = ImuModel(Imu(), np.random.default_rng(0))
    with pytest.raises(ValueError, match="omega_B"):
        imu.measure(np.zeros(3), np.zeros(3), dt, lever_B=np.ones(3))


def test_spec_defaults_and_errors_name_the_field():
    s = Sensors()
    assert s.navigation.mode == "ideal"
    assert s.imu.gyro.pulse_rad == 0.0 and s.imu.station_m is None
    with pytest.raises(ValidationError, match="bias_rad_s: must have 3 entries"):
        Sensors.model_validate({"imu": {"gyro": {"bias_rad_s": [1.0, 2.0]}}})
    with pytest.raises(ValidationError, match="extra"):
        Sensors.model_validate({"imu": {"gyro": {"drift": 1.0}}})
    with pytest.raises(ValidationError, match="mode"):
        Sensors.model_validate({"navigation": {"mode": "magic"}})
    schema = Sensors.model_json_schema()
    gyro = schema["$defs"]["Gyro"]["properties"]
    assert all("unit" in p and "description" in p for p in gyro.values())
