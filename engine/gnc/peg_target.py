"""Cutoff targets of Powered Explicit Guidance and the desired cutoff state.

A target fixes, at cutoff, the radius [m], the inertial speed [m/s], the flight-path angle
[rad] (above the local horizontal) and the unit normal of the target orbital plane in the
inertial frame I (along the orbit's angular momentum r x v). The downrange position at cutoff
is free (as in UPFG). With ``cutoff = "current_radius"`` the radius is free too, and the speed
and flight-path angle are those of the target orbit (semi-major axis, eccentricity) at the
radius reached at cutoff: a circularisation or orbit-shaping burn.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

log = logging.getLogger(__name__)

CUTOFF_MODES = ("fixed", "current_radius")


def _finite(value: Any, path: str, ndim: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim not in (ndim, ndim + 1):
        raise ValueError(f"{path}: must have {ndim} or {ndim + 1} dimensions, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{path}: must be finite")
    return arr


@dataclass(frozen=True)
class PegTarget:
    """Cutoff conditions; each field a scalar (or (3,) vector) or an array over the batch N.

    radius_m, speed_m_s, fpa_rad: the cutoff state (radius and speed ignored as inputs when
    cutoff == "current_radius", where they are recomputed from sma_m and eccentricity);
    normal_I: unit normal of the target plane in I, (3,) or (N, 3).
    """

    radius_m: Any
    speed_m_s: Any
    fpa_rad: Any
    normal_I: Any
    cutoff: str = "fixed"
    sma_m: Any = None
    eccentricity: Any = None

    def __post_init__(self) -> None:
        radius = _finite(self.radius_m, "target.radius_m", 0)
        speed = _finite(self.speed_m_s, "target.speed_m_s", 0)
        fpa = _finite(self.fpa_rad, "target.fpa_rad", 0)
        normal = _finite(self.normal_I, "target.normal_I", 1)
        if np.any(radius <= 0):
            raise ValueError("target.radius_m: must be > 0")
        if np.any(speed <= 0):
            raise ValueError("target.speed_m_s: must be > 0")
        if np.any(np.abs(fpa) >= math.pi / 2):
            raise ValueError("target.fpa_rad: must be in (-pi/2, pi/2)")
        if normal.shape[-1] != 3 or np.any(np.abs(np.linalg.norm(normal, axis=-1) - 1) > 1e-6):
            raise ValueError("target.normal_I: must be a unit 3-vector (or N of them)")
        if self.cutoff not in CUTOFF_MODES:
            raise ValueError(f"target.cutoff: must be one of {CUTOFF_MODES}, got {self.cutoff!r}")
        if self.cutoff == "current_radius":
            if self.sma_m is None or self.eccentricity is None:
                raise ValueError("target.sma_m: required (with eccentricity) for current_radius")
            if np.any(_finite(self.sma_m, "target.sma_m", 0) <= 0):
                raise ValueError("target.sma_m: must be > 0 (elliptic target orbit)")
            ecc = _finite(self.eccentricity, "target.eccentricity", 0)
            if np.any((ecc < 0) | (ecc >= 1)):
                raise ValueError("target.eccentricity: must be in [0, 1)")

    def arrays(self, n: int) -> dict[str, np.ndarray]:
        """Fields broadcast to the batch: scalars to (n,), the normal to (n, 3)."""
        def b(x: Any) -> np.ndarray:  # a scalar by np.full: a quarter of broadcast_to's time
            arr = np.asarray(x, float)
            return np.full(n, arr) if arr.ndim == 0 else np.broadcast_to(arr, (n,))

        try:
            out = {"radius_m": b(self.radius_m), "speed_m_s": b(self.speed_m_s),
                   "fpa_rad": b(self.fpa_rad),
                   "normal_I": np.broadcast_to(np.asarray(self.normal_I, float), (n, 3))}
            if self.cutoff == "current_radius":
                out["sma_m"], out["eccentricity"] = b(self.sma_m), b(self.eccentricity)
        except ValueError:
            raise ValueError(f"target: every array field must have the batch size {n}") from None
        return out


def plane_normal(inclination_rad: Any, raan_rad: Any) -> np.ndarray:
    """Unit angular-momentum direction of a plane, (..., 3): (sin i sin O, -sin i cos O, cos i)."""
    i, o = np.asarray(inclination_rad, float), np.asarray(raan_rad, float)
    return np.stack([np.sin(i) * np.sin(o), -np.sin(i) * np.cos(o), np.cos(i) + 0 * o], axis=-1)


def _raan_through(r_I: np.ndarray, v_I: np.ndarray, inc: float) -> np.ndarray:
    """RAAN [rad] (N,) of the plane of inclination inc containing r_I, nearest r x v.

    n . r = 0 gives sin(RAAN - alpha) = -z cos(i) / (rho sin(i)) with alpha the right
    ascension of r and rho its distance from the z axis: two nodes, of which the one whose
    normal is closer to the current angular momentum is kept.
    """
    x, y, z = r_I[:, 0], r_I[:, 1], r_I[:, 2]
    rho, alpha = np.hypot(x, y), np.arctan2(y, x)
    k = -z * math.cos(inc) / np.maximum(rho * math.sin(inc), 1e-300)
    if np.any(np.abs(k) > 1):
        log.warning("target plane: |latitude| exceeds the inclination for %d sample(s); "
                    "using the plane closest to the position", int(np.sum(np.abs(k) > 1)))
    s = np.arcsin(np.clip(k, -1.0, 1.0))
    candidates = np.stack([alpha + s, alpha + math.pi - s], axis=1)  # (N, 2)
    normals = plane_normal(inc, candidates)  # (N, 2, 3)
    h = np.cross(r_I, v_I)
    best = np.argmax(np.einsum("nkj,nj->nk", normals, h), axis=1)
    return candidates[np.arange(len(best)), best]


def target_from_orbit(
    perigee_alt_m: float,
    apogee_alt_m: float,
    inclination_deg: float,
    mu: float,
    equatorial_radius_m: float,
    r_I: Any,
    v_I: Any,
    raan_deg: float | None = None,
    cutoff: str = "perigee",
) -> PegTarget:
    """Target for insertion into an orbit given by its perigee and apogee altitudes [m].

    cutoff "perigee": at the perigee (vis-viva speed, fpa 0); "current_radius": the orbit's
    speed and fpa at the radius reached at cutoff. The plane has the given inclination and
    either the RAAN (deg, in I from its x axis, the lift-off meridian) or, if raan_deg is None,
    contains the current position r_I (3,) or (N, 3) [m], with the node that puts its normal
    nearest the current angular momentum r_I x v_I.
    """
    if not (perigee_alt_m > 0):
        raise ValueError("target.perigee_alt_m: must be > 0")
    if not (apogee_alt_m >= perigee_alt_m):
        raise ValueError("target.apogee_alt_m: must be >= perigee_alt_m")
    if not (0.0 <= inclination_deg <= 180.0):
        raise ValueError("target.inclination_deg: must be in [0, 180]")
    if cutoff not in ("perigee", "current_radius"):
        raise ValueError(f"target.cutoff: must be 'perigee' or 'current_radius', got {cutoff!r}")
    r = np.atleast_2d(np.asarray(r_I, float))
    v = np.atleast_2d(np.asarray(v_I, float))
    rp, ra = equatorial_radius_m + perigee_alt_m, equatorial_radius_m + apogee_alt_m
    sma, ecc = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    inc = math.radians(inclination_deg)
    raan = np.full(r.shape[0], math.radians(raan_deg)) if raan_deg is not None else (
        _raan_through(r, v, inc))
    normal = plane_normal(inc, raan)
    if np.asarray(r_I).ndim == 1:
        normal = normal[0]
    speed = math.sqrt(mu * (2.0 / rp - 1.0 / sma))
    if cutoff == "perigee":
        return PegTarget(rp, speed, 0.0, normal)
    return PegTarget(rp, speed, 0.0, normal, "current_radius", sma, ecc)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (N, 3) arrays (cheaper than np.cross for small batches)."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


def desired_state(target: dict[str, np.ndarray], r_p: np.ndarray, v_p: np.ndarray,
                  mu: float) -> tuple[np.ndarray, ...]:
    """Desired cutoff position and velocity given the predicted cutoff state (N, 3).

    The cutoff position is the predicted one projected into the target plane and scaled to the
    target radius (downrange free); in current_radius mode the radius is the predicted one, the
    speed is the vis-viva speed of the target semi-major axis there and the fpa that of the
    target angular momentum (0 where the radius lies outside [perigee, apogee]; its sign that of
    the predicted radial velocity). Returns (r_d, v_d, r_hat, downrange unit i_z), each (N, 3).
    """
    n_hat = target["normal_I"]
    in_plane = r_p - np.einsum("ij,ij->i", r_p, n_hat)[:, None] * n_hat
    r_hat = in_plane / np.sqrt(np.einsum("ij,ij->i", in_plane, in_plane))[:, None]
    i_z = _cross(n_hat, r_hat)
    if "sma_m" in target:
        radius = np.sqrt(np.einsum("ij,ij->i", r_p, r_p))
        sma, ecc = target["sma_m"], target["eccentricity"]
        speed = np.sqrt(mu * np.maximum(2.0 / radius - 1.0 / sma, 0.0))
        cos_fpa = np.minimum(np.sqrt(mu * sma * (1 - ecc * ecc)) / (radius * speed), 1.0)
        sign = np.where(np.einsum("ij,ij->i", r_p, v_p) < 0, -1.0, 1.0)
        fpa = sign * np.arccos(cos_fpa)
    else:
        radius, speed, fpa = target["radius_m"], target["speed_m_s"], target["fpa_rad"]
    v_d = speed[:, None] * (np.sin(fpa)[:, None] * r_hat + np.cos(fpa)[:, None] * i_z)
    return radius[:, None] * r_hat, v_d, r_hat, i_z
