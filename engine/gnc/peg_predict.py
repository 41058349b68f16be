"""Cutoff-state predictor of Powered Explicit Guidance: thrust and gravity integrals.

The predictor integrates, along the planned powered arc, the commanded thrust direction
u(t) = unit(lambda + lambda_dot (t - t_lambda)) and the gravity g(r(t)):

    v_thrust = int_0^T a u dt,   r_thrust = int_0^T (T - t) a u dt,
    v_grav   = int_0^T g dt,     r_grav   = int_0^T (T - t) g dt.

UPFG (Jaggers, AIAA 77-1051, 1977) expands the normalisation of u to second order in the
turning angle; in a lofted ascent (a 370 s burn turning 130 deg) that made the iteration
diverge, lambda_dot growing without bound. We integrate u instead, by composite
Gauss-Legendre quadrature in the ideal velocity nu = -ve ln(1 - t / tau) of each stage
(a dt = d nu), in which the thrust-acceleration growth near burnout disappears and only the
turning of u limits the accuracy (same case, cutoff state against an RK4 flight of the law:
6 nodes 9 km / 65 m/s, 6 x 2 nodes 0.1 km / 0.8 m/s, 6 x 3 nodes 1.5 m, 8 x 4 nodes 6 mm). The double integrals use the spectral cumulative integration
matrix of the same nodes (Lagrange interpolant), piece after piece.

Gravity (our choice of predictor): a central body plus J2 (``gravity_point_j2``) or any
callable, evaluated at the same nodes on the predicted path
r(t) = r + v t + int_0^t (t - s) (a u + g) ds. The node gravities are those of the previous
pass, a Picard iteration that converges along with the PEG iteration itself (contraction about
|grad g| T^2 / 10, 0.05 for a 400 s burn).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np


def gravity_point_j2(r: np.ndarray, mu: float, re: float, j2: float) -> np.ndarray:
    """Central + J2 gravity [m/s^2] at r (3, ...) [m] (components first), z the polar axis.

    Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., sec. 8.7 (J2 terms):
    a = -mu r / |r|^3 + 1.5 J2 mu Re^2 / |r|^5 [(5 u^2 - 1) x, (5 u^2 - 1) y, (5 u^2 - 3) z],
    u = z / |r|. This numpy copy is the guidance's own onboard model (a predictor, cheap over a
    batch); the simulator's gravity stays in ``engine.environment.gravity``.
    """
    x, y, z = r[0], r[1], r[2]
    r2 = x * x + y * y + z * z
    inv_r3 = 1.0 / (r2 * np.sqrt(r2))
    k0 = -mu * inv_r3
    if j2 == 0.0:
        return np.stack([k0 * x, k0 * y, k0 * z])
    k2 = 1.5 * j2 * mu * re * re * inv_r3 / r2
    radial = k0 + k2 * (5.0 * z * z / r2 - 1.0)
    return np.stack([radial * x, radial * y, (radial - 2.0 * k2) * z])


@cache
def quadrature(q: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes x (q,) on [0, 1], weights w (q,) (sum 1) and the matrix C (q, q)
    with int_0^x_i f(u) du ~ sum_j C[i, j] f(x_j), exact for polynomials of degree < q."""
    x, w = np.polynomial.legendre.leggauss(q)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    powers = np.arange(q)
    basis = np.linalg.inv(x[:, None] ** powers[None, :])  # column j: Lagrange polynomial j
    c = (x[:, None] ** (powers[None, :] + 1) / (powers + 1)[None, :]) @ basis
    for arr in (x, w, c):
        arr.setflags(write=False)
    return x, w, c


@dataclass(frozen=True)
class Grid:
    """Quadrature nodes over the remaining burns of a plan.

    Layout, for speed over a batch (the batch axis last, so numpy's inner loops run over it):
    scalars at the nodes are (q, P, N) and vectors (3, q, P, N), components first;
    P = stages * segments pieces. s: node times from now [s]; span: ideal velocity of each
    piece (P, N) [m/s] (its nu extent); dt_dnu: dt / d nu = 1 / a at the nodes [s^2/m];
    weights (q,) and cumulative_matrix (q, q): ``quadrature``.
    """

    s: np.ndarray
    span: np.ndarray
    dt_dnu: np.ndarray
    weights: np.ndarray
    cumulative_matrix: np.ndarray

    def _pieces(self, f: np.ndarray) -> np.ndarray:
        """int f d nu over each piece, (3, P, N)."""
        q = f.shape[1]
        return (self.weights @ f.reshape(3, q, -1)).reshape(f.shape[:1] + f.shape[2:]) * self.span

    def total(self, f: np.ndarray) -> np.ndarray:
        """int f d nu over the whole plan: f (3, q, P, N) -> (N, 3)."""
        return self._pieces(f).sum(axis=1).T

    def cumulative(self, f: np.ndarray) -> np.ndarray:
        """int_0^s f d nu at every node: f (3, q, P, N) -> (3, q, P, N)."""
        q = f.shape[1]
        inner = (self.cumulative_matrix @ f.reshape(3, q, -1)).reshape(f.shape) * self.span
        if f.shape[2] == 1:
            return inner
        pieces = self._pieces(f)
        return inner + (np.cumsum(pieces, axis=1) - pieces)[:, None]


def make_grid(ve: np.ndarray, tau: np.ndarray, burn: np.ndarray, q: int,
              segments: int = 1) -> Grid:
    """Nodes of the plan: stages of exhaust velocity ve, tau = m ve / F and burn times (N, S).

    Each stage's ideal-velocity span is cut into ``segments`` equal pieces of q Gauss nodes
    (composite quadrature); the pieces follow one another along the P axis.
    """
    x, w, c = quadrature(q)
    ve, tau, burn = ve.T, tau.T, burn.T  # (S, N)
    span = -ve * np.log1p(-burn / tau)
    n_stages, n = burn.shape
    offsets = (x[:, None] + np.arange(segments)[None, :]) / segments  # (q, segments)
    nu = span[None, :, None, :] * offsets[:, None, :, None]  # (q, S, segments, N)
    ve4, tau4 = ve[None, :, None, :], tau[None, :, None, :]
    local = -tau4 * np.expm1(-nu / ve4)
    start = (np.cumsum(burn, axis=0) - burn)[None, :, None, :]
    shape = (q, n_stages * segments, n)
    piece = np.repeat(span / segments, segments, axis=0)
    return Grid((start + local).reshape(shape), piece, ((tau4 - local) / ve4).reshape(shape),
                w, c)


def steering(grid: Grid, lam: np.ndarray, lam_dot: np.ndarray, t_lam: np.ndarray) -> np.ndarray:
    """Unit thrust direction unit(lam + lam_dot (t - t_lam)) at the nodes, (3, q, P, N)."""
    dt = grid.s - t_lam
    u = lam.T[:, None, None, :] + lam_dot.T[:, None, None, :] * dt
    return u / np.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
