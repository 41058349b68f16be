"""Tests of engine.environment.gravity (point mass, J2, J2 + J3 + J4).

References:
* Montenbruck & Gill, Satellite Orbits (2000), sec. 3.2: zonal potential
  U = mu/r [1 - sum J_n (Re/r)^n P_n(sin phi)], a = grad U.
* Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., ch. 8: Cartesian J2
  acceleration a_x = -mu x/r^3 [1 - 1.5 J2 (Re/r)^2 (5 z^2/r^2 - 1)], same for y,
  a_z = -mu z/r^3 [1 - 1.5 J2 (Re/r)^2 (5 z^2/r^2 - 3)].
* Constants: WGS84 / EGM96 (NIMA TR8350.2), as in engine.spec.environment.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from engine.environment.gravity import (
    gravity_accel,
    gravity_accel_np,
    gravity_from_spec,
    gravity_potential,
    gravity_potential_np,
)
from engine.spec.environment import WGS84_J2, WGS84_J3, WGS84_J4, WGS84_MU, WGS84_RE, Planet

MU, RE, J2, J3, J4 = WGS84_MU, WGS84_RE, WGS84_J2, WGS84_J3, WGS84_J4
CONSTANTS = (MU, RE, J2, J3, J4)


def _positions(n: int = 200, seed: int = 0) -> np.ndarray:
    """Random positions from 6300 km to 45000 km radius, plus both poles and the equator."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    r = direction * rng.uniform(6.3e6, 4.5e7, size=(n, 1))
    return np.vstack([r, [[0, 0, 7e6], [0, 0, -6.4e6], [7e6, 0, 0], [0, -6.9e6, 0]]])


def test_point_mass_is_inverse_square() -> None:
    r = _positions()
    a = gravity_accel_np(r, *CONSTANTS, model="point")
    rn = np.linalg.norm(r, axis=1)
    assert np.allclose(np.linalg.norm(a, axis=1), MU / rn**2, rtol=1e-14, atol=0)
    assert np.allclose(a * rn[:, None] ** 3 / MU, -r, rtol=0, atol=1e-8 * rn.max())
    assert np.allclose(gravity_potential_np(r, *CONSTANTS, model="point"), MU / rn, rtol=1e-15)


@pytest.mark.parametrize("model", ["point", "j2", "j4"])
def test_acceleration_is_gradient_of_potential(model: str) -> None:
    """Exact (algorithmic) gradient of U by casadi versus the closed-form acceleration."""
    r = ca.SX.sym("r", 3)
    u = gravity_potential(r, *CONSTANTS, model)
    fn = ca.Function("f", [r], [gravity_accel(r, *CONSTANTS, model), ca.gradient(u, r)])
    for point in _positions():
        a, grad = (np.asarray(v).ravel() for v in fn(point))
        assert np.linalg.norm(a - grad) <= 1e-12 * np.linalg.norm(a)


@pytest.mark.parametrize("model", ["j2", "j4"])
def test_acceleration_matches_finite_difference_of_potential(model: str) -> None:
    """Independent check with central differences (step 1 m, error O(h^2) ~ 1e-12 rel)."""
    step = 1.0
    for point in _positions(40, seed=1):
        a = gravity_accel_np(point, *CONSTANTS, model=model)[0]
        grad = np.empty(3)
        for k in range(3):
            dp = np.zeros(3)
            dp[k] = step
            up = gravity_potential_np(point + dp, *CONSTANTS, model=model)[0]
            down = gravity_potential_np(point - dp, *CONSTANTS, model=model)[0]
            grad[k] = (up - down) / (2 * step)
        # Potential ~6e7 m^2/s^2 at rounding 1e-8: difference noise ~1e-8 m/s^2.
        assert np.linalg.norm(a - grad) <= 1e-7 * np.linalg.norm(a) + 1e-8


def test_j2_matches_vallado_cartesian_form() -> None:
    for x, y, z in _positions():
        r = math.sqrt(x * x + y * y + z * z)
        k = 1.5 * J2 * (RE / r) ** 2
        s = 5 * z * z / (r * r)
        expected = (
            -MU
            / r**3
            * np.array([x * (1 - k * (s - 1)), y * (1 - k * (s - 1)), z * (1 - k * (s - 3))])
        )
        got = gravity_accel_np([x, y, z], *CONSTANTS, model="j2")[0]
        assert np.allclose(got, expected, rtol=0, atol=1e-14 * np.linalg.norm(expected))


@pytest.mark.parametrize("radius", [RE, RE + 400e3, 4.2164e7])
def test_equator_and_pole_closed_forms(radius: float) -> None:
    q = RE / radius
    g0 = MU / radius**2
    equator = gravity_accel_np([radius, 0.0, 0.0], *CONSTANTS, model="j2")[0]
    assert equator[0] == pytest.approx(-g0 * (1 + 1.5 * J2 * q**2), rel=1e-15)
    assert equator[1] == 0.0 and equator[2] == 0.0
    # J3 pulls along the axis at the equator, J4 changes the radial term (P4(0) = 3/8).
    full = gravity_accel_np([radius, 0.0, 0.0], *CONSTANTS, model="j4")[0]
    assert full[0] == pytest.approx(-g0 * (1 + 1.5 * J2 * q**2 - 15 / 8 * J4 * q**4), rel=1e-15)
    assert full[2] == pytest.approx(1.5 * g0 * J3 * q**3, rel=1e-14)
    pole = gravity_accel_np([0.0, 0.0, radius], *CONSTANTS, model="j2")[0]
    assert pole[2] == pytest.approx(-g0 * (1 - 3 * J2 * q**2), rel=1e-15)
    assert np.all(np.abs(pole[:2]) == 0.0)


def test_surface_gravity_magnitudes() -> None:
    """Order-of-magnitude sanity: ~9.81 m/s^2 at the surface, stronger at the pole."""
    equator = np.linalg.norm(gravity_accel_np([RE, 0, 0], *CONSTANTS, model="j4")[0])
    pole = np.linalg.norm(gravity_accel_np([0, 0, RE * (1 - 1 / 298.257223563)], *CONSTANTS))
    assert 9.81 < equator < 9.82 and 9.83 < pole < 9.87


def test_energy_is_conserved_along_a_j4_orbit() -> None:
    """v^2/2 - U is a constant of motion (non-rotating zonal field)."""

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        return np.concatenate([y[3:], gravity_accel_np(y[:3], *CONSTANTS, model="j4")[0]])

    y0 = np.array([RE + 300e3, 0.0, 0.0, 0.0, 5.0e3, 6.0e3])
    sol = solve_ivp(rhs, (0.0, 6000.0), y0, method="DOP853", rtol=1e-12, atol=1e-6)
    energy = 0.5 * np.sum(sol.y[3:] ** 2, axis=0) - gravity_potential_np(
        sol.y[:3].T, *CONSTANTS, model="j4"
    )
    assert np.ptp(energy) < 1e-9 * abs(energy[0])


def test_models_symbolic_mx_and_spec() -> None:
    r = ca.MX.sym("r", 3)
    fn = ca.Function("g", [r], [gravity_from_spec(r, Planet(), "j4")])
    point = np.array([1.0e6, -2.0e6, 6.5e6])
    assert np.allclose(
        np.asarray(fn(point)).ravel(),
        gravity_accel_np(point, *CONSTANTS, model="j4")[0],
        rtol=1e-15,
    )
    # The "j2" model ignores J3/J4.
    a = gravity_accel_np(point, MU, RE, J2, 1.0, 1.0, model="j2")
    assert np.allclose(a, gravity_accel_np(point, *CONSTANTS, model="j2"), rtol=0, atol=0)
    with pytest.raises(ValueError):
        gravity_accel(point, *CONSTANTS, model="j3")
