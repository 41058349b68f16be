"""GNSS-aided error-state EKF: measurement Jacobian, consistency (NEES), aiding benefit."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

from engine.gnc.navigation import AscentProfile, ascent_truth, run_navigation
from engine.gnc.navigation.ekf import gnss_jacobian
from engine.gnc.navigation.rotations import quat_from_rotvec, quat_to_dcm
from engine.spec.sensors import Sensors

RUNS = 30


def _spec(mode: str) -> Sensors:
    return Sensors.model_validate({
        "imu": {"rate_hz": 25.0,
                "gyro": {"bias_sigma_rad_s": 2e-5, "angle_random_walk_rad_sqrt_s": 2e-5},
                "accel": {"bias_sigma_m_s2": 2e-3, "velocity_random_walk_m_s_sqrt_s": 2e-3}},
        "gnss": {"rate_hz": 1.0, "position_sigma_m": 3.0, "velocity_sigma_m_s": 0.1},
        "navigation": {"mode": mode, "initial_position_sigma_m": 3.0,
                       "initial_velocity_sigma_m_s": 0.1, "initial_attitude_sigma_deg": 0.05},
    })


@pytest.fixture(scope="module")
def truth():
    return ascent_truth(AscentProfile(duration_s=100.0, rate_hz=25.0))


def test_gnss_jacobian_matches_finite_differences():
    """H of the antenna fix against central differences of the measurement model
    r_ant = r + C_IB l, v_ant = v + C_IB (omega - dbg) x l, with C_IB perturbed as
    (I + [dpsi x]) C_IB (Groves 2013, sec. 14.3.1); an independent numerical method."""
    rng = np.random.default_rng(2)
    c_ib = quat_to_dcm(quat_from_rotvec(rng.normal(size=3)))
    lever, omega = np.array([-4.0, 0.3, 0.2]), np.array([0.05, -0.02, 0.03])

    def h(x):
        c = quat_to_dcm(quat_from_rotvec(x[6:9])) @ c_ib
        w = omega - x[9:12]
        return np.concatenate([x[0:3] + c @ lever, x[3:6] + c @ np.cross(w, lever)])

    H = gnss_jacobian(c_ib, lever, omega, use_velocity=True)
    eps = 1e-6
    fd = np.column_stack([(h(eps * e) - h(-eps * e)) / (2 * eps) for e in np.eye(15)])
    np.testing.assert_allclose(H, fd, atol=1e-8)


def test_ekf_is_consistent_and_aiding_beats_the_free_ins(truth):
    """NEES test (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and
    Navigation", 2001, sec. 5.4.2): over N = 30 seeded runs the average NEES of the 15-state
    error, times N, is chi-square with 15 N degrees of freedom when the filter is consistent.
    Required: inside the two-sided 95 % bounds at >= 90 % of the 1-s checkpoints (after the
    first fix). With the same biases and noises, the free INS is far worse."""
    spec = _spec("ins_gnss")
    nees = []
    aided_err = []
    for seed in range(RUNS):
        res = run_navigation(truth, spec, seed=seed, record_every=25)
        nees.append(res.nees)
        aided_err.append(np.linalg.norm(res.dr_I[-1]))
    mean_nees = np.mean(nees, axis=0)[1:]  # checkpoints at 1, 2, ... 100 s (right after fixes)
    lo, hi = chi2.ppf([0.025, 0.975], 15 * RUNS) / RUNS
    inside = (mean_nees > lo) & (mean_nees < hi)
    assert inside.mean() >= 0.90, (lo, hi, mean_nees.round(1))

    free = [np.linalg.norm(run_navigation(truth, _spec("ins"), seed=s, record_every=2500).dr_I[-1])
            for s in range(5)]
    assert np.sqrt(np.mean(np.square(aided_err))) < 0.1 * np.sqrt(np.mean(np.square(free)))


def test_inconsistent_tuning_is_detected(truth):
    """The NEES check can fail: a filter told the GNSS is 10x noisier than it is (R x 100)
    is over-cautious, and its average NEES falls far below the 95 % lower bound."""
    spec = _spec("ins_gnss").model_copy(deep=True)
    bad = spec.model_validate({**spec.model_dump(),
                               "navigation": {**spec.navigation.model_dump(),
                                              "ekf": {"measurement_noise_scale": 100.0}}})
    runs = 8
    nees = np.mean([run_navigation(truth, bad, seed=s, record_every=25).nees
                    for s in range(runs)], axis=0)[50:]
    lo = chi2.ppf(0.025, 15 * runs) / runs
    assert np.mean(nees < lo) > 0.5
