"""Strapdown INS against a closed-form ascent with exact increments (truth.py).

The truth's attitude is analytic and its increments are Gauss-Legendre integrals of the exact
rates and specific force; its position and velocity come from scipy's DOP853 at rtol 1e-11:
a method independent of the INS's discrete algorithm (Savage 1998).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from engine.gnc.navigation import (
    AscentProfile,
    AscentTruth,
    Strapdown,
    ascent_truth,
    gravity_function,
    run_navigation,
)
from engine.gnc.navigation.rotations import attitude_error_I, quat_to_dcm, skew
from engine.spec.environment import Planet
from engine.spec.sensors import Sensors


@pytest.fixture(scope="module")
def truth():
    return ascent_truth()  # 600 s at 100 Hz


def test_truth_rates_belong_to_the_attitude():
    """dC_IB/dt = C_IB [omega_B x] (Poisson's equation), by central differences of the
    closed-form attitude, at times spread over the ascent."""
    tr = AscentTruth(AscentProfile())
    h = 1e-4
    for t in (0.3, 47.1, 199.9, 350.0, 599.0):
        dc = (tr.C_IB(t + h) - tr.C_IB(t - h)) / (2 * h)
        np.testing.assert_allclose(dc, tr.C_IB(t) @ skew(tr.omega_B(np.array(t))), atol=1e-7)


def _free_ins(truth, compensate=True):
    ins = Strapdown(truth.r_I[0], truth.v_I[0], truth.q_BI[0], gravity_function(Planet(), "j2"))
    for k in range(len(truth.dv_B)):
        if not compensate:  # drop coning and sculling (previous-period terms)
            ins.prev_dtheta = ins.prev_dv = np.zeros(3)
        ins.update(truth.dtheta_B[k], truth.dv_B[k], 0.01)
    return ins


def test_ins_tracks_truth_to_one_metre_over_the_ascent(truth):
    """Issue 6: with every IMU error off, the INS at 100 Hz tracks truth to 1 m over 600 s.
    The motion has real coning and sculling content: without the two-sample compensation of
    Savage (1998) the same INS drifts by more than 1 m."""
    ins = _free_ins(truth)
    assert np.linalg.norm(ins.r_I - truth.r_I[-1]) < 1.0
    assert np.linalg.norm(ins.v_I - truth.v_I[-1]) < 0.01
    assert np.linalg.norm(attitude_error_I(ins.q_BI, truth.q_BI[-1])) < 1e-6
    crude = _free_ins(truth, compensate=False)
    assert np.linalg.norm(crude.r_I - truth.r_I[-1]) > 1.0


def test_ins_mode_with_perfect_imu_through_run_navigation(truth):
    """The whole chain (IMU model with errors off -> INS), errors over all samples < 1 m."""
    res = run_navigation(truth, Sensors.model_validate({"navigation": {"mode": "ins"}}), seed=1,
                         record_every=100)
    assert np.max(np.linalg.norm(res.dr_I, axis=1)) < 1.0
    df = res.to_pandas()
    assert df.attrs["units"]["dr_x_I"] == "m" and len(df) == 601


def test_gyro_bias_attitude_error_grows_as_bias_times_time(truth):
    """A gyro bias b on body x (everything else off): the attitude error about that axis
    grows as b t; over the whole ascent it follows the first-order error equation
    dpsi_I' = C_IB b (Titterton & Weston 2004, sec. 12.2, attitude error propagation;
    Groves 2013, sec. 14.2.1, ECI form), integrated here from the true attitude."""
    b = 1e-5  # rad/s, about 2 deg/h
    spec = Sensors.model_validate({"imu": {"gyro": {"bias_rad_s": [b, 0.0, 0.0]}},
                                   "navigation": {"mode": "ins"}})
    res = run_navigation(truth, spec, seed=0, record_every=100)
    idx = np.arange(0, len(truth.t_s), 100)
    c_ib = np.swapaxes(quat_to_dcm(truth.q_BI[idx]), -1, -2)
    # error about the body x axis, resolved in the true body frame, over the first 60 s (13 deg of pitch-over)
    about_x = np.einsum("ni,ni->n", res.dpsi_I, c_ib[:, :, 0])
    t = res.t_s
    early = (t > 5.0) & (t <= 60.0)
    np.testing.assert_allclose(about_x[early], b * t[early], rtol=0.03)
    # whole ascent: integral of C_IB(t) b e_x, trapezoidal on the 1-s samples of the truth
    expected = cumulative_trapezoid(c_ib[:, :, 0] * b, t, axis=0, initial=0.0)
    late = t > 5.0
    err = np.linalg.norm(res.dpsi_I[late] - expected[late], axis=1)
    assert np.all(err < 0.03 * np.linalg.norm(expected[late], axis=1))
