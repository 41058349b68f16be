"""Reference frames: geodetic, Earth-fixed (E), inertial (I) and local north-east-down (N).

Every function is written with casadi operations, so it accepts casadi SX/MX/DM
column vectors (3x1) and scalars as well as plain floats, and can be code-generated.
The ``*_np`` wrappers evaluate a cached ``casadi.Function`` on numpy input, one
point per row (N x 3 arrays).

Frames (see the project conventions):

* E: Earth-centred Earth-fixed, z along the polar axis.
* I: inertial, axes fixed at lift-off and coinciding with E at mission time t = 0;
  E rotates about z at ``omega``, ``r_E = R3(omega t) r_I``.
* N: local north-east-down at a geodetic latitude and longitude.

Units: m, s, rad.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import casadi as ca
import numpy as np

# Number of Bowring iterations in ecef_to_geodetic. Measured over h in [-5 km, 40000 km]
# at all latitudes: one iteration leaves up to 8e-9 rad, two reach rounding level
# (3e-16 rad); the third is a cheap safety margin.
_BOWRING_ITERATIONS = 3


def _normalize2(c: Any, s: Any) -> tuple[Any, Any]:
    """Return (c, s) / |(c, s)| (cosine and sine of atan2(s, c)) without trig functions."""
    inv = 1.0 / ca.sqrt(c * c + s * s)
    return c * inv, s * inv


def geodetic_to_ecef(lat: Any, lon: Any, h: Any, a: Any, f: Any) -> Any:
    """Geodetic latitude/longitude [rad] and ellipsoidal height [m] to r_E [m] (3x1).

    ``a`` is the equatorial radius [m] and ``f`` the flattening [-]. Standard formula,
    e.g. NIMA TR8350.2 (3rd ed.), eq. 4-14, or Vallado (4th ed.), sec. 3.2.
    """
    e2 = f * (2.0 - f)
    sin_lat = ca.sin(lat)
    cos_lat = ca.cos(lat)
    n_radius = a / ca.sqrt(1.0 - e2 * sin_lat * sin_lat)  # prime-vertical radius
    return ca.vertcat(
        (n_radius + h) * cos_lat * ca.cos(lon),
        (n_radius + h) * cos_lat * ca.sin(lon),
        (n_radius * (1.0 - e2) + h) * sin_lat,
    )


def ecef_to_geodetic(r_E: Any, a: Any, f: Any) -> tuple[Any, Any, Any]:
    """r_E [m] to (geodetic latitude [rad], longitude [rad], ellipsoidal height [m]).

    Bowring's method (Bowring 1976, Survey Review 23(181); iterated as in Bowring 1985),
    a fixed number of iterations on the parametric latitude, carried as (cos, sin)
    pairs so that no tangent or division by cos(lat) appears: the poles are regular.
    The height uses ``h = p cos(lat) + z sin(lat) - a sqrt(1 - e2 sin^2 lat)``, which is
    stationary in lat (so latitude errors enter only at second order) and well
    conditioned at every latitude. Longitude is set to 0 on the polar axis, where it is
    undefined; value and derivatives stay finite on the axis (guards). Valid outside the
    evolute of the ellipse (more than about e2*a = 43 km from the centre).
    """
    x, y, z = r_E[0], r_E[1], r_E[2]
    b = a * (1.0 - f)
    e2 = f * (2.0 - f)
    ep2 = e2 / ((1.0 - f) * (1.0 - f))
    p2 = x * x + y * y
    off_axis = p2 > 0
    # Distance to the axis; guarded so that derivatives on the axis are finite (there
    # lat is a cone in (x, y), so 0 is returned as its subgradient; h is smooth).
    p = ca.if_else(off_axis, ca.sqrt(ca.if_else(off_axis, p2, 1.0)), 0.0)
    cos_beta, sin_beta = _normalize2((1.0 - f) * p, z)  # initial parametric latitude
    num, den = z, p
    for _ in range(_BOWRING_ITERATIONS):
        num = z + ep2 * b * sin_beta * sin_beta * sin_beta
        den = p - e2 * a * cos_beta * cos_beta * cos_beta
        cos_lat, sin_lat = _normalize2(den, num)
        cos_beta, sin_beta = _normalize2(cos_lat, (1.0 - f) * sin_lat)
    lat = ca.atan2(num, den)
    h = p * cos_lat + z * sin_lat - a * ca.sqrt(1.0 - e2 * sin_lat * sin_lat)
    lon = ca.if_else(off_axis, ca.atan2(y, ca.if_else(off_axis, x, 1.0)), 0.0)
    return lat, lon, h


def _rotate_z(v: Any, angle: Any) -> Any:
    """R3(angle) v = [[c, s, 0], [-s, c, 0], [0, 0, 1]] v (passive rotation)."""
    c = ca.cos(angle)
    s = ca.sin(angle)
    return ca.vertcat(c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2])


def _omega_cross(omega: Any, v: Any) -> Any:
    """[0, 0, omega] x v."""
    return ca.vertcat(-omega * v[1], omega * v[0], 0.0 * v[2])


def inertial_to_ecef(r_I: Any, t: Any, omega: Any) -> Any:
    """Position r_I [m] at mission time t [s] to r_E [m]; omega [rad/s] is the rotation rate."""
    return _rotate_z(r_I, omega * t)


def ecef_to_inertial(r_E: Any, t: Any, omega: Any) -> Any:
    """Position r_E [m] at mission time t [s] to r_I [m]; omega [rad/s] is the rotation rate."""
    return _rotate_z(r_E, -omega * t)


def velocity_inertial_to_ecef(r_I: Any, v_I: Any, t: Any, omega: Any) -> Any:
    """Inertial velocity v_I [m/s] at r_I [m], time t [s] to v_E = R (v_I - omega x r_I) [m/s]."""
    return _rotate_z(v_I - _omega_cross(omega, r_I), omega * t)


def velocity_ecef_to_inertial(r_E: Any, v_E: Any, t: Any, omega: Any) -> Any:
    """Earth-relative velocity v_E [m/s] at r_E [m], time t [s] to v_I = R^T (v_E + omega x r_E)."""
    return _rotate_z(v_E + _omega_cross(omega, r_E), -omega * t)


def ned_rotation(lat: Any, lon: Any) -> Any:
    """C_NE (3x3): rows are the north, east and down unit vectors expressed in E.

    ``v_N = C_NE @ v_E``; lat is geodetic latitude [rad], lon longitude [rad].
    """
    sl, cl = ca.sin(lat), ca.cos(lat)
    so, co = ca.sin(lon), ca.cos(lon)
    return ca.vertcat(
        ca.horzcat(-sl * co, -sl * so, cl),
        ca.horzcat(-so, co, 0.0 * lat),
        ca.horzcat(-cl * co, -cl * so, -sl),
    )


def great_circle_distance(lat0: Any, lon0: Any, lat: Any, lon: Any, radius: Any) -> Any:
    """Great-circle distance [m] on a sphere of ``radius`` [m] between two points [rad].

    atan2 form of the Vincenty/haversine formula (well conditioned for small and for
    antipodal separations). The square root is guarded so that the value and its
    derivative are finite (zero) at zero separation.
    """
    dlon = lon - lon0
    s0, c0 = ca.sin(lat0), ca.cos(lat0)
    s1, c1 = ca.sin(lat), ca.cos(lat)
    cross_e = c1 * ca.sin(dlon)
    cross_n = c0 * s1 - s0 * c1 * ca.cos(dlon)
    sin2 = cross_e * cross_e + cross_n * cross_n
    positive = sin2 > 0
    sin_angle = ca.if_else(positive, ca.sqrt(ca.if_else(positive, sin2, 1.0)), 0.0)
    cos_angle = s0 * s1 + c0 * c1 * ca.cos(dlon)
    return radius * ca.atan2(sin_angle, cos_angle)


@cache
def _geodetic_to_ecef_function() -> ca.Function:
    lat, lon, h, a, f = (ca.SX.sym(n) for n in ("lat", "lon", "h", "a", "f"))
    return ca.Function(
        "geodetic_to_ecef", [lat, lon, h, a, f], [geodetic_to_ecef(lat, lon, h, a, f)]
    )


@cache
def _ecef_to_geodetic_function() -> ca.Function:
    r_E = ca.SX.sym("r_E", 3)
    a, f = ca.SX.sym("a"), ca.SX.sym("f")
    lat, lon, h = ecef_to_geodetic(r_E, a, f)
    return ca.Function("ecef_to_geodetic", [r_E, a, f], [lat, lon, h])


def geodetic_to_ecef_np(lat: Any, lon: Any, h: Any, a: float, f: float) -> np.ndarray:
    """numpy wrapper of geodetic_to_ecef: arrays of length N (rad, rad, m) -> N x 3 [m]."""
    lat_, lon_, h_ = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(v, float)) for v in (lat, lon, h))
    )
    out = _geodetic_to_ecef_function()(lat_[None, :], lon_[None, :], h_[None, :], a, f)
    return np.asarray(out).T


def ecef_to_geodetic_np(
    r_E_N3: Any, a: float, f: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """numpy wrapper of ecef_to_geodetic: N x 3 (or 3,) [m] -> (lat [rad], lon [rad], h [m]) arrays."""
    r = np.atleast_2d(np.asarray(r_E_N3, float))
    lat, lon, h = _ecef_to_geodetic_function()(r.T, a, f)
    return tuple(np.asarray(v).ravel() for v in (lat, lon, h))
