"""Wilson score intervals (Wilson 1927, JASA 22:209-212) and the adaptive stopping rule."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from engine.montecarlo import run_in_batches
from engine.requirements.probability import Z95, requirement_probability, wilson_interval
from engine.spec.dispersions import Stopping


def test_wilson_hand_computed_case():
    # 8 successes in 10 at 95 %: p = 0.8, z^2 = 3.841459, 1 + z^2/n = 1.3841459,
    # centre = (0.8 + 0.1920729) / 1.3841459 = 0.716740,
    # half = 1.959964 / 1.3841459 * sqrt(0.016 + 0.0096036) = 0.226577.
    low, high = wilson_interval(8, 10)
    assert low == pytest.approx(0.716740 - 0.226577, abs=2e-6)
    assert high == pytest.approx(0.716740 + 0.226577, abs=2e-6)
    assert (round(low, 4), round(high, 4)) == (0.4902, 0.9433)


def test_wilson_edges():
    # s = n: [n / (n + z^2), 1]; s = 0: [0, z^2 / (n + z^2)]
    n = 50
    assert wilson_interval(n, n) == pytest.approx((n / (n + Z95**2), 1.0))
    assert wilson_interval(0, n) == pytest.approx((0.0, Z95**2 / (n + Z95**2)))
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


def test_wilson_matches_statsmodels_when_installed():
    try:
        from statsmodels.stats.proportion import proportion_confint
    except ImportError:  # not a dependency; the hand-computed case above is the reference
        return
    for s, n in [(0, 7), (3, 7), (7, 7), (481, 500), (9990, 10000)]:
        assert wilson_interval(s, n) == pytest.approx(
            proportion_confint(s, n, alpha=0.05, method="wilson"), abs=1e-12)


def test_requirement_probability_verdicts_and_worst():
    r = requirement_probability("r", "x < 1", 0.9, [True] * 99 + [False],
                                [1.0] * 99 + [-2.0], list(range(100)), "m")
    assert r.successes == 99 and r.probability == 0.99
    assert r.verdict == "met"  # lower bound 0.9455 >= 0.9
    assert r.worst_sample == 99 and r.worst_margin == -2.0
    r = requirement_probability("r", "x < 1", 0.999, [True] * 10, [1.0] * 10, list(range(10)))
    assert r.verdict == "undetermined"
    r = requirement_probability("r", "x < 1", 0.99, [False] * 30, [math.nan] * 30,
                                list(range(30)))
    assert r.verdict == "not met" and r.worst_sample == 0 and r.worst_margin is None


class FakeRunner:
    """Known outcomes: outcome(k) -> tuple of booleans per requirement."""

    def __init__(self, outcome):
        self.outcome, self.calls = outcome, []

    def __call__(self, a, b):
        self.calls.append((a, b))
        return SimpleNamespace(passed=np.array([self.outcome(k) for k in range(a, b)], bool))


def test_adaptive_stopping_halts_at_the_first_narrow_checkpoint():
    # All pass: width(n) = z^2 / (n + z^2) < 0.02 first for n > 188.2; checkpoints are
    # 100, 150, 200, ... so the campaign stops at 200.
    fake = FakeRunner(lambda k: (True, False))
    parts, reason = run_in_batches(fake, Stopping(rule="wilson", width=0.02, batch=50,
                                                  min_samples=100), 1000)
    assert reason == "wilson"
    assert fake.calls == [(0, 100), (100, 150), (150, 200)]
    assert sum(len(p.passed) for p in parts) == 200


def test_adaptive_stopping_mixed_outcomes_and_cap():
    # p = 3/4 (k % 4 != 0): width ~ 2 z sqrt(p(1-p)/n) < 0.1 needs n ~ 290; with checkpoints
    # every 40 from 40, the first narrow one is the expected stop.
    fake = FakeRunner(lambda k: (k % 4 != 0,))
    stop = Stopping(rule="wilson", width=0.1, batch=40, min_samples=40)
    expected = next(n for n in range(40, 2000, 40)
                    if np.subtract(*wilson_interval(3 * n // 4, n)[::-1]) < 0.1)
    parts, reason = run_in_batches(fake, stop, 2000)
    assert reason == "wilson" and fake.calls[-1][1] == expected == 320
    fake = FakeRunner(lambda k: (k % 2 == 0,))
    parts, reason = run_in_batches(fake, Stopping(rule="wilson", width=0.01, batch=25,
                                                  min_samples=30), 130)
    assert reason == "max_samples" and fake.calls == [(0, 30), (30, 55), (55, 80), (80, 105),
                                                      (105, 130)]
