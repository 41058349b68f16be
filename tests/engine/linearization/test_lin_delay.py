"""The autopilot's latency ``gnc.autopilot.delay_s`` in the linear loop.

- A pure delay tau multiplies L(jw) by e^{-jw tau}: |L| and so the gain crossover w_c do
  not move, the phase margin drops by w_c tau and the delay margin PM / w_c by exactly tau
  (Skogestad & Postlethwaite, Multivariable Feedback Control, 2nd ed., section 2.4.3). For a
  whole number of samples z^-d = e^{-jw d Ts} on the unit circle, so this holds to the
  margins' refinement. For a fraction of a sample the sampled loop is e^{-jw tau} L only up to
  the aliased terms of the plant's frequency response (Franklin, Powell & Workman, Digital
  Control of Dynamic Systems, 3rd ed., section 4.3.4, the modified z-transform), which for a
  plant rolling off as 1/s^2 weigh about (w_c / w_s)^2 against the baseband one.
- The discretization with an input delay against a second method: a fine RK4 simulation of
  the continuous plant driven by the delayed zero-order hold; and at eps = 0 against
  ``scipy.signal.cont2discrete``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_lin_margins import AP, rigid_point

from engine.linearization import (
    AutopilotPoint,
    Effects,
    analyze_point,
    build_linear_model,
    loop_margins,
    open_loop,
)
from engine.linearization.autopilot import split_delay
from engine.linearization.from_trajectory import autopilot_point
from engine.linearization.loop import discretize
from engine.spec import scenario_from_dict


def _scenario(delay_s: float):
    return scenario_from_dict({**_BASE, "gnc": {"autopilot": {
        "rate_hz": 100.0, "delay_s": delay_s, "pitch": {"kp": [2.0], "kd": [0.5], "ki": [0.5]},
        "yaw": {"kp": [2.0], "kd": [0.5], "ki": [0.5]}}}})


def _base() -> dict:
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"
    return json.loads(path.read_text())


_BASE = _base()


@pytest.mark.parametrize("tau", [0.02, 0.013])  # two whole samples at 100 Hz; 1.3 samples
def test_delay_lowers_phase_margin_by_wc_tau_and_delay_margin_by_tau(tau):
    """On the linearize path (``autopilot_point`` of the scenario, then ``analyze_point``)."""
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    base = analyze_point(model, autopilot_point(_scenario(0.0), 40.0, 2e4)).margins["pitch"]
    ap = autopilot_point(_scenario(tau), 40.0, 2e4)
    assert ap.delay_s == tau and ap.sample_time_s == AP.sample_time_s
    late = analyze_point(model, ap).margins["pitch"]
    wc, ts = base.gain_crossover_rad_s, ap.sample_time_s
    whole = split_delay(tau, ts)[1] == 0.0
    alias = (wc * ts / (2 * math.pi)) ** 2  # (w_c / w_s)^2, module docstring
    rel = 1e-9 if whole else alias
    assert late.gain_crossover_rad_s == pytest.approx(wc, rel=rel)
    drop = math.degrees(wc * tau)
    assert late.phase_margin_deg == pytest.approx(base.phase_margin_deg - drop,
                                                  abs=1e-8 if whole else math.degrees(alias))
    assert late.delay_margin_s == pytest.approx(base.delay_margin_s - tau,
                                                abs=1e-10 if whole else alias / wc)


def test_loop_is_continuous_across_a_whole_sample():
    """At eps -> Ts the fractional form tends to one more whole sample (Gamma0 -> 0)."""
    model = build_linear_model(rigid_point(), Effects(actuator=True))
    ts = AP.sample_time_s
    at = loop_margins(open_loop(model, AutopilotPoint(ts, AP.pitch, delay_s=ts)))
    below = loop_margins(open_loop(model, AutopilotPoint(ts, AP.pitch, delay_s=ts * (1 - 1e-7))))
    assert below.phase_margin_deg == pytest.approx(at.phase_margin_deg, abs=1e-5)
    assert below.delay_margin_s == pytest.approx(at.delay_margin_s, abs=1e-8)


def test_autopilot_point_has_no_latency_at_the_coast_rate():
    """The 6-DoF delays only the burning phases' commands (``engine.gnc.autopilot``)."""
    assert autopilot_point(_scenario(0.02), 40.0, 2e4, sample_time_s=0.1).delay_s == 0.0


def _plant():
    """An unstable short-period-like plant with an actuator lag (states 3, inputs 2)."""
    a = np.array([[0.0, 1.0, 0.0], [2.0, -0.3, 4.0], [0.0, 0.0, -25.0]])
    b = np.array([[0.0, 0.0], [0.0, 0.5], [25.0, 0.0]])
    c = np.eye(3)[:2]
    return a, b, c, np.zeros((2, 2))


def _rk4(a, b, x, u, h):
    def f(x):
        return a @ x + b @ u
    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def test_fractional_delay_discretization_against_a_fine_simulation():
    """x[k+1] = Phi x + Gamma1 w[k-1] + Gamma0 w[k] against RK4 at Ts/1000 of the continuous
    plant whose input switches from w[k-1] to w[k] at t_k + eps."""
    a, b, c, d = _plant()
    ts, eps, n_fine = 0.02, 0.0074, 1000  # eps falls on the fine grid: 370 steps
    ad, bd, cd, _ = discretize((a, b, c, d), ts, eps)
    assert ad.shape == (5, 5) and bd.shape == (5, 2) and cd.shape == (2, 5)
    rng = np.random.default_rng(3)
    w = rng.normal(size=(12, 2))
    x, xa = np.array([0.01, -0.02, 0.005]), np.r_[0.01, -0.02, 0.005, 0.0, 0.0]
    prev = np.zeros(2)
    h, switch = ts / n_fine, round(eps / (ts / n_fine))
    for k in range(w.shape[0]):
        for j in range(n_fine):
            x = _rk4(a, b, x, prev if j < switch else w[k], h)
        prev = w[k]
        xa = ad @ xa + bd @ w[k]
        np.testing.assert_allclose(xa[:3], x, rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(xa[3:], w[k])  # the held input, w[k-1] of the next


def test_zero_fraction_is_scipy_zoh():
    """At eps = 0 the delayed form is the plain zero-order hold of scipy."""
    from scipy.signal import cont2discrete

    a, b, c, d = _plant()
    ad, bd, _, _, _ = cont2discrete((a, b, c, d), 0.02, method="zoh")
    mine = discretize((a, b, c, d), 0.02, 0.0)
    np.testing.assert_allclose(mine[0], ad, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(mine[1], bd, rtol=1e-12, atol=1e-14)


def test_split_delay_rounds_float_noise_to_whole_samples():
    assert split_delay(0.03, 0.01) == (3, 0.0)
    d, eps = split_delay(0.013, 0.01)
    assert d == 1 and eps == pytest.approx(0.003, abs=1e-15)
    assert split_delay(0.0, 0.01) == (0, 0.0)
