"""``robust(scenario)``: margins under uncertainty at every point of interest.

1. The uncertain fields and their boxes (``engine.robust.parameters``).
2. The nominal 6-DoF flight and its points of interest (``Family``: the grid of
   ``linearize``, gimballed burns only).
3. Sampled margins: ``samples`` parameter vectors (Latin hypercube or random), each with its
   own linear model at every point (``Family.models``), its loop broken at the pitch
   command and its margins (``engine.robust.margins``).
4. Worst cases (``worst_case``): per point and margin, the gradient search of
   ``engine.robust.worst`` checked against the box's vertices.
5. Requirement verdicts with probabilities and on the worst cases (``verdicts``).
6. ``verify``: the frozen-point check (``engine.linearization.verify``) of the worst-case
   models at the worst point; ``rerun``: the 6-DoF flight with the worst point's worst case
   written into the scenario.

The worst point is the point whose worst rigid-body margin lies least far beyond its
requirement's limit, relative to the limit (``LIMITS``).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence

import numpy as np

from engine.spec import Scenario

from .batch import batch_margins
from .family import Family
from .margins import RIGID, Loop, loops_of, margins, sign
from .parameters import draw, uncertain_parameters
from .result import RobustResult
from .split import on_two_cores
from .summary import nichols_rows, summary_of
from .verdicts import requirements_of, verdicts
from .worst import Worst, vertices, worst_cases

log = logging.getLogger(__name__)
Progress = Callable[[float, str], None]
LIMITS = {"gm_low_db": -6.0, "gm_high_db": 6.0, "pm_deg": 30.0, "delay_margin_s": 0.02}
NICHOLS_SAMPLES = 20


def robust(spec: Scenario, *, samples: int = 200, times: Sequence[float] | None = None,
           seed: int = 0, method: str = "lhs", worst_case: bool = True, verify: bool = True,
           rerun: bool = True, progress: Progress | None = None, trajectory=None,
           should_cancel: Callable[[], bool] | None = None) -> RobustResult:
    """Robust stability analysis of ``spec`` (module docstring)."""
    def tick(f: float, msg: str) -> None:
        if progress is not None:
            progress(f, msg)
        if should_cancel is not None and should_cancel():
            raise InterruptedError("cancelled")

    if samples < 1:
        raise ValueError("samples: must be >= 1")
    if method not in ("lhs", "random"):
        raise ValueError(f"method: must be 'lhs' or 'random', got {method!r}")
    params = uncertain_parameters(spec)
    fam = Family.of(spec, params, times, trajectory, progress=lambda f, m: tick(0.2 * f, m))
    lower = np.array([p.low for p in params])
    upper = np.array([p.high for p in params])
    nominal = np.array([p.nominal for p in params])
    thetas = draw(spec, params, samples, seed, method)
    tick(0.2, f"{len(fam.times_s)} points, {samples} samples")
    table = _evaluate(fam, np.vstack([nominal, thetas]), lambda f: tick(0.2 + 0.3 * f, "sampled"))
    keys = _keys(table)
    verts = vertices(lower, upper, seed) if worst_case else np.zeros((0, len(params)))
    vtable = _evaluate(fam, verts) if worst_case else None
    tick(0.6, "vertices done")
    worst = []
    if worst_case:
        npts = len(fam.times_s)
        found = on_two_cores(
            lambda n: _point_search(fam, n, keys, lower, upper, nominal, thetas, table, verts,
                                    vtable), range(npts),
            lambda k: tick(0.6 + 0.3 * k / npts, f"worst cases: {k} of {npts} points"))
        worst = [_point_worst(fam, n, row) for n, row in enumerate(found)]
    return _assemble(spec, fam, thetas, table, keys, worst, verify, rerun, tick)


def _evaluate(fam: Family, thetas: np.ndarray, tick=None) -> list[list[tuple[Loop, dict]]]:
    """table[n][s]: (loop, margins) of point n at thetas[s]."""
    out = []
    npts = len(fam.times_s)
    cache: dict = {}
    for n in range(npts):
        row = loops_of(fam.models(thetas, [n])[0], cache=cache) if len(thetas) else []
        vals = batch_margins([s for s, _ in row], [m for _, m in row])
        out.append(list(zip(row, vals, strict=True)))
        if tick is not None:
            tick((n + 1) / npts)
    return out


def _keys(table) -> tuple[str, ...]:
    k = max((len([x for x in v if x.startswith("bending_")]) for row in table
             for _, v in row), default=0)
    return RIGID + tuple(f"bending_{i + 1}_db" for i in range(k))


def _column(rows, key: str) -> np.ndarray:
    return np.array([v.get(key, math.nan) for _, v in rows])


def _point_search(fam, n, keys, lower, upper, nominal, thetas, table, verts,
                  vtable) -> list[Worst]:
    """The worst cases of point n (``worst_cases``), its own caches."""
    cache: dict = {}

    def loops(th):
        return loops_of(fam.models(th, [n])[0], cache=cache)

    cand = {k: _column(table[n][1:], k) for k in keys}
    vert = {k: _column(vtable[n], k) for k in keys}
    return worst_cases(loops, keys, lower, upper, nominal, thetas, cand, vert, verts)


def _point_worst(fam, n, found: list[Worst]) -> list:
    """(worst, loop, margins) of each worst case found at point n; the value reported is
    the one ``loop_margins`` gives at its theta."""
    if not found:
        return []
    out = []
    for w, loop in zip(found, loops_of(fam.models(np.stack([w.theta for w in found]), [n])[0]),
                       strict=True):
        vals = margins(loop)[1]
        out.append((Worst(w.margin, vals[w.margin], w.theta, w.source, w.iterations), loop, vals))
    return out


def worst_point(worst: list, times: np.ndarray) -> int | None:
    """The point whose worst rigid margin is least beyond its limit (module docstring)."""
    best, at = math.inf, None
    for n, row in enumerate(worst):
        for w, _, _ in row:
            if w.margin in LIMITS and math.isfinite(w.value):
                lim = LIMITS[w.margin]
                rel = sign(w.margin) * (w.value - lim) / abs(lim)
                if rel < best:
                    best, at = rel, n
    return at


def _assemble(spec, fam, thetas, table, keys, worst, verify, rerun, tick) -> RobustResult:
    import pandas as pd

    paths = fam.paths
    rows = []
    nominal = np.array([p.nominal for p in fam.params])
    for n, t in enumerate(fam.times_s):
        for s, (_, vals) in enumerate(table[n]):
            th = nominal if s == 0 else thetas[s - 1]
            rows.append(_row(t, s - 1, keys, vals, paths, th))
        for w, _, vals in (worst[n] if worst else []):
            rows.append(_row(t, -2 - keys.index(w.margin), keys, vals, paths, w.theta))
    df = pd.DataFrame(rows)
    per_sample = {k: np.array([[v.get(k, math.nan) for _, v in table[n][1:]]
                               for n in range(len(fam.times_s))]) for k in keys}
    worst_series = {k: np.array([min((w.value for w, _, _ in worst[n] if w.margin == k),
                                     default=math.nan) for n in range(len(fam.times_s))])
                    for k in keys} if worst else {k: np.nanmin(per_sample[k] * sign(k), axis=1)
                                                  * sign(k) for k in keys}
    ver = verdicts(requirements_of(spec), per_sample, worst_series, list(range(len(thetas))))
    wc = [{"time_s": float(fam.times_s[n]), "margin": w.margin, "value": w.value,
           "nominal": table[n][0][1].get(w.margin, math.nan), "source": w.source,
           "parameters": dict(zip(paths, map(float, w.theta), strict=True))}
          for n in range(len(worst)) for w, _, _ in worst[n]]
    nich = pd.DataFrame(nichols_rows(fam, table, worst, keys, NICHOLS_SAMPLES))
    at = worst_point(worst, fam.times_s) if worst else None
    models, frozen, run6 = _worst_models(fam, worst), [], None
    if verify and at is not None:
        frozen = _frozen(fam, at, worst[at])
        tick(0.95, "frozen-point checks done")
    rerun_error = None
    if rerun and at is not None:
        run6, rerun_error = _rerun(fam, worst[at])
    summary = summary_of(fam, thetas, df, keys, wc, ver, frozen, at)
    if rerun_error is not None:
        summary["rerun_error"] = rerun_error
    tick(1.0, "robust analysis done")
    return RobustResult(spec.name, df, wc, nich, ver, summary, keys, tuple(paths), models,
                        frozen, run6, tuple(fam.notes))


def _row(t, sample, keys, vals, paths, theta) -> dict:
    return {"time_s": float(t), "sample": int(sample),
            **{k: vals.get(k, math.nan) for k in keys},
            **dict(zip(paths, map(float, theta), strict=True))}


def _worst_models(fam, worst) -> tuple:
    out = []
    for n, row in enumerate(worst):
        if not row:
            continue
        models = fam.models(np.stack([w.theta for w, _, _ in row]), [n])[0]
        for (w, _, _), (m, _) in zip(row, models, strict=True):
            m.info["worst_case"] = w.margin
            out.append(m)
    return tuple(out)


def _frozen(fam: Family, n: int, row) -> list[dict]:
    """The frozen-point check of each worst-case model at point n, on the 6-DoF of the
    scenario with that worst case written in."""
    from .verify import frozen_check

    simulators: dict = {}  # worst cases often share a vertex
    return [frozen_check(fam, n, w.margin, w.theta, simulators) for w, _, _ in row]


def _rerun(fam: Family, row):
    """The 6-DoF flight of the worst case of the worst rigid margin at the worst point, and
    None with the simulator's words when that vehicle does not fly its mission (a corner of
    the box may lack the thrust to reach orbit): a finding of the analysis, not its end."""
    from engine.simulation.limits import SimulationError
    from engine.simulation.sixdof.run import simulate6

    rigid = [w for w, _, _ in row if w.margin in LIMITS and math.isfinite(w.value)]
    if not rigid:
        return None, None
    w = min(rigid, key=lambda r: sign(r.margin) * (r.value - LIMITS[r.margin])
            / abs(LIMITS[r.margin]))
    try:
        return simulate6(fam.scenario_at(w.theta)), None
    except SimulationError as exc:
        return None, f"the {w.margin} worst case's 6-DoF flight: {exc}"
