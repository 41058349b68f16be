"""Tests of engine.environment.orbit.

References: Vallado, Fundamentals of Astrodynamics and Applications, 4th ed.
* Example 2-5 (RV2COE): r = [6524.834, 6862.875, 6448.296] km,
  v = [4.901327, 5.533756, -1.976341] km/s, mu = 398600.4418 km^3/s^2 gives
  p = 11067.790 km, a = 36127.343 km, e = 0.832853, i = 87.870 deg,
  raan = 227.898 deg, argp = 53.38 deg, nu = 92.335 deg. Vallado prints values
  computed with rounded intermediates; double precision gives p = 11067.798 km,
  a = 36127.338 km, i = 87.8691 deg, hence the tolerances below.
* Example 2-6 (COE2RV): p = 11067.790 km, e = 0.83285, i = 87.87, raan = 227.89,
  argp = 53.38, nu = 92.335 deg gives r = [6525.368, 6861.532, 6449.119] km,
  v = [4.902279, 5.533140, -1.975710] km/s.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from engine.environment.orbit import (
    orbital_elements,
    orbital_elements_np,
    perigee_apogee_altitudes,
    state_from_elements,
)

MU_KM = 398600.4418
MU = 3.986004418e14
RE = 6378137.0
ANGLES = ("i", "raan", "argp", "nu")


def _elements_with_jacobian() -> ca.Function:
    r, v = ca.SX.sym("r", 3), ca.SX.sym("v", 3)
    el = orbital_elements(r, v, MU)
    scalars = ca.vertcat(el.a, el.e, el.i, el.raan, el.argp, el.nu, el.rp, el.ra)
    return ca.Function("el", [r, v], [scalars, ca.jacobian(scalars, ca.vertcat(r, v))])


def _state(a: float, e: float, i: float, raan: float, argp: float, nu: float) -> tuple:
    r, v = state_from_elements(a, e, i, raan, argp, nu, MU)
    return np.asarray(r).ravel(), np.asarray(v).ravel()


def test_vallado_example_2_5() -> None:
    el = orbital_elements_np([6524.834, 6862.875, 6448.296], [4.901327, 5.533756, -1.976341], MU_KM)
    assert el["p"][0] == pytest.approx(11067.790, abs=0.01)
    assert el["a"][0] == pytest.approx(36127.343, abs=0.01)
    assert el["e"][0] == pytest.approx(0.832853, abs=1e-6)
    assert math.degrees(el["i"][0]) == pytest.approx(87.870, abs=1e-3)
    assert math.degrees(el["raan"][0]) == pytest.approx(227.898, abs=1e-3)
    assert math.degrees(el["argp"][0]) == pytest.approx(53.38, abs=0.005)
    assert math.degrees(el["nu"][0]) == pytest.approx(92.335, abs=1e-3)
    assert el["rp"][0] == pytest.approx(el["a"][0] * (1 - el["e"][0]), rel=1e-12)
    assert el["ra"][0] == pytest.approx(el["a"][0] * (1 + el["e"][0]), rel=1e-12)
    assert el["h_vec"].shape == (1, 3) and el["e_vec"].shape == (1, 3)


def test_vallado_example_2_6() -> None:
    p, e = 11067.790, 0.83285
    angles = [math.radians(x) for x in (87.87, 227.89, 53.38, 92.335)]
    r, v = state_from_elements(p / (1 - e * e), e, *angles, MU_KM)
    assert np.allclose(np.asarray(r).ravel(), [6525.368, 6861.532, 6449.119], atol=2e-3, rtol=0)
    assert np.allclose(np.asarray(v).ravel(), [4.902279, 5.533140, -1.975710], atol=2e-6, rtol=0)


def test_round_trip_random_orbits() -> None:
    rng = np.random.default_rng(5)
    for _ in range(200):
        a = rng.uniform(6.6e6, 4.5e7)
        e = rng.uniform(0.001, 0.9)
        angles = [rng.uniform(0.05, math.pi - 0.05)] + list(rng.uniform(0, 2 * math.pi, 3))
        r, v = _state(a, e, *angles)
        el = orbital_elements_np(r, v, MU)
        assert el["a"][0] == pytest.approx(a, rel=1e-11)
        assert el["e"][0] == pytest.approx(e, rel=1e-9)
        for name, expected in zip(ANGLES, angles, strict=True):
            assert abs(math.remainder(el[name][0] - expected, 2 * math.pi)) < 1e-9


@pytest.mark.parametrize(
    "case,i",
    [
        ("circular", 0.9),
        ("equatorial", 0.0),
        ("circular_equatorial", 0.0),
        ("retrograde", math.pi),
        ("retrograde_circular", math.pi),
        ("near_singular", 1e-9),
    ],
)
def test_singular_orbits_are_finite_and_consistent(case: str, i: float) -> None:
    a, e = 7.0e6, {"circular": 0.0, "near_singular": 1e-9}.get(case, 0.1)
    r, v = _state(a, e, i, 1.1, 0.7, 2.3)
    if case.endswith("circular_equatorial"):  # exactly circular from the construction
        r, v = np.array([a, 0.0, 0.0]), np.array([0.0, math.sqrt(MU / a), 0.0])
    if case == "retrograde_circular":
        r, v = np.array([a, 0.0, 0.0]), np.array([0.0, -math.sqrt(MU / a), 0.0])
    values, jac = (np.asarray(x) for x in _elements_with_jacobian()(r, v))
    assert np.all(np.isfinite(values)) and np.all(np.isfinite(jac))
    el = orbital_elements_np(r, v, MU)
    for name in ("raan", "argp", "nu"):
        assert 0.0 <= el[name][0] < 2 * math.pi
    assert el["i"][0] == pytest.approx(i, abs=1e-12)
    if "equatorial" in case or case == "retrograde":
        assert el["raan"][0] == 0.0
    if "circular" in case:
        assert el["argp"][0] == 0.0 and el["e"][0] < 1e-12
    else:
        assert el["e"][0] == pytest.approx(e, rel=1e-5)
    # Whatever the convention, the elements rebuild the state.
    args = [el[k][0] for k in ("a", "e", "i", "raan", "argp", "nu")]
    r2, v2 = _state(*args)
    assert np.allclose(r2, r, atol=1e-6) and np.allclose(v2, v, atol=1e-9)


def test_circular_equatorial_true_longitude() -> None:
    """Circular equatorial prograde: nu is the true longitude, measured from x."""
    a, lon = 7.2e6, 2.0
    r = a * np.array([math.cos(lon), math.sin(lon), 0.0])
    v = math.sqrt(MU / a) * np.array([-math.sin(lon), math.cos(lon), 0.0])
    assert orbital_elements_np(r, v, MU)["nu"][0] == pytest.approx(lon, abs=1e-12)


def test_hyperbolic_orbit() -> None:
    r = np.array([7.0e6, 0.0, 0.0])
    v = np.array([0.0, 1.2 * math.sqrt(2 * MU / 7.0e6), 1.0e3])
    el = orbital_elements_np(r, v, MU)
    assert el["a"][0] < 0 and el["e"][0] > 1 and el["ra"][0] < 0
    assert el["rp"][0] == pytest.approx(7.0e6, rel=1e-12)  # launched at periapsis


def test_perigee_apogee_altitudes_gto() -> None:
    """200 km x 35786 km transfer orbit started at perigee."""
    rp, ra = RE + 200e3, RE + 35786e3
    a = 0.5 * (rp + ra)
    v_p = math.sqrt(MU * (2 / rp - 1 / a))
    hp, ha = perigee_apogee_altitudes(
        [rp, 0.0, 0.0], [0.0, v_p * 0.5, v_p * math.sqrt(0.75)], MU, RE
    )
    assert float(hp) == pytest.approx(200e3, abs=1e-6)
    assert float(ha) == pytest.approx(35786e3, abs=1e-4)


def test_numpy_wrapper_batches() -> None:
    r = np.array([[7.0e6, 0, 0], [0, 8.0e6, 0], [6.5e6, 1e5, 2e6]])
    v = np.array([[0, 7.5e3, 1e3], [-7.0e3, 0, 0], [0, 6e3, 5e3]])
    el = orbital_elements_np(r, v, MU)
    assert el["a"].shape == (3,) and el["h_vec"].shape == (3, 3)
    for k in range(3):
        single = orbital_elements_np(r[k], v[k], MU)
        assert all(np.allclose(single[n][0], el[n][k], rtol=1e-15) for n in el)
    assert np.allclose(el["h_vec"], np.cross(r, v), rtol=1e-15)
