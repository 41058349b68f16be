"""Zonal-harmonic gravity of the central body (point mass, J2, J2 + J3 + J4).

The potential (Montenbruck & Gill, Satellite Orbits, 2000, sec. 3.2 "Geopotential",
keeping only the zonal terms C_n0 = -J_n; Vallado, Fundamentals of Astrodynamics and
Applications, 4th ed., ch. 8, "gravity field of a central body") is

    U(r) = mu/r * [1 - sum_n J_n (Re/r)^n P_n(u)],    u = z/r = sin(geocentric latitude),

with P_n the Legendre polynomials. The sign convention is ``a = grad U`` (U > 0).
Differentiating term by term, with grad r = r_hat and grad u = (e_z - u r_hat)/r,

    a_n = mu J_n Re^n / r^(n+2) * [((n+1) P_n(u) + u P_n'(u)) r_hat - P_n'(u) e_z],

which for n = 2 is the familiar a_x = -mu x/r^3 [-1.5 J2 (Re/r)^2 (5 u^2 - 1)],
a_z = -mu z/r^3 [-1.5 J2 (Re/r)^2 (5 u^2 - 3)] (the J2 terms given by Vallado). The form has no
division by cos(latitude), so it is regular at the poles.

``r`` may be expressed in any frame whose z axis is the polar axis (I or E); the
acceleration is returned in that same frame. Units: m, s.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import casadi as ca
import numpy as np

MODELS = ("point", "j2", "j4")


def _legendre(n: int, u: Any) -> tuple[Any, Any]:
    """Legendre polynomial P_n(u) and its derivative P_n'(u), n in {2, 3, 4}."""
    u2 = u * u
    if n == 2:
        return 0.5 * (3.0 * u2 - 1.0), 3.0 * u
    if n == 3:
        return 0.5 * u * (5.0 * u2 - 3.0), 0.5 * (15.0 * u2 - 3.0)
    if n == 4:
        return (35.0 * u2 * u2 - 30.0 * u2 + 3.0) / 8.0, 0.5 * u * (35.0 * u2 - 15.0)
    raise ValueError(f"zonal degree {n} not implemented")


def _zonal_terms(model: str, j2: Any, j3: Any, j4: Any) -> list[tuple[int, Any]]:
    """(degree, J_n) pairs kept by a model; ``model`` is a plain Python string."""
    if model == "point":
        return []
    if model == "j2":
        return [(2, j2)]
    if model == "j4":
        return [(2, j2), (3, j3), (4, j4)]
    raise ValueError(f"gravity model must be one of {MODELS}, got {model!r}")


def gravity_accel(r: Any, mu: Any, re: Any, j2: Any, j3: Any, j4: Any, model: str = "j2") -> Any:
    """Gravitational acceleration [m/s^2] (3x1) at position r [m] (3x1, z = polar axis).

    mu [m^3/s^2], re: reference (equatorial) radius [m], j2/j3/j4 [-]; ``model`` is
    "point" | "j2" | "j4" (the last includes J3). Unused coefficients are ignored.
    """
    terms = _zonal_terms(model, j2, j3, j4)
    x, y, z = r[0], r[1], r[2]
    r2 = x * x + y * y + z * z
    rn = ca.sqrt(r2)
    r_hat = ca.vertcat(x, y, z) / rn
    u = z / rn
    radial = -mu / r2  # coefficient of r_hat
    polar = 0.0  # coefficient of e_z
    ratio = re / rn
    for n, jn in terms:
        pn, dpn = _legendre(n, u)
        k = mu / r2 * jn * ratio**n
        radial = radial + k * ((n + 1) * pn + u * dpn)
        polar = polar - k * dpn
    return radial * r_hat + ca.vertcat(0.0, 0.0, polar)


def gravity_potential(
    r: Any, mu: Any, re: Any, j2: Any, j3: Any, j4: Any, model: str = "j2"
) -> Any:
    """Gravitational potential U [m^2/s^2] at r [m], sign such that a = grad U (U > 0).

    Same arguments and models as ``gravity_accel``; the specific mechanical energy of
    a trajectory in the inertial frame is v^2/2 - U.
    """
    terms = _zonal_terms(model, j2, j3, j4)
    x, y, z = r[0], r[1], r[2]
    rn = ca.sqrt(x * x + y * y + z * z)
    u = z / rn
    series = 1.0
    for n, jn in terms:
        pn, _ = _legendre(n, u)
        series = series - jn * (re / rn) ** n * pn
    return mu / rn * series


def gravity_from_spec(r: Any, planet: Any, model: str) -> Any:
    """``gravity_accel`` with the constants of an ``engine.spec.environment.Planet``."""
    return gravity_accel(
        r, planet.mu_m3_s2, planet.equatorial_radius_m, planet.j2, planet.j3, planet.j4, model
    )


@cache
def _gravity_function(model: str) -> ca.Function:
    r = ca.SX.sym("r", 3)
    mu, re, j2, j3, j4 = (ca.SX.sym(n) for n in ("mu", "re", "j2", "j3", "j4"))
    args = (r, mu, re, j2, j3, j4)
    return ca.Function(
        f"gravity_{model}",
        list(args),
        [gravity_accel(*args, model), gravity_potential(*args, model)],
        ["r", "mu", "re", "j2", "j3", "j4"],
        ["accel", "potential"],
    )


def gravity_accel_np(
    r_N3: Any, mu: float, re: float, j2: float, j3: float, j4: float, model: str = "j2"
) -> np.ndarray:
    """numpy wrapper of gravity_accel: positions N x 3 (or 3,) [m] -> accelerations N x 3."""
    r = np.atleast_2d(np.asarray(r_N3, float))
    accel, _ = _gravity_function(model)(r.T, mu, re, j2, j3, j4)
    return np.asarray(accel).T


def gravity_potential_np(
    r_N3: Any, mu: float, re: float, j2: float, j3: float, j4: float, model: str = "j2"
) -> np.ndarray:
    """numpy wrapper of gravity_potential: positions N x 3 (or 3,) [m] -> potentials (N,)."""
    r = np.atleast_2d(np.asarray(r_N3, float))
    _, potential = _gravity_function(model)(r.T, mu, re, j2, j3, j4)
    return np.asarray(potential).ravel()
