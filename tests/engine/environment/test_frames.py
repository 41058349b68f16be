"""Tests of engine.environment.frames (geodetic, ECEF, inertial, NED, great circle).

References:
* NIMA TR8350.2, 3rd ed. (2000), Table 3.1 / 3.3: WGS84 a = 6378137 m, 1/f = 298.257223563,
  semi-minor axis b = 6356752.3142 m.
* Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., Example 7-1: site at
  geodetic latitude 39.007 deg, longitude -104.883 deg, height 2187 m has
  r_ECEF = [-1275.1219, -4797.9890, 3994.2975] km (reproduced with the WGS84 ellipsoid).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.environment.frames import (
    ecef_to_geodetic,
    ecef_to_geodetic_np,
    ecef_to_inertial,
    geodetic_to_ecef,
    geodetic_to_ecef_np,
    great_circle_distance,
    inertial_to_ecef,
    ned_rotation,
    velocity_ecef_to_inertial,
    velocity_inertial_to_ecef,
)

A = 6378137.0
F = 1.0 / 298.257223563
OMEGA = 7.292115e-5


def _sym_geodetic() -> ca.Function:
    r = ca.SX.sym("r", 3)
    lat, lon, h = ecef_to_geodetic(r, A, F)
    return ca.Function("g", [r], [lat, lon, h, ca.jacobian(ca.vertcat(lat, lon, h), r)])


@settings(max_examples=300, deadline=None)
@given(
    lat=st.floats(-math.pi / 2, math.pi / 2),
    lon=st.floats(-math.pi, math.pi),
    h=st.floats(-5.0e3, 4.0e7),
)
def test_geodetic_round_trip(lat: float, lon: float, h: float) -> None:
    r = geodetic_to_ecef_np(lat, lon, h, A, F)
    lat2, lon2, h2 = ecef_to_geodetic_np(r, A, F)
    assert abs(lat2[0] - lat) < 1e-10
    assert abs(h2[0] - h) < 1e-3
    # Longitude: compare on the circle, weighted by the distance to the axis.
    dlon = math.remainder(lon2[0] - lon, 2 * math.pi)
    assert abs(dlon) * (A + h) * math.cos(lat) < 1e-3


def test_geodetic_round_trip_dense_sample() -> None:
    """2e5 points incl. both poles and the equator; measured max errors 3e-16 rad, 2e-8 m."""
    rng = np.random.default_rng(1)
    n = 200_000
    lat = rng.uniform(-math.pi / 2, math.pi / 2, n)
    lat[:100] = math.pi / 2
    lat[100:200] = -math.pi / 2
    lat[200:300] = 0.0
    lon = rng.uniform(-math.pi, math.pi, n)
    h = np.concatenate([rng.uniform(-5e3, 1e5, n // 2), rng.uniform(-5e3, 4e7, n // 2)])
    lat2, _, h2 = ecef_to_geodetic_np(geodetic_to_ecef_np(lat, lon, h, A, F), A, F)
    assert np.max(np.abs(lat2 - lat)) < 1e-13
    assert np.max(np.abs(h2 - h)) < 1e-6


def test_published_wgs84_points() -> None:
    b = A * (1 - F)
    assert b == pytest.approx(6356752.3142, abs=1e-4)  # TR8350.2 Table 3.3
    pole = geodetic_to_ecef_np(math.pi / 2, 0.0, 0.0, A, F)[0]
    assert np.allclose(pole, [0.0, 0.0, b], atol=1e-9, rtol=0)
    equator = geodetic_to_ecef_np(0.0, 0.0, 0.0, A, F)[0]
    assert np.allclose(equator, [A, 0.0, 0.0], atol=1e-9, rtol=0)
    lat, lon, h = ecef_to_geodetic_np([[0.0, 0.0, b + 100.0], [0.0, 0.0, -b - 7.0]], A, F)
    assert np.allclose(lat, [math.pi / 2, -math.pi / 2], atol=1e-15)
    assert np.allclose(h, [100.0, 7.0], atol=1e-8) and np.all(lon == 0.0)
    site = geodetic_to_ecef_np(math.radians(39.007), math.radians(-104.883), 2187.0, A, F)[0]
    assert np.allclose(site / 1e3, [-1275.1219, -4797.9890, 3994.2975], atol=1e-4, rtol=0)


def test_geodetic_pole_is_regular_and_symbolic() -> None:
    fn = _sym_geodetic()
    for z in (6356752.3142, -6356752.3142 - 4.0e3):
        lat, lon, h, jac = fn([0.0, 0.0, z])
        assert np.all(np.isfinite(np.asarray(jac)))
        assert float(lon) == 0.0
    # MX symbols work too (same expression graph, code-generable).
    r = ca.MX.sym("r", 3)
    mx = ca.Function("m", [r], list(ecef_to_geodetic(r, A, F)))
    point = geodetic_to_ecef_np(0.3, -1.2, 400e3, A, F)[0]
    assert np.allclose([float(v) for v in mx(point)], [0.3, -1.2, 400e3], atol=1e-9)


def test_inertial_ecef_round_trip_and_sense() -> None:
    rng = np.random.default_rng(2)
    r_I = rng.normal(size=3) * 7e6
    for t in (0.0, 123.4, 86164.0):
        r_E = inertial_to_ecef(r_I, t, OMEGA)
        assert np.allclose(np.asarray(ecef_to_inertial(r_E, t, OMEGA)).ravel(), r_I, atol=1e-8)
    assert np.allclose(np.asarray(inertial_to_ecef(r_I, 0.0, OMEGA)).ravel(), r_I)
    # A point fixed on the equator at lon 0 moves east (towards +y_I) as Earth turns.
    quarter = (math.pi / 2) / OMEGA
    r = np.asarray(ecef_to_inertial([A, 0.0, 0.0], quarter, OMEGA)).ravel()
    assert np.allclose(r, [0.0, A, 0.0], atol=1e-6)


def test_velocity_of_earth_fixed_point_is_zero_in_E() -> None:
    t = ca.SX.sym("t")
    r_E = geodetic_to_ecef(0.7, 2.1, 1500.0, A, F)
    r_I = ecef_to_inertial(r_E, t, OMEGA)
    v_I = ca.jacobian(r_I, t)  # exact time derivative of the inertial position
    v_E = velocity_inertial_to_ecef(r_I, v_I, t, OMEGA)
    back = velocity_ecef_to_inertial(r_E, ca.DM.zeros(3), t, OMEGA)
    fn = ca.Function("f", [t], [v_E, v_I, back])
    for time in (0.0, 500.0, 40000.0):
        v_e, v_i, v_back = (np.asarray(x).ravel() for x in fn(time))
        assert np.max(np.abs(v_e)) < 1e-9
        assert np.allclose(v_back, v_i, atol=1e-9)
        assert np.linalg.norm(v_i) == pytest.approx(
            OMEGA * math.hypot(*np.asarray(r_E).ravel()[:2])
        )


def test_velocity_round_trip() -> None:
    rng = np.random.default_rng(3)
    r_I, v_I = rng.normal(size=3) * 7e6, rng.normal(size=3) * 7e3
    t = 321.0
    r_E = inertial_to_ecef(r_I, t, OMEGA)
    v_E = velocity_inertial_to_ecef(r_I, v_I, t, OMEGA)
    v_back = np.asarray(velocity_ecef_to_inertial(r_E, v_E, t, OMEGA)).ravel()
    assert np.allclose(v_back, v_I, atol=1e-9)


@pytest.mark.parametrize("lat,lon", [(0.0, 0.0), (0.8, -2.0), (-1.3, 3.0), (math.pi / 2, 0.4)])
def test_ned_orthonormal_and_down_lowers_altitude(lat: float, lon: float) -> None:
    c_ne = np.asarray(ned_rotation(lat, lon))
    assert np.allclose(c_ne @ c_ne.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(c_ne) == pytest.approx(1.0)
    # The height gradient in E is the outward normal, so down = -grad h.
    r = ca.SX.sym("r", 3)
    _, _, h = ecef_to_geodetic(r, A, F)
    grad_h = ca.Function("g", [r], [ca.gradient(h, r)])
    point = geodetic_to_ecef_np(lat, lon, 1000.0, A, F)[0]
    assert np.allclose(c_ne[2], -np.asarray(grad_h(point)).ravel(), atol=1e-12)
    step = 10.0
    lat2, _, h2 = ecef_to_geodetic_np(point + step * c_ne[2], A, F)
    assert h2[0] == pytest.approx(1000.0 - step, abs=1e-6)
    if abs(lat) < 1.5:
        lat3, lon3, _ = ecef_to_geodetic_np(point + step * (c_ne[0] + c_ne[1]), A, F)
        assert lat3[0] > lat and math.remainder(lon3[0] - lon, 2 * math.pi) > 0


def test_great_circle_distance() -> None:
    radius = 6371000.0
    quarter = great_circle_distance(0.0, 0.3, math.pi / 2, 0.3, radius)
    assert float(quarter) == pytest.approx(math.pi * radius / 2, rel=1e-15)
    assert float(great_circle_distance(0.0, 0.0, 0.0, math.pi / 2, radius)) == pytest.approx(
        math.pi * radius / 2, rel=1e-15
    )
    assert float(great_circle_distance(0.2, 0.0, -0.2, math.pi, radius)) == pytest.approx(
        math.pi * radius, rel=1e-12
    )
    # Against the chord formula on random pairs.
    rng = np.random.default_rng(4)
    for _ in range(50):
        la0, la1 = rng.uniform(-1.5, 1.5, 2)
        lo0, lo1 = rng.uniform(-3, 3, 2)
        p0 = np.array([math.cos(la0) * math.cos(lo0), math.cos(la0) * math.sin(lo0), math.sin(la0)])
        p1 = np.array([math.cos(la1) * math.cos(lo1), math.cos(la1) * math.sin(lo1), math.sin(la1)])
        expected = 2 * radius * math.asin(np.linalg.norm(p1 - p0) / 2)
        got = float(great_circle_distance(la0, lo0, la1, lo1, radius))
        assert got == pytest.approx(expected, rel=1e-9)


def test_great_circle_distance_zero_separation_has_finite_gradient() -> None:
    x = ca.SX.sym("x", 2)
    d = great_circle_distance(0.5, 1.0, x[0], x[1], 6371000.0)
    fn = ca.Function("d", [x], [d, ca.jacobian(d, x)])
    value, jac = fn([0.5, 1.0])
    assert float(value) == 0.0 and np.all(np.isfinite(np.asarray(jac)))
