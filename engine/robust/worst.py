"""Worst cases: the parameter vector in the box that minimizes each margin at one point.

For each margin (``engine.robust.margins``; the low gain margin is maximized, towards 0 dB)
the worst of the samples and the checked vertices is the first candidate. If it is not a
first-order minimum on the box (the projected implicit-function gradient of
``margins.gradient`` is not zero: a margin that is monotone on the box has its minimum at the
vertex the gradient signs point to, and stops here), a bounded quasi-Newton search (L-BFGS-B,
in box coordinates u in [0, 1]^P, ``MAX_ITERATIONS``) runs from two starts: that candidate
and the nominal point. The result is checked against the
box's vertices: all 2^P of them for P <= ``ALL_VERTICES`` parameters, otherwise
``VERTEX_SAMPLE`` vertices drawn with the analysis seed (always with the all-low and all-high
corners). The worst case reported is the worst of the searches, the vertices and the samples,
with its source; its value is the margin of ``loop_margins`` at that vector (the one a
re-linearization gives).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from .margins import Loops, gradient, margins, perturbations, sign

ALL_VERTICES = 6  #: up to this many parameters every vertex is checked
VERTEX_SAMPLE = 64  #: vertices checked beyond that
MAX_ITERATIONS = 8  #: quasi-Newton iterations per start


def vertices(lower: np.ndarray, upper: np.ndarray, seed: int = 0) -> np.ndarray:
    """The box's vertices checked (module docstring), (V, P)."""
    p = lower.size
    if p <= ALL_VERTICES:
        bits = (np.arange(2**p)[:, None] >> np.arange(p)[None, :]) & 1
    else:
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(1,))))
        bits = rng.integers(0, 2, size=(VERTEX_SAMPLE - 2, p))
        bits = np.vstack([np.zeros(p, int), np.ones(p, int), bits])
    return lower + bits * (upper - lower)


@dataclass(frozen=True)
class Worst:
    """The worst case of one margin at one point."""

    margin: str
    value: float
    theta: np.ndarray
    source: str  #: "gradient", "vertex" or "sample"
    iterations: int = 0


class _Evaluations:
    """Margins and gradients at parameter vectors, each computed once."""

    def __init__(self, loops: Loops, lower, upper, keys):
        self.loops, self.lower, self.upper, self.keys = loops, lower, upper, list(keys)
        self._cache: dict = {}

    def __call__(self, theta: np.ndarray) -> tuple[dict, dict]:
        key = np.asarray(theta, float).tobytes()
        if key not in self._cache:  # theta and its steps in one call (one batch of models)
            theta = np.asarray(theta, float)
            pert, _ = perturbations(theta, self.lower, self.upper)
            loop, *moved = self.loops(np.vstack([theta[None, :], pert]))
            lm, vals = margins(loop)
            grads = gradient(self.loops, theta, self.lower, self.upper,
                             [k for k in self.keys if math.isfinite(vals.get(k, math.nan))],
                             base=(loop, lm), moved=[s for s, _ in moved])
            self._cache[key] = (vals, grads)
        return self._cache[key]


def _stationary(ev: _Evaluations, key: str, theta: np.ndarray) -> bool:
    """First-order optimality of theta for the margin on the box (projected gradient 0)."""
    vals, grads = ev(theta)
    g = grads.get(key)
    if g is None or not np.all(np.isfinite(g)):
        return False
    g = sign(key) * g * (ev.upper - ev.lower)
    u = (theta - ev.lower) / (ev.upper - ev.lower)
    tol = 1e-6 * max(abs(vals[key]), 1.0)
    ok = np.where(u <= 1e-12, g >= -tol, np.where(u >= 1 - 1e-12, g <= tol, np.abs(g) <= tol))
    return bool(np.all(ok))


def _search(ev: _Evaluations, key: str, start: np.ndarray) -> tuple[np.ndarray, int]:
    lower, upper = ev.lower, ev.upper
    width = upper - lower
    s = sign(key)

    def fun(u):
        theta = lower + np.clip(u, 0, 1) * width
        vals, grads = ev(theta)
        v = vals.get(key, math.nan)
        if not math.isfinite(v):
            return 1e6, np.zeros_like(u)
        g = np.where(np.isfinite(grads[key]), grads[key], 0.0)
        return s * v, s * g * width

    u0 = (start - lower) / width
    res = minimize(fun, u0, jac=True, method="L-BFGS-B", bounds=[(0.0, 1.0)] * u0.size,
                   options={"maxiter": MAX_ITERATIONS})
    return lower + np.clip(res.x, 0, 1) * width, int(res.nit)


def worst_cases(loops: Loops, keys: Sequence[str], lower: np.ndarray, upper: np.ndarray,
                nominal: np.ndarray, candidates: np.ndarray, candidate_values: dict,
                vertex_values: dict, verts: np.ndarray) -> list[Worst]:
    """Worst case of each key (module docstring). ``candidate_values[key]`` and
    ``vertex_values[key]`` hold the margins of ``candidates`` (the samples) and ``verts``."""
    ev = _Evaluations(loops, lower, upper, keys)
    out = []
    for key in keys:
        s = sign(key)
        pool = []  # (badness, theta, source)
        for thetas, vals, src in ((candidates, candidate_values, "sample"),
                                  (verts, vertex_values, "vertex")):
            v = np.asarray(vals.get(key, []), float)
            if v.size and np.isfinite(v).any():
                i = int(np.nanargmin(np.where(np.isfinite(v), s * v, np.inf)))
                pool.append((s * v[i], thetas[i], src))
        if not pool:
            continue
        best = min(pool, key=lambda r: r[0])
        nit = 0
        if not _stationary(ev, key, best[1]):
            for st in _unique([best[1], nominal]):
                theta, it = _search(ev, key, st)
                nit += it
                v = ev(theta)[0].get(key, math.nan)
                if math.isfinite(v):
                    pool.append((s * v, theta, "gradient"))
        bad, theta, src = min(pool, key=lambda r: r[0])
        out.append(Worst(key, float(s * bad), np.asarray(theta, float), src, nit))
    return out


def _unique(starts: list[np.ndarray]) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    for s in starts:
        if not any(np.allclose(s, o, rtol=0, atol=1e-12) for o in out):
            out.append(np.asarray(s, float))
    return out
