"""Tests of engine.environment.wind.

Convention (WMO-No. 8, Guide to Meteorological Instruments and Methods of Observation,
Part I ch. 5): wind direction is where the wind blows FROM, clockwise from north. A
northerly wind (from 0 deg) blows towards the south, so its north component is negative.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from engine.environment.wind import wind_from_spec, wind_ned, wind_ned_np
from engine.spec.environment import Wind

ALT = [0.0, 1000.0, 11000.0]
SPEED = [5.0, 10.0, 40.0]
DIRECTION = [0.0, 90.0, 270.0]


def _ned(h: float, *args: object) -> np.ndarray:
    return np.asarray(wind_ned(h, *args)).ravel()


@pytest.mark.parametrize(
    "direction,expected",
    [(0.0, [-1.0, 0.0]), (90.0, [0.0, -1.0]), (180.0, [1.0, 0.0]), (270.0, [0.0, 1.0])],
)
def test_direction_is_where_the_wind_blows_from(direction: float, expected: list[float]) -> None:
    v = _ned(500.0, [0.0, 1000.0], [20.0, 20.0], [direction, direction])
    assert np.allclose(v, [20 * expected[0], 20 * expected[1], 0.0], atol=1e-12)


def test_linear_interpolation_of_components() -> None:
    assert np.allclose(_ned(0.0, ALT, SPEED, DIRECTION), [-5.0, 0.0, 0.0], atol=1e-12)
    assert np.allclose(_ned(1000.0, ALT, SPEED, DIRECTION), [0.0, -10.0, 0.0], atol=1e-12)
    assert np.allclose(_ned(500.0, ALT, SPEED, DIRECTION), [-2.5, -5.0, 0.0], atol=1e-12)
    # 1000 m -> 11000 m: east component goes from -10 (from east) to +40 (from west).
    assert np.allclose(_ned(6000.0, ALT, SPEED, DIRECTION), [0.0, 15.0, 0.0], atol=1e-12)


def test_components_not_angles_are_interpolated() -> None:
    """Between 'from 350 deg' and 'from 10 deg' the wind is from north, not from south."""
    v = _ned(50.0, [0.0, 100.0], [10.0, 10.0], [350.0, 10.0])
    assert v[0] == pytest.approx(-10.0 * math.cos(math.radians(10.0)), rel=1e-12)
    assert v[1] == pytest.approx(0.0, abs=1e-12)


def test_constant_beyond_the_table() -> None:
    below = _ned(-300.0, ALT, SPEED, DIRECTION)
    above = _ned(80000.0, ALT, SPEED, DIRECTION)
    assert np.allclose(below, _ned(0.0, ALT, SPEED, DIRECTION), atol=1e-12)
    assert np.allclose(above, [0.0, 40.0, 0.0], atol=1e-12)


def test_symbolic_altitude_and_scale() -> None:
    h, scale = ca.SX.sym("h"), ca.SX.sym("scale")
    w = wind_ned(h, ALT, SPEED, DIRECTION, scale)
    fn = ca.Function("w", [h, scale], [w, ca.jacobian(w, ca.vertcat(h, scale))])
    value, jac = fn(6000.0, 2.0)
    jac = np.asarray(jac)
    assert np.allclose(np.asarray(value).ravel(), [0.0, 30.0, 0.0], atol=1e-12)
    assert jac[1, 0] == pytest.approx(2.0 * 50.0 / 10000.0)  # d v_east / dh
    assert np.allclose(jac[:, 1], [0.0, 15.0, 0.0], atol=1e-12)  # d v / d scale
    # MX works as well.
    hm = ca.MX.sym("h")
    mx = ca.Function("m", [hm], [wind_ned(hm, ALT, SPEED, DIRECTION, 1.0)])
    assert np.allclose(np.asarray(mx(500.0)).ravel(), [-2.5, -5.0, 0.0], atol=1e-12)


def test_spec_convenience_and_numpy_wrapper() -> None:
    spec = Wind(altitude_m=ALT, speed_m_s=SPEED, direction_deg=DIRECTION, scale=0.5)
    assert np.allclose(np.asarray(wind_from_spec(500.0, spec)).ravel(), [-1.25, -2.5, 0.0])
    assert np.allclose(np.asarray(wind_from_spec(500.0, spec, 1.0)).ravel(), [-2.5, -5.0, 0.0])
    assert np.allclose(np.asarray(wind_from_spec(3000.0, Wind())).ravel(), 0.0)
    table = wind_ned_np([-1.0, 500.0, 6000.0, 1e6], ALT, SPEED, DIRECTION)
    expected = [[-5.0, 0.0, 0.0], [-2.5, -5.0, 0.0], [0.0, 15.0, 0.0], [0.0, 40.0, 0.0]]
    assert table.shape == (4, 3) and np.allclose(table, expected, atol=1e-12)
