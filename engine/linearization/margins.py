"""Stability margins of a SISO loop L (negative-feedback convention: closed loop 1 + L).

Method (independent of python-control, which the tests use as a cross-check): L is evaluated
on a logarithmic frequency grid, made dense around each bending mode, up to the Nyquist
frequency pi/dt of a discrete loop. Crossings are bracketed on the grid and refined with
Brent's method.

- Phase crossovers (L real negative, including omega = 0 and the Nyquist frequency) give the
  factors k = 1/|L| at which k L passes through -1: the closed loop can change stability only
  there. With a stable nominal loop the **low gain margin** is the largest factor below 1
  (gain reduction an aerodynamically unstable vehicle tolerates) and the **high gain margin**
  the smallest above 1, both in dB.
- Gain crossovers (|L| = 1) give the **phase margin** ``180 + angle(L)`` (deg, wrapped to
  (-180, 180]) and the **delay margin** ``PM / omega_c`` (s). Rigid-body margins use the
  crossings outside the bending bands (and below an optional ``rigid_band_rad_s``); the
  phase margin is the one at the lowest-frequency crossover (the rigid-body crossover), the
  delay margin the smallest over all of them (every crossing is listed).
- **Bending modes**: in a band around each mode (aliased into [0, pi/dt] for a discrete loop)
  the peak of |L| gives the gain-stabilization margin ``-20 log10 |L_peak|`` (dB, > 0 when the
  mode is gain stabilized); where |L| crosses 1 in the band the phase-stabilization margin is
  the smallest distance of the phase from -180 deg at those crossings, negative when the
  peak's arc holds -1 (L real below -1 in the band, the Nyquist criterion: a phase-stabilized
  mode whose phase at the peak lies on the wrong side; the margin's size is then the phase
  shift that would take -1 out of the arc; unsigned, it read as stable).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .loop import LoopSystem

_CHUNK = 256
_BAND = 1.3  # a bending band is [w / 1.3, w * 1.3] around the (aliased) mode


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Bode/Nichols data of a loop: frequency (rad/s), gain (dB), unwrapped phase (deg)."""

    frequency_rad_s: np.ndarray
    gain_db: np.ndarray
    phase_deg: np.ndarray


@dataclass(frozen=True)
class BendingMargin:
    """Stabilization of one bending peak of the loop."""

    mode: str
    frequency_rad_s: float  #: mode frequency of the plant
    peak_frequency_rad_s: float  #: where |L| peaks in the band (aliased for a discrete loop)
    peak_gain_db: float
    gain_margin_db: float  #: -peak_gain_db; > 0: gain stabilized
    peak_phase_deg: float  #: phase of L at the peak, in (-180, 180]
    phase_margin_deg: float  #: smallest |phase + 180| at the |L| = 1 crossings, negative
    #: when the peak's arc holds -1 (module docstring); nan if none


@dataclass(frozen=True, eq=False)
class LoopMargins:
    """Rigid-body and bending margins of one loop."""

    gain_margin_low_db: float  #: -inf: stable down to zero gain
    gain_margin_high_db: float  #: +inf: no upper limit found
    phase_margin_deg: float  #: at the lowest rigid gain crossover; nan: none
    delay_margin_s: float  #: smallest over the rigid gain crossovers of (PM mod 360)/omega
    gain_crossover_rad_s: float  #: the lowest rigid gain crossover
    gain_crossovers_rad_s: tuple[float, ...]  #: every rigid gain crossover
    phase_margins_deg: tuple[float, ...]  #: the phase margin at each of them
    phase_crossovers_rad_s: tuple[float, ...]
    gain_factors: tuple[float, ...]  #: 1/|L| at each phase crossover
    bending: tuple[BendingMargin, ...]
    response: FrequencyResponse


class _Loop:
    """Evaluates L at frequencies (rad/s).

    In modal form when A is well diagonalizable, A = V diag(lambda) V^-1, so that
    ``L(s) = sum_i (C V)_i (V^-1 B)_i / (s - lambda_i) + D`` costs O(n) per frequency; the
    form is checked against a direct solve of (sI - A) x = B at 15 frequencies across the
    band and dropped (direct solves at every frequency) when the two differ by more than
    1e-5 of |L| at any of them: margins then agree to 1e-4 dB and 1e-3 deg. Whole samples
    of latency outside the states (``LoopSystem.output_delay``) multiply L by z^-d. (In vacuum the
    rigid poles of a discrete loop cluster near z = 1 and V is ill-conditioned, up to 1e10;
    both methods then carry errors of that order times the rounding unit.)
    """

    def __init__(self, sys: LoopSystem):
        self.sys = sys
        self.nyquist = math.pi / sys.dt if sys.dt else math.inf
        self._modal = self._diagonalize()

    def _diagonalize(self):
        A, B, C = self.sys.A, self.sys.B, self.sys.C
        if not A.size:
            return None
        lam, V = np.linalg.eig(A)
        if np.linalg.cond(V) > 1e12:
            return None
        modal = (lam, (C @ V).ravel() * np.linalg.solve(V, B).ravel())
        top = self.nyquist if math.isfinite(self.nyquist) else 10.0 * max(np.abs(lam).max(), 1)
        probe = np.geomspace(1e-3, top * (1 - 1e-9), 15)
        a, b = self._direct(probe), self._from_modes(modal, probe)
        if np.any(np.abs(a - b) > 1e-5 * np.maximum(np.abs(a), 1e-300)):
            return None
        return modal

    def _s(self, w: np.ndarray) -> np.ndarray:
        return np.exp(1j * w * self.sys.dt) if self.sys.dt else 1j * w

    def _from_modes(self, modal, w: np.ndarray) -> np.ndarray:
        lam, res = modal
        s = self._s(w)
        return (res[None, :] / (s[:, None] - lam[None, :])).sum(axis=1) + self.sys.D[0, 0]

    def _direct(self, w: np.ndarray) -> np.ndarray:
        s = self._s(w)
        A, B, C, D = self.sys.A, self.sys.B, self.sys.C, self.sys.D
        n = A.shape[0]
        out = np.empty(w.size, dtype=complex)
        eye = np.eye(n)
        for k in range(0, w.size, _CHUNK):
            sk = s[k:k + _CHUNK]
            mats = sk[:, None, None] * eye - A
            x = np.linalg.solve(mats, np.broadcast_to(B, (sk.size, n, 1)))
            out[k:k + _CHUNK] = (C @ x)[:, 0, 0] + D[0, 0]
        return out

    def __call__(self, w) -> np.ndarray:
        w = np.atleast_1d(np.asarray(w, dtype=float))
        out = self._from_modes(self._modal, w) if self._modal is not None else self._direct(w)
        if self.sys.output_delay:  # z^-d outside the states (``LoopSystem.output_delay``)
            out = out * self._s(w) ** -self.sys.output_delay
        return out


def _grid(loop: _Loop, modes_w: Sequence[float], n: int, lo: float, hi: float) -> np.ndarray:
    parts = [np.geomspace(lo, hi, n)]
    for w in modes_w:
        if lo < w < hi:
            parts.append(np.linspace(max(lo, 0.6 * w), min(hi, 1.6 * w), 400))
    w = np.unique(np.concatenate(parts))
    return w[(w >= lo) & (w <= hi)]


def alias(w: float, dt: float | None) -> float:
    if not dt:
        return w
    ws = 2.0 * math.pi / dt
    r = math.fmod(w, ws)
    return min(r, ws - r)


def wrap_deg(x: float) -> float:
    y = math.fmod(x + 180.0, 360.0)
    return y + 180.0 if y <= 0.0 else y - 180.0


def _refine(f, w: np.ndarray, vals: np.ndarray) -> list[float]:
    idx = np.nonzero(np.signbit(vals[:-1]) != np.signbit(vals[1:]))[0]
    roots = []
    for i in idx:
        try:
            roots.append(brentq(f, w[i], w[i + 1], xtol=1e-12 * max(w[i], 1e-12)))
        except ValueError:
            roots.append(0.5 * (w[i] + w[i + 1]))
    return roots


def _static_gain(loop: _Loop) -> complex | None:
    """L at omega = 0 (z = 1), None when infinite (integrators in the loop)."""
    A = loop.sys.A
    m = (np.eye(A.shape[0]) - A) if loop.sys.dt else -A
    if A.size and np.linalg.cond(m) > 1e12:
        return None
    x = np.linalg.solve(m, loop.sys.B) if A.size else np.zeros((0, 1))
    return complex((loop.sys.C @ x)[0, 0] + loop.sys.D[0, 0])


def _phase_crossovers(loop, w, L) -> tuple[list[float], list[float]]:
    freqs, factors = [], []
    l0 = _static_gain(loop)
    if l0 is not None and l0.real < 0.0 and abs(l0.imag) < 1e-9 * abs(l0):
        freqs.append(0.0)
        factors.append(-1.0 / l0.real)
    for r in _refine(lambda x: loop(x)[0].imag, w, L.imag):
        val = loop(r)[0]
        if val.real < 0.0:
            freqs.append(r)
            factors.append(1.0 / abs(val))
    if math.isfinite(loop.nyquist):
        val = loop(loop.nyquist)[0]
        if val.real < 0.0:
            freqs.append(loop.nyquist)
            factors.append(1.0 / abs(val))
    return freqs, factors


def _bending(loop, w, L, modes, dt) -> tuple[BendingMargin, ...]:
    out = []
    mag = np.abs(L)
    for name, wm in modes:
        wa = alias(wm, dt)
        lo, hi = wa / _BAND, min(wa * _BAND, loop.nyquist)
        sel = (w >= lo) & (w <= hi)
        if not np.any(sel):
            continue
        ws, ms = w[sel], mag[sel]
        i = int(np.argmax(ms))
        a, b = ws[max(i - 1, 0)], ws[min(i + 1, ws.size - 1)]
        peak = minimize_scalar(lambda x: -abs(loop(x)[0]), bounds=(a, b), method="bounded",
                               options={"xatol": 1e-9 * max(b, 1.0)}).x if b > a else ws[i]
        lp = loop(peak)[0]
        crossings = _refine(lambda x: abs(loop(x)[0]) - 1.0, ws, ms - 1.0)
        psm = [abs(wrap_deg(math.degrees(np.angle(loop(c)[0])) + 180.0)) for c in crossings]
        gain_db = 20.0 * math.log10(abs(lp))
        holds = any(loop(r)[0].real < -1.0 for r in _refine(lambda x: loop(x)[0].imag, ws,
                                                              L[sel].imag))
        out.append(BendingMargin(name, wm, float(peak), gain_db, -gain_db,
                                 wrap_deg(math.degrees(np.angle(lp))),
                                 (-min(psm) if holds else min(psm)) if psm else math.nan))
    return tuple(out)


def loop_margins(sys: LoopSystem, modes: Sequence[tuple[str, float]] = (),
                 rigid_band_rad_s: float | None = None, n_points: int = 1500,
                 w_min_rad_s: float = 1e-3, w_max_rad_s: float | None = None) -> LoopMargins:
    """Margins of the SISO loop ``sys`` (see the module docstring).

    ``modes``: (name, frequency) of the bending modes to assess. Rigid-body margins use the
    crossings outside the bending bands and below ``rigid_band_rad_s`` (default: no cap).
    """
    loop = _Loop(sys)
    hi = min(w_max_rad_s or math.inf, loop.nyquist * (1.0 - 1e-9))
    if not math.isfinite(hi):
        ev = np.abs(np.linalg.eigvals(sys.A)) if sys.A.size else np.ones(1)
        hi = 100.0 * max(float(ev.max()), 1.0)
    aliased = [alias(wm, sys.dt) for _, wm in modes]
    w = _grid(loop, aliased, n_points, w_min_rad_s, hi)
    L = loop(w)
    bands = [(wa / _BAND, wa * _BAND) for wa in aliased]
    cap = rigid_band_rad_s or math.inf

    def rigid(f: float) -> bool:
        return f <= cap and not any(lo_b <= f <= hi_b for lo_b, hi_b in bands)

    pc_w, factors = _phase_crossovers(loop, w, L)
    kept = [k for f, k in zip(pc_w, factors, strict=True) if rigid(f)]
    low = [k for k in kept if k < 1.0]
    high = [k for k in kept if k > 1.0]
    gm_low = 20.0 * math.log10(max(low)) if low and max(low) > 0 else -math.inf
    gm_high = 20.0 * math.log10(min(high)) if high else math.inf
    crossings = [c for c in _refine(lambda x: abs(loop(x)[0]) - 1.0, w, np.abs(L) - 1.0)
                 if rigid(c)]
    pms = [wrap_deg(math.degrees(np.angle(loop(c)[0])) + 180.0) for c in crossings]
    dms = [math.radians(p if p >= 0 else p + 360.0) / c for p, c in zip(pms, crossings,
                                                                          strict=True)]
    pm = pms[0] if pms else math.nan
    wc = crossings[0] if crossings else math.nan
    dm = min(dms) if dms else math.nan
    response = FrequencyResponse(w, 20.0 * np.log10(np.abs(L)),
                                 np.degrees(np.unwrap(np.angle(L))))
    return LoopMargins(gm_low, gm_high, pm, dm, wc, tuple(crossings), tuple(pms),
                       tuple(pc_w), tuple(float(k) for k in factors),
                       _bending(loop, w, L, modes, sys.dt), response)
