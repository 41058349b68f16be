"""The margins of many loops of one shape at once: ``loop_margins`` vectorized over samples.

The rules are those of ``engine.linearization.margins`` (its module docstring): the same
frequency grid (a logarithmic grid of 1500 points from 1e-3 rad/s to just below Nyquist, 400
more around each aliased bending mode), the loop in modal form, crossings bracketed on the
grid and refined to 1e-12 relative (here by vectorized Illinois regula falsi instead of one
Brent search per crossing), phase crossovers at 0 and Nyquist included, the rigid-body
crossings outside the bending bands, the bending peak refined by a golden-section search in
the grid cell either side of the grid's maximum. A loop whose modal form is not accurate
(eigenvectors ill-conditioned, or the 15-frequency check of ``_Loop`` off by more than
1e-5) is evaluated by direct solves of (zI - A) x = B, as ``_Loop`` then does (a latency of
whole samples in the states is a chain of poles at z = 0: a defective A). Whole samples
outside the states (``LoopSystem.output_delay``, as the robust analysis makes its loops)
multiply L by z^-d, so loops of any latency share one shape and the modal form.
``tests/engine/robust`` checks the batch against ``loop_margins``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from engine.linearization.loop import LoopSystem
from engine.linearization.margins import alias, loop_margins, wrap_deg

from .margins import values

_BAND = 1.3
_N_GRID = 1500
_W_MIN = 1e-3


def _modal(systems: Sequence[LoopSystem]):
    """(lam, res, ok): eigenvalues and residues (S, n), and whether each modal form holds."""
    A = np.stack([s.A for s in systems])
    B = np.stack([s.B[:, 0] for s in systems])
    C = np.stack([s.C[0] for s in systems])
    lam, V = np.linalg.eig(A)
    ok = np.linalg.cond(V) <= 1e12
    Vs = np.where(ok[:, None, None], V, np.eye(V.shape[1]))
    res = np.einsum("sn,sn->sn", np.einsum("sk,skn->sn", C, Vs), np.linalg.solve(Vs, B[..., None])[..., 0])
    return lam, res, ok, A, B, C


def _L(z: np.ndarray, lam: np.ndarray, res: np.ndarray, d: np.ndarray) -> np.ndarray:
    """L at z (S, W) from the modal form."""
    return (res[:, None, :] / (z[..., None] - lam[:, None, :])).sum(axis=-1) + d[:, None]


_CHUNK = 65536  # (loop, frequency) pairs per batched direct solve


def _direct(z: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray,
            d: np.ndarray) -> np.ndarray:
    """L at z (R, W) of loops (A (R, n, n), B, C (R, n), d (R,)) by direct solves."""
    r, w = z.shape
    n = A.shape[-1]
    flat = z.reshape(-1)
    row = np.repeat(np.arange(r), w)
    out = np.empty(flat.size, complex)
    for k in range(0, flat.size, _CHUNK):
        sel = slice(k, k + _CHUNK)
        rs = row[sel]
        mats = flat[sel, None, None] * np.eye(n) - A[rs]
        x = np.linalg.solve(mats, B[rs][..., None].astype(complex))[..., 0]
        out[sel] = np.einsum("rk,rk->r", C[rs], x) + d[rs]
    return out.reshape(r, w)


class _Loops:
    """L of the loops at z: the modal form where it holds (``ok``), direct solves elsewhere."""

    def __init__(self, lam, res, d, A, B, C, ok, delay):
        self.lam, self.res, self.d, self.A, self.B, self.C, self.ok = lam, res, d, A, B, C, ok
        self.delay = delay

    def __call__(self, z: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
        rows = np.arange(self.d.size) if rows is None else rows
        out = _L(z, self.lam[rows], self.res[rows], self.d[rows])
        bad = np.nonzero(~self.ok[rows])[0]
        if bad.size:
            rb = rows[bad]
            out[bad] = _direct(np.broadcast_to(z, out.shape)[bad], self.A[rb], self.B[rb],
                               self.C[rb], self.d[rb])
        delay = self.delay[rows]
        if np.any(delay):  # z^-d outside the states (``LoopSystem.output_delay``)
            out = out * z ** -delay[:, None]
        return out


def _check(lam, res, A, B, C, d, dt, nyq) -> np.ndarray:
    """The modal form against direct solves at 15 frequencies (``_Loop._diagonalize``)."""
    top = nyq if math.isfinite(nyq) else 10.0 * max(np.abs(lam).max(), 1)
    probe = np.geomspace(1e-3, top * (1 - 1e-9), 15)
    z = np.exp(1j * probe * dt) if dt else 1j * probe
    n = A.shape[1]
    mats = z[None, :, None, None] * np.eye(n) - A[:, None]
    x = np.linalg.solve(mats, np.broadcast_to(B[:, None, :, None], mats.shape[:3] + (1,))
                        .astype(complex))[..., 0]
    direct = np.einsum("sk,swk->sw", C, x) + d[:, None]
    modal = _L(np.broadcast_to(z, direct.shape), lam, res, d)
    return np.all(np.abs(direct - modal) <= 1e-5 * np.maximum(np.abs(direct), 1e-300), axis=1)


def _grids(modes: list[list[float]], lo: float, hi: float) -> np.ndarray:
    """(S, W) frequency grids, padded to one width with the top frequency repeated."""
    base = np.geomspace(lo, hi, _N_GRID)
    rows = []
    for ms in modes:
        parts = [base] + [np.linspace(max(lo, 0.6 * w), min(hi, 1.6 * w), 400)
                          for w in ms if lo < w < hi]
        g = np.unique(np.concatenate(parts))
        rows.append(g[(g >= lo) & (g <= hi)])
    width = max(r.size for r in rows)
    return np.stack([np.r_[r, np.full(width - r.size, r[-1])] for r in rows])


def _refine(f, a: np.ndarray, b: np.ndarray, fa: np.ndarray, fb: np.ndarray) -> np.ndarray:
    """Roots of f in the brackets [a, b] (vectorized Illinois regula falsi, 1e-12 relative)."""
    for _ in range(100):
        c = b - fb * (b - a) / (fb - fa)
        c = np.where(np.isfinite(c) & (c > np.minimum(a, b)) & (c < np.maximum(a, b)), c,
                     0.5 * (a + b))
        fc = f(c)
        left = np.signbit(fc) == np.signbit(fa)
        a, fa, fb = np.where(left, c, a), np.where(left, fc, fa), np.where(left, fb * 0.5, fb)
        b, fb = np.where(left, b, c), np.where(left, fb, fc)
        fa = np.where(left, fa, fa * 0.5)
        if np.all(np.abs(b - a) <= 1e-12 * np.maximum(np.abs(a), 1e-12)):
            break
    return 0.5 * (a + b)


def batch_margins(systems: Sequence[LoopSystem], modes: Sequence[Sequence[tuple[str, float]]]
                  ) -> list[dict[str, float]]:
    """``values(loop_margins(sys, modes))`` of each loop (module docstring)."""
    if not systems:
        return []
    groups: dict[tuple, list[int]] = {}  # loops of one shape (the latency's states may differ)
    for k, s in enumerate(systems):
        groups.setdefault((s.dt, s.A.shape), []).append(k)
    if len(groups) > 1:
        out: list = [None] * len(systems)
        for ks in groups.values():
            for k, v in zip(ks, batch_margins([systems[k] for k in ks], [modes[k] for k in ks]),
                            strict=True):
                out[k] = v
        return out
    dt = systems[0].dt
    nyq = math.pi / dt if dt else math.inf
    if not math.isfinite(nyq):
        return [values(loop_margins(s, m)) for s, m in zip(systems, modes, strict=True)]
    d = np.array([s.D[0, 0] for s in systems])
    lam, res, ok, A, B, C = _modal(systems)
    ok &= _check(lam, res, A, B, C, d, dt, nyq)
    aliased = [[alias(w, dt) for _, w in m] for m in modes]
    hi = nyq * (1.0 - 1e-9)
    w = _grids(aliased, _W_MIN, hi)
    loops = _Loops(lam, res, d, A, B, C, ok, np.array([s.output_delay for s in systems]))
    L = loops(np.exp(1j * w * dt))
    return _rules(w, L, loops, d, A, B, C, dt, nyq, aliased)


def _at(rows: np.ndarray, loops: _Loops, dt):
    def f(wq: np.ndarray) -> np.ndarray:
        return loops(np.exp(1j * wq * dt)[:, None], rows)[:, 0]
    return f


def _brackets(w, v):
    s, i = np.nonzero(np.signbit(v[:, :-1]) != np.signbit(v[:, 1:]))
    return s, w[s, i], w[s, i + 1], v[s, i], v[s, i + 1]


def _rules(w, L, loops, d, A, B, C, dt, nyq, aliased) -> list[dict[str, float]]:
    n_s = w.shape[0]
    # phase crossovers on the grid, refined
    s_p, a, b, fa, fb = _brackets(w, L.imag)
    wp = _refine(lambda x: _at(s_p, loops, dt)(x).imag, a, b, fa, fb) if s_p.size else a
    lp = _at(s_p, loops, dt)(wp) if s_p.size else np.zeros(0, complex)
    # gain crossovers
    s_g, a, b, fa, fb = _brackets(w, np.abs(L) - 1.0)
    wg = _refine(lambda x: np.abs(_at(s_g, loops, dt)(x)) - 1.0, a, b, fa, fb) \
        if s_g.size else a
    lg = _at(s_g, loops, dt)(wg) if s_g.size else np.zeros(0, complex)
    l_nyq = _at(np.arange(n_s), loops, dt)(np.full(n_s, nyq))
    static = _static(A, B, C, d)
    out = []
    for s in range(n_s):
        bands = [(x / _BAND, x * _BAND) for x in aliased[s]]

        def rigid(f, bands=bands):
            return not any(lo <= f <= hi for lo, hi in bands)

        factors = []
        l0 = static[s]
        if l0 is not None and l0.real < 0.0 and abs(l0.imag) < 1e-9 * abs(l0):
            factors.append((0.0, -1.0 / l0.real))
        sel = s_p == s
        factors += [(f, 1.0 / abs(v)) for f, v in zip(wp[sel], lp[sel], strict=True)
                    if v.real < 0.0]
        if l_nyq[s].real < 0.0:
            factors.append((nyq, 1.0 / abs(l_nyq[s])))
        kept = [k for f, k in factors if rigid(f)]
        low, high = [k for k in kept if k < 1.0], [k for k in kept if k > 1.0]
        sel = s_g == s
        cross = [(f, v) for f, v in zip(wg[sel], lg[sel], strict=True) if rigid(f)]
        pms = [wrap_deg(math.degrees(np.angle(v)) + 180.0) for _, v in cross]
        dms = [math.radians(p if p >= 0 else p + 360.0) / f
               for p, (f, _) in zip(pms, cross, strict=True)]
        row = {"gm_low_db": 20 * math.log10(max(low)) if low and max(low) > 0 else -math.inf,
               "gm_high_db": 20 * math.log10(min(high)) if high else math.inf,
               "pm_deg": pms[0] if pms else math.nan,
               "delay_margin_s": min(dms) if dms else math.nan}
        out.append(row)
    _bending(out, w, L, loops, dt, nyq, aliased)
    return out


def _static(A, B, C, d) -> list[complex | None]:
    """L at z = 1 of each loop, None where (I - A) is singular (integrators)."""
    out = []
    for a, b, c, dd in zip(A, B, C, d, strict=True):
        m = np.eye(a.shape[0]) - a
        if a.size and np.linalg.cond(m) > 1e12:
            out.append(None)
            continue
        out.append(complex(c @ np.linalg.solve(m, b) + dd))
    return out


def _bending(out, w, L, loops, dt, nyq, aliased) -> None:
    """Peak gain in each band, refined by a golden-section search over every (loop, mode)
    at once (``margins._bending``: the grid cell either side of the grid's maximum)."""
    mag = np.abs(L)
    rows, keys, a, b = [], [], [], []
    for s, modes in enumerate(aliased):
        for k, wa in enumerate(modes):
            lo, hi = wa / _BAND, min(wa * _BAND, nyq)
            sel = (w[s] >= lo) & (w[s] <= hi)
            if not np.any(sel):
                continue
            ws, ms = w[s][sel], mag[s][sel]
            i = int(np.argmax(ms))
            rows.append(s)
            keys.append(k)
            a.append(ws[max(i - 1, 0)])
            b.append(ws[min(i + 1, ws.size - 1)])
    if not rows:
        return
    rows_a, a, b = np.array(rows), np.array(a), np.array(b)
    f = _at(rows_a, loops, dt)
    g = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(200):
        if np.all(b - a <= 1e-9 * np.maximum(b, 1.0)):
            break
        c1, c2 = b - g * (b - a), a + g * (b - a)
        left = np.abs(f(c1)) > np.abs(f(c2))
        a, b = np.where(left, a, c1), np.where(left, c2, b)
    peak = np.abs(f(0.5 * (a + b)))
    for s, k, v in zip(rows, keys, peak, strict=True):
        out[s][f"bending_{k + 1}_db"] = -20.0 * math.log10(v)
