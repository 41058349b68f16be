"""Classical orbital elements from an inertial state, casadi-compatible.

Algorithm: Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., sec. 2.5
(RV2COE, Algorithm 9), rewritten with atan2 forms so that every angle is defined on
its full circle without acos quadrant checks:

    h = r x v,  n = z x h,  e_vec = v x h / mu - r/|r|,  p = |h|^2/mu,
    a = 1 / (2/|r| - |v|^2/mu),  i = atan2(|h_xy|, h_z),  raan = atan2(n_y, n_x),
    argp = angle from n to e_vec about h,  u = angle from n to r about h,  nu = u - argp.

Singular cases, guarded with if_else so that values and derivatives stay finite:

* equatorial (sin i < ``EQUATORIAL_TOL``, i = 0 or pi): the node line is taken along
  the x axis, so raan = 0 and argp becomes the longitude of periapsis measured in the
  orbit plane from x (about h).
* circular (e < ``CIRCULAR_TOL``): argp = 0, so nu is the argument of latitude u
  (the true longitude when also equatorial).

With these conventions ``state_from_elements`` rebuilds r and v in every case.
``r`` and ``v`` must be in a frame whose z axis is the polar axis (the inertial
frame I for osculating elements). Units: m, m/s, rad (any consistent length unit
works when ``mu`` matches).
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

CIRCULAR_TOL = 1e-10
EQUATORIAL_TOL = 1e-10
_TWO_PI = 2.0 * math.pi


class OrbitalElements(NamedTuple):
    """Osculating elements (casadi expressions). Angles in rad in [0, 2pi), i in [0, pi]."""

    a: Any  # semi-major axis [m], negative for hyperbolic orbits, inf if parabolic
    e: Any  # eccentricity [-]
    i: Any  # inclination [rad]
    raan: Any  # right ascension (longitude) of the ascending node [rad]
    argp: Any  # argument of periapsis [rad]
    nu: Any  # true anomaly [rad]
    rp: Any  # periapsis radius p/(1+e) [m]
    ra: Any  # apoapsis radius p/(1-e) [m] (inf if parabolic, negative if hyperbolic)
    p: Any  # semi-latus rectum [m]
    h_vec: Any  # specific angular momentum r x v [m^2/s] (3x1)
    e_vec: Any  # eccentricity vector (3x1), points to periapsis


def _col(x: Any) -> Any:
    """A 3x1 casadi column from a casadi vector or a length-3 sequence/array."""
    return ca.vertcat(x[0], x[1], x[2])


def _safe_sqrt(s: Any) -> Any:
    """sqrt(s) for s >= 0 whose derivative is 0 (not NaN) at s = 0."""
    positive = s > 0
    return ca.if_else(positive, ca.sqrt(ca.if_else(positive, s, 1.0)), 0.0)


def _wrap_2pi(angle: Any) -> Any:
    """Map an angle in (-2pi, 2pi) to [0, 2pi)."""
    return ca.fmod(angle + _TWO_PI, _TWO_PI)


def _angle_about(axis: Any, axis_norm: Any, a: Any, b: Any) -> Any:
    """Signed angle from a to b about axis (right-handed), in (-pi, pi]."""
    return ca.atan2(ca.dot(ca.cross(a, b), axis), ca.dot(a, b) * axis_norm)


def orbital_elements(r: Any, v: Any, mu: Any) -> OrbitalElements:
    """Osculating elements from position r [m] and velocity v [m/s] (3x1), mu [m^3/s^2].

    Returns an ``OrbitalElements`` named tuple (``._asdict()`` for a dict). See the
    module docstring for the equatorial and circular conventions.
    """
    r, v = _col(r), _col(v)
    r_norm = ca.sqrt(ca.dot(r, r))
    h = ca.cross(r, v)
    h_norm = ca.sqrt(ca.dot(h, h))
    e_vec = ca.cross(v, h) / mu - r / r_norm
    e = _safe_sqrt(ca.dot(e_vec, e_vec))
    p = ca.dot(h, h) / mu
    a = 1.0 / (2.0 / r_norm - ca.dot(v, v) / mu)
    h_xy2 = h[0] * h[0] + h[1] * h[1]
    inclination = ca.atan2(_safe_sqrt(h_xy2), h[2])
    inclined = h_xy2 > EQUATORIAL_TOL**2 * ca.dot(h, h)
    node = ca.if_else(inclined, ca.vertcat(-h[1], h[0], 0.0), ca.vertcat(h_norm, 0.0, 0.0))
    raan = _wrap_2pi(ca.atan2(node[1], node[0]))
    periapsis_dir = ca.if_else(e > CIRCULAR_TOL, e_vec, node)
    argp = _wrap_2pi(_angle_about(h, h_norm, node, periapsis_dir))
    arg_latitude = _wrap_2pi(_angle_about(h, h_norm, node, r))
    nu = _wrap_2pi(arg_latitude - argp)
    return OrbitalElements(
        a=a,
        e=e,
        i=inclination,
        raan=raan,
        argp=argp,
        nu=nu,
        rp=p / (1.0 + e),
        ra=p / (1.0 - e),
        p=p,
        h_vec=h,
        e_vec=e_vec,
    )


def perigee_apogee_altitudes(r: Any, v: Any, mu: Any, re: Any) -> tuple[Any, Any]:
    """(perigee altitude, apogee altitude) [m] above the equatorial radius re [m].

    r [m], v [m/s] inertial, mu [m^3/s^2]. The apogee altitude is inf for a parabola
    and negative for a hyperbola (as ra).
    """
    elements = orbital_elements(r, v, mu)
    return elements.rp - re, elements.ra - re


def _rotate_perifocal(vec: Any, i: Any, raan: Any, argp: Any) -> Any:
    """R3(-raan) R1(-i) R3(-argp) vec: perifocal (x to periapsis) to inertial."""
    co, so = ca.cos(raan), ca.sin(raan)
    ci, si = ca.cos(i), ca.sin(i)
    cw, sw = ca.cos(argp), ca.sin(argp)
    x = cw * vec[0] - sw * vec[1]
    y = sw * vec[0] + cw * vec[1]
    y, z = ci * y - si * vec[2], si * y + ci * vec[2]
    return ca.vertcat(co * x - so * y, so * x + co * y, z)


def state_from_elements(
    a: Any, e: Any, i: Any, raan: Any, argp: Any, nu: Any, mu: Any
) -> tuple[Any, Any]:
    """Inertial (r [m], v [m/s]) from elements (a [m], e, angles [rad]), mu [m^3/s^2].

    Vallado (4th ed.) sec. 2.6, COE2RV (Algorithm 10); valid for elliptic and
    hyperbolic orbits (not parabolic, p = a(1 - e^2)), and for the equatorial and
    circular conventions of ``orbital_elements``.
    """
    p = a * (1.0 - e * e)
    cn, sn = ca.cos(nu), ca.sin(nu)
    radius = p / (1.0 + e * cn)
    speed = ca.sqrt(mu / p)
    r_pf = ca.vertcat(radius * cn, radius * sn, 0.0)
    v_pf = ca.vertcat(-speed * sn, speed * (e + cn), 0.0)
    return _rotate_perifocal(r_pf, i, raan, argp), _rotate_perifocal(v_pf, i, raan, argp)


@cache
def _elements_function() -> ca.Function:
    r, v, mu = ca.SX.sym("r", 3), ca.SX.sym("v", 3), ca.SX.sym("mu")
    elements = orbital_elements(r, v, mu)
    names = list(OrbitalElements._fields)
    return ca.Function("orbital_elements", [r, v, mu], list(elements), ["r", "v", "mu"], names)


def orbital_elements_np(r_N3: Any, v_N3: Any, mu: float) -> dict[str, np.ndarray]:
    """numpy wrapper of orbital_elements: N x 3 (or 3,) r [m], v [m/s] -> dict of arrays.

    Scalars come back with shape (N,), ``h_vec`` and ``e_vec`` with shape (N, 3).
    """
    r = np.atleast_2d(np.asarray(r_N3, float))
    v = np.atleast_2d(np.asarray(v_N3, float))
    r, v = np.broadcast_arrays(r, v)
    out = _elements_function()(r=r.T, v=v.T, mu=mu)
    result = {}
    for name in OrbitalElements._fields:
        value = np.asarray(out[name])
        result[name] = value.T if value.shape[0] == 3 else value.ravel()
    return result
