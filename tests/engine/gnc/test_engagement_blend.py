"""The commanded axis over PEG's engagement (``engine.gnc.autopilot.engagement_blend``): it
leaves the axis at engagement and meets the guidance direction, both at zero rate, and stays
a unit axis in their plane in between. The profile is the cubic Hermite "smoothstep"
s = 3 tau^2 - 2 tau^3 (s(0) = 0, s(1) = 1, s'(0) = s'(1) = 0; peak rate 1.5 at tau = 1/2),
checked here on the angle it sweeps between two axes 30 deg apart."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from engine.gnc.autopilot import engagement_blend

A, B = np.array([1.0, 0.0, 0.0]), np.array([np.cos(np.radians(30)), np.sin(np.radians(30)), 0])


def _axis(tau: float) -> np.ndarray:
    return np.array(ca.DM(engagement_blend(ca.DM(A), ca.DM(B), tau))).ravel()


def _angle_deg(tau: float) -> float:
    b = _axis(tau)
    return float(np.degrees(np.arctan2(b[1], b[0])))


def test_ends_on_the_two_axes_and_stays_a_unit_axis_in_their_plane():
    assert np.allclose(_axis(0.0), A) and np.allclose(_axis(1.0), B)
    for tau in np.linspace(0, 1, 11):
        b = _axis(tau)
        assert np.linalg.norm(b) == pytest.approx(1.0) and abs(b[2]) < 1e-15
        assert 0.0 <= _angle_deg(tau) <= 30.0


def test_leaves_and_arrives_at_zero_rate_and_sweeps_monotonically():
    h = 1e-4
    start_rate = (_angle_deg(h) - _angle_deg(0.0)) / h  # deg per unit tau
    end_rate = (_angle_deg(1.0) - _angle_deg(1.0 - h)) / h
    mid_rate = (_angle_deg(0.5 + h) - _angle_deg(0.5 - h)) / (2 * h)
    assert abs(start_rate) < 0.01 and abs(end_rate) < 0.01
    # the chord blend sweeps the angle a little faster mid-way than s does (1.5 x 30 deg)
    assert mid_rate == pytest.approx(45.0, rel=0.05)
    angles = [_angle_deg(t) for t in np.linspace(0, 1, 51)]
    assert np.all(np.diff(angles) > 0)
