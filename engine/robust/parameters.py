"""The uncertain parameters of a robust analysis: field paths, boxes, samples, and how a
parameter vector becomes a scenario.

A parameter is a numeric scenario field named by its path with a distribution, in the
``dispersions`` grammar (``engine.spec.dispersions``), read from ``robust.parameters`` or, by
default, ``dispersions.parameters``. Values are always the **field's** values (the
dispersion's mode applied), so a worst case writes straight back into the scenario.

The box of a parameter (the worst-case search's domain) is its distribution's support in
drawn values, mapped through the mode: uniform ``[low, high]``, discrete ``[min, max]``, a
truncated normal's given bounds (+-3 sigma where a bound is open), a normal's mean +-3 sigma
and a log-normal's median exp(+-3 sigma_log). Samples are drawn with the Monte Carlo sampler
(``engine.montecarlo.sampling``: per-sample seeds, Latin hypercube, correlations).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from engine.montecarlo.parameters import Target, apply, p_entries, targets_of
from engine.montecarlo.sampling import Sampler, centre
from engine.spec import Scenario
from engine.spec.dispersions import (
    Discrete,
    Dispersions,
    LogNormal,
    Normal,
    TruncatedNormal,
    Uniform,
)

#: Fields outside the vehicle's parameter vector p that the linear model reads directly from
#: the scenario (the actuator of ``PointBuilder.point``, the gains and the latency of
#: ``autopilot_point``): like the fields of ``P_FIELDS`` they leave the plant function of the
#: nominal scenario valid.
SCENARIO_FIELDS = (r"gnc\.actuator\..+", r"gnc\.autopilot\.(pitch|yaw)\.(kp|kd|ki)\[\d+\]",
                   r"gnc\.autopilot\.delay_s")


@dataclass(frozen=True)
class Uncertain:
    """One uncertain field: its path (the column name), nominal value and box (field values)."""

    path: str
    nominal: float
    low: float
    high: float
    target: Target

    @property
    def fast(self) -> bool:
        """True when the nominal plant function serves (only p or the autopilot/actuator change)."""
        return fast_field(self.path)


def fast_field(path: str) -> bool:
    entries = p_entries(path)
    if entries is not None and not path.startswith("loads."):
        return True
    return any(re.fullmatch(pattern, path) for pattern in SCENARIO_FIELDS)


def _support(t: Target) -> tuple[float, float]:
    """The distribution's support in drawn values (module docstring)."""
    d, c = t.dispersion.distribution, centre(t)
    if isinstance(d, Uniform):
        return d.low, d.high
    if isinstance(d, Discrete):
        return min(d.values), max(d.values)
    if isinstance(d, TruncatedNormal):
        mean = c if d.mean is None else d.mean
        return (mean - 3 * d.std if d.low is None else d.low,
                mean + 3 * d.std if d.high is None else d.high)
    if isinstance(d, Normal):
        mean = c if d.mean is None else d.mean
        return mean - 3 * d.std, mean + 3 * d.std
    if isinstance(d, LogNormal):
        median = c if d.median is None else d.median
        return median * math.exp(-3 * d.sigma_log), median * math.exp(3 * d.sigma_log)
    raise TypeError(f"unknown distribution {type(d).__name__}")


def section(scenario: Scenario) -> tuple[list, str]:
    """The dispersions that name the uncertain fields, and where they are in the scenario."""
    rob = scenario.robust
    if rob is not None and rob.parameters:
        return list(rob.parameters), "robust.parameters"
    if scenario.dispersions is not None and scenario.dispersions.parameters:
        return list(scenario.dispersions.parameters), "dispersions.parameters"
    raise ValueError("robust.parameters: the scenario names no uncertain field (give "
                     "robust.parameters or dispersions.parameters)")


def uncertain_parameters(scenario: Scenario) -> list[Uncertain]:
    """The uncertain fields in their order (``section``); ValueError with the field path if a
    box is empty."""
    params, where = section(scenario)
    out = []
    for i, t in enumerate(targets_of(scenario, params)):
        a, b = (t.applied(v) for v in _support(t))
        lo, hi = min(a, b), max(a, b)
        if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
            raise ValueError(f"{where}[{i}].distribution: an empty or unbounded box "
                             f"[{lo}, {hi}] for {t.dispersion.path}")
        out.append(Uncertain(t.dispersion.path, t.nominal, lo, hi, t))
    return out


def draw(scenario: Scenario, params: list[Uncertain], samples: int, seed: int,
         method: str) -> np.ndarray:
    """(samples, P) field values; sample k from its own seed (``engine.montecarlo.sampling``)."""
    corr = scenario.dispersions.correlations if (
        scenario.dispersions is not None and section(scenario)[1] == "dispersions.parameters"
    ) else []
    spec = Dispersions(samples=samples, seed=seed, sampling=method,
                       parameters=[p.target.dispersion for p in params], correlations=corr)
    sampler = Sampler([p.target for p in params], spec, seed, samples)
    return np.array([sampler.values(k) for k in range(samples)]).reshape(samples, len(params))


def with_values(scenario: Scenario, values: dict[str, float]) -> Scenario:
    """The scenario with each field path set to its value, fully validated (the worst case
    written into the scenario; ``engine.montecarlo.parameters.apply``)."""
    from engine.spec.dispersions import parse_path

    data = scenario.model_dump(mode="json")
    tgts = [Target(None, tuple(parse_path(p)), 0.0, False, False) for p in values]
    return apply(data, tgts, [float(v) for v in values.values()])


def with_box_values(scenario: Scenario, values: dict[str, float]) -> Scenario | None:
    """``with_values`` without the validation, for fast fields inside a validated box: each
    field copied along its path (``model_copy``, the rest shared), None where a field is not
    a float of a model or list (the caller then validates). Exact where every constraint on
    the fields is an interval of each field alone (the spec's bounds on p entries, the
    actuator, the gains and the latency): a box whose corners validate then holds only
    valid vectors, and the validation per vector of a worst-case search (a whole scenario,
    several ms) checks nothing new."""
    from engine.spec.dispersions import parse_path

    out = scenario
    for path, v in values.items():
        out = _replaced(out, tuple(parse_path(path)), float(v))
        if out is None:
            return None
    return out


def _replaced(obj, parts: tuple, value: float):
    if not parts:
        return value if isinstance(obj, float) else None
    head, rest = parts[0], parts[1:]
    if isinstance(head, int):
        if not isinstance(obj, (list, tuple)) or not -len(obj) <= head < len(obj):
            return None
        new = _replaced(obj[head], rest, value)
        if new is None:
            return None
        items = list(obj)
        items[head] = new
        return type(obj)(items)
    if not hasattr(obj, "model_copy") or head not in type(obj).model_fields:
        return None
    new = _replaced(getattr(obj, head), rest, value)
    return None if new is None else obj.model_copy(update={head: new})
