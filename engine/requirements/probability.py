"""Probability of success of a requirement over a campaign, with its Wilson score interval.

Wilson, E. B. (1927). Probable inference, the law of succession, and statistical inference.
Journal of the American Statistical Association 22(158), 209-212. With s successes in n trials,
p = s/n and z the two-sided normal quantile (1.959964 for 95 %):

    centre = (p + z^2 / (2n)) / (1 + z^2 / n)
    half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / (4 n^2))

The interval [centre - half, centre + half] stays inside [0, 1] and is sensible at p = 0 or 1,
unlike the normal-approximation interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

Z95 = 1.959963984540054  # scipy.stats.norm.ppf(0.975)


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion; (0, 1) when n = 0."""
    if n <= 0:
        return 0.0, 1.0
    if not 0 <= successes <= n:
        raise ValueError(f"successes: must be in [0, {n}], got {successes}")
    p = successes / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class RequirementProbability:
    """Campaign outcome of one requirement.

    ``verdict`` is ``met`` when the interval lies at or above the required probability,
    ``not met`` when it lies below, and ``undetermined`` otherwise (more samples needed).
    """

    name: str
    expression: str
    required: float
    n: int
    successes: int
    probability: float
    low: float
    high: float
    worst_sample: int | None
    worst_margin: float | None
    unit: str

    @property
    def width(self) -> float:
        return self.high - self.low

    @property
    def verdict(self) -> str:
        if self.low >= self.required:
            return "met"
        if self.high < self.required:
            return "not met"
        return "undetermined"

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "expression": self.expression, "required": self.required,
                "n": self.n, "successes": self.successes, "probability": self.probability,
                "interval_95": [self.low, self.high], "verdict": self.verdict,
                "worst_sample": self.worst_sample, "worst_margin": self.worst_margin,
                "unit": self.unit}


def requirement_probability(name: str, expression: str, required: float, passed: list[bool],
                            margins: list[float], samples: list[int],
                            unit: str = "") -> RequirementProbability:
    """Probability of success and interval from per-sample outcomes (failed runs count as
    failures; their margin is NaN)."""
    n = len(passed)
    s = int(sum(bool(p) for p in passed))
    low, high = wilson_interval(s, n)
    finite = [(m, k) for m, k in zip(margins, samples, strict=True) if math.isfinite(m)]
    failed_run = [k for p, m, k in zip(passed, margins, samples, strict=True)
                  if not p and not math.isfinite(m)]
    if failed_run:
        worst_k, worst_m = failed_run[0], None
    elif finite:
        worst_m, worst_k = min(finite)
    else:
        worst_k, worst_m = None, None
    return RequirementProbability(name, expression, required, n, s, s / n if n else math.nan,
                                  low, high, worst_k, worst_m, unit)


def intervals_narrow(probabilities: list[RequirementProbability], width: float) -> bool:
    """The adaptive stopping test: every interval narrower than ``width`` (False if none)."""
    return bool(probabilities) and all(p.width < width for p in probabilities)
