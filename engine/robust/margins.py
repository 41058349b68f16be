"""The margins of one loop as named scalars, and their gradients in the uncertain parameters.

Values come from ``engine.linearization.margins.loop_margins`` (the definitions written
once): ``gm_low_db``, ``gm_high_db``, ``pm_deg``, ``delay_margin_s`` and ``bending_<k>_db``
(the gain-stabilization margin of the k-th bending mode of the axis, ``-20 log10 |L_peak|``).

Gradients (``gradient``) differentiate each margin's defining equation with the
implicit-function theorem. With L(omega, theta) the loop at a crossing omega*:

- gain margins ``-20 log10 |L|`` at a phase crossover ``Im L = 0``:
  ``d omega*/d theta = -Im(dL/dtheta) / Im(dL/domega)`` (0 at omega = 0 and at Nyquist);
- phase margin ``180 + arg L`` at a gain crossover ``ln |L| = 0``:
  ``d omega*/d theta = -Re(L^-1 dL/dtheta) / Re(L^-1 dL/domega)``;
- delay margin ``PM / omega*``: the quotient rule on the two above;
- bending margins at the peak of |L|, where ``d|L|/domega = 0``: the partial derivative alone.

``dL/domega`` is exact, ``-C (zI - A)^-2 B j Ts z`` for the discrete loop; ``dL/dtheta`` at the
fixed frequency is a central difference of the loop in theta (step 1e-5 of the box), since the
analytic model is assembled in numpy from the CasADi plant data. A margin whose crossing
appears or vanishes within the step has no gradient (NaN), and the search then relies on
samples and vertices.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from engine.linearization.loop import LoopSystem, discrete_plants, open_loop
from engine.linearization.margins import LoopMargins, loop_margins

RIGID = ("gm_low_db", "gm_high_db", "pm_deg", "delay_margin_s")
UNITS = {"gm_low_db": "dB", "gm_high_db": "dB", "pm_deg": "deg", "delay_margin_s": "s"}
Loop = tuple[LoopSystem, list[tuple[str, float]]]
Loops = Callable[[np.ndarray], list[Loop]]  #: (S, P) parameter vectors -> their loops


def unit(key: str) -> str:
    return UNITS.get(key, "dB")


def sign(key: str) -> float:
    """+1 where smaller is worse; -1 for the low gain margin (negative, worse towards 0)."""
    return -1.0 if key == "gm_low_db" else 1.0


def loop_of(model, autopilot, axis: str = "pitch") -> Loop:
    """The loop broken at ``axis`` and its named bending modes (as ``analyze_point``; the
    axis's whole samples of latency as a factor z^-d, ``open_loop``'s ``factored_delay``)."""
    modes = model.info.get("bending_frequencies_rad_s", {}).get(axis, [])
    named = [(f"{axis}_mode{i + 1}", w) for i, w in enumerate(modes)]
    return open_loop(model, autopilot, axis, factored_delay=True), named


def loops_of(pairs: Sequence, axis: str = "pitch", cache: dict | None = None) -> list[Loop]:
    """``loop_of`` of many (model, autopilot) pairs of one point (one ``expm`` call)."""
    if not pairs:
        return []
    models, aps = [m for m, _ in pairs], [a for _, a in pairs]
    cache = {} if cache is None else cache
    plants = discrete_plants(models, aps, cache, undelayed=axis)
    out = []
    for m, ap, pd_ in zip(models, aps, plants, strict=True):
        modes = m.info.get("bending_frequencies_rad_s", {}).get(axis, [])
        out.append((open_loop(m, ap, axis, pd_, factored_delay=True),
                    [(f"{axis}_mode{i + 1}", w) for i, w in enumerate(modes)]))
    return out


def values(lm: LoopMargins) -> dict[str, float]:
    """The named margins of one loop."""
    out = {"gm_low_db": lm.gain_margin_low_db, "gm_high_db": lm.gain_margin_high_db,
           "pm_deg": lm.phase_margin_deg, "delay_margin_s": lm.delay_margin_s}
    for k, b in enumerate(lm.bending):
        out[f"bending_{k + 1}_db"] = b.gain_margin_db
    return {k: float(v) for k, v in out.items()}


def margins(loop: Loop) -> tuple[LoopMargins, dict[str, float]]:
    lm = loop_margins(loop[0], loop[1])
    return lm, values(lm)


def response(sys: LoopSystem, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """L and dL/domega at frequencies w (one solve per frequency)."""
    w = np.atleast_1d(np.asarray(w, float))
    n = sys.A.shape[0]
    z = np.exp(1j * w * sys.dt) if sys.dt else 1j * w
    dz = 1j * sys.dt * z if sys.dt else 1j * np.ones_like(w)
    mats = z[:, None, None] * np.eye(n) - sys.A
    x = np.linalg.solve(mats, np.broadcast_to(sys.B, (w.size, n, 1)).astype(complex))
    y = np.linalg.solve(mats, x)
    L = (sys.C @ x)[:, 0, 0] + sys.D[0, 0]
    dL = -(sys.C @ y)[:, 0, 0] * dz
    d = sys.output_delay  # L z^-d: d/domega of z^-d is -d z^-d j Ts
    if d:
        f = z ** -d
        return L * f, (dL - 1j * d * sys.dt * L) * f
    return L, dL


def responses(systems: Sequence[LoopSystem], w: float) -> np.ndarray:
    """L of each system at one frequency w: ``response``'s L, one solve per shape of A."""
    out = np.empty(len(systems), complex)
    by_shape: dict[tuple, list[int]] = {}
    for i, s in enumerate(systems):
        by_shape.setdefault(s.A.shape + (s.dt, s.output_delay), []).append(i)
    for ks in by_shape.values():
        s0 = systems[ks[0]]
        n = s0.A.shape[0]
        w1 = np.array([w], float)  # as ``response`` computes it, to the last bit
        z = np.exp(1j * w1 * s0.dt) if s0.dt else 1j * w1
        mats = z[:, None, None] * np.eye(n) - np.stack([systems[k].A for k in ks])
        x = np.linalg.solve(mats, np.stack([systems[k].B for k in ks]).astype(complex))
        L = (np.stack([systems[k].C for k in ks]) @ x)[:, 0, 0] + \
            np.array([systems[k].D[0, 0] for k in ks])
        out[ks] = L * z ** -s0.output_delay if s0.output_delay else L
    return out


def crossing(lm: LoopMargins, key: str) -> tuple[float, str] | None:
    """(omega*, kind) of the crossing that defines ``key``; None if the margin is not finite."""
    v = values(lm).get(key, math.nan)
    if not math.isfinite(v):
        return None
    if key in ("gm_low_db", "gm_high_db"):
        dbs = [20 * math.log10(k) if k > 0 else -math.inf for k in lm.gain_factors]
        i = int(np.argmin([abs(d - v) for d in dbs]))
        return lm.phase_crossovers_rad_s[i], "phase"
    if key == "pm_deg":
        return lm.gain_crossover_rad_s, "gain"
    if key == "delay_margin_s":
        dms = [math.radians(p if p >= 0 else p + 360) / c
               for p, c in zip(lm.phase_margins_deg, lm.gain_crossovers_rad_s, strict=True)]
        i = int(np.argmin(dms))
        return lm.gain_crossovers_rad_s[i], "delay"
    k = int(key.split("_")[1]) - 1
    return lm.bending[k].peak_frequency_rad_s, "peak"


def perturbations(theta: np.ndarray, lower, upper) -> tuple[np.ndarray, np.ndarray]:
    """The vectors of ``gradient``'s differences, (2P, P): theta stepped ahead in each field,
    then behind, and the half-widths of the steps. Central differences, one-sided at a bound
    of the box: a step past it can leave the field's own domain (a wind scale below 0, a
    negative mass)."""
    theta = np.asarray(theta, float)
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    h = 1e-5 * (upper - lower)
    ahead, behind = np.minimum(theta + h, upper), np.maximum(theta - h, lower)
    eye = np.eye(theta.size, dtype=bool)
    pert = np.vstack([np.where(eye, ahead, theta), np.where(eye, behind, theta)])
    return pert, 0.5 * (ahead - behind)


def gradient(loops: Loops, theta: np.ndarray, lower: np.ndarray, upper: np.ndarray,
             keys: Sequence[str], base: tuple[Loop, LoopMargins] | None = None,
             moved: Sequence[LoopSystem] | None = None) -> dict[str, np.ndarray]:
    """d margin / d theta for each key at theta (module docstring); NaN where undefined.
    ``base``: the loop at theta and its margins, ``moved``: the loops at ``perturbations``,
    if already made (a caller can make all of them in one call)."""
    theta = np.asarray(theta, float)
    p = theta.size
    pert, h = perturbations(theta, lower, upper)
    if base is None:
        loop = loops(theta[None, :])[0]
        base = (loop, margins(loop)[0])
    (sys, _), lm = base
    moved = [s for s, _ in loops(pert)] if moved is None else moved
    out = {}
    for key in keys:
        c = crossing(lm, key)
        if c is None:
            out[key] = np.full(p, np.nan)
            continue
        out[key] = _implicit(key, c, sys, moved, h, lm)
    return out


def _implicit(key, c, sys, moved, h, lm) -> np.ndarray:
    w, kind = c
    L, dLw = (v[0] for v in response(sys, [w]))
    p = h.size
    # the latency's states come and go at whole samples, where L itself is continuous
    if any(s.A.shape[0] - s.delay_states != sys.A.shape[0] - sys.delay_states for s in moved):
        return np.full(p, np.nan)
    lp = responses(moved, w)
    dLt = (lp[:p] - lp[p:]) / (2 * h)
    edge = kind == "phase" and (w == 0.0 or (sys.dt and abs(w - math.pi / sys.dt) < 1e-9 * w))
    if kind == "phase":
        dw = np.zeros(p) if edge else -dLt.imag / dLw.imag
    elif kind in ("gain", "delay"):
        dw = -(dLt / L).real / (dLw / L).real
    else:
        dw = np.zeros(p)
    total = dLt + dLw * dw
    if kind in ("phase", "peak"):
        return -20.0 / math.log(10.0) * (total / L).real
    dpm = np.degrees((total / L).imag)
    if kind == "gain":
        return dpm
    pm = math.degrees(np.angle(L)) + 180.0
    pm = ((pm + 180.0) % 360.0) - 180.0
    pm = pm if pm >= 0 else pm + 360.0
    return (np.radians(dpm) * w - math.radians(pm) * dw) / w**2
