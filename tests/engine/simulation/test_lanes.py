"""SIMD lane blocks against CasADi's own evaluation of the same functions.

The reference is CasADi's virtual machine (``Function.mapaccum``), which we did not write: a
lane block must give what K calls of the period function give, for every operation the lane
code implements, for calls of interpolant tables, and with the last lanes padded.
"""

from __future__ import annotations

import logging

import casadi as ca
import numpy as np
import pytest

from engine.simulation.compiled import compiler
from engine.simulation.lane_blocks import lane_blocks
from engine.simulation.lanes import LANES, Unsupported, block_source

pytestmark = pytest.mark.skipif(compiler() is None, reason="needs a C compiler")


def _every_operation() -> ca.Function:
    """(a (3), g (2), p (2)) -> (a_next, y): bounded, every lane operation, one table call."""
    a, g, p = ca.SX.sym("a", 3), ca.SX.sym("g", 2), ca.SX.sym("p", 2)
    x, y, z = a[0], a[1], a[2]
    u = ca.tanh(x) * 0.9  # in (-1, 1)
    pos = x * x + 1.5
    table = ca.interpolant("big_table", "linear", [np.linspace(-3.0, 3.0, 200)],
                           np.sin(np.linspace(-3.0, 3.0, 200)))
    terms = [x + y, x - y, x * y, x / pos, -x, y ** 2, 2 * z, ca.sqrt(pos), ca.exp(-pos),
             ca.log(pos), ca.sin(x), ca.cos(y), ca.tan(u), ca.asin(u), ca.acos(u), ca.atan(x),
             ca.atan2(x, y + 2.0), pos ** p[0], pos ** 2.5, ca.sinh(u), ca.cosh(u), ca.floor(x),
             ca.ceil(y), ca.fmod(x, 0.7), ca.erf(x), ca.log1p(pos), ca.expm1(u), ca.hypot(x, y),
             ca.copysign(x, y), ca.fabs(y), ca.sign(x), ca.sign(ca.floor(0.3 * y)),
             ca.fmin(x, y), ca.fmax(x, g[0]),
             x < y, x <= g[1], x == y, x != y, ca.logic_and(x < 0, y > 0),
             ca.logic_or(x > 0.5, y < -0.5), ca.logic_not(x > 0), ca.if_else(x < y, x, y),
             table(ca.fmin(ca.fmax(x, -3.0), 3.0))]
    s = sum(ca.sin(t * (k + 1) * 0.1) for k, t in enumerate(terms))
    a_next = ca.vertcat(z + 0.1 * ca.cos(s + p[1]), x + 0.05 * s, y - 0.1 * g[1] * x)
    return ca.Function("every_op", [a, g, p], [a_next, ca.vertcat(*terms)],
                       ["a", "g", "p"], ["a_next", "y"])


def test_lane_block_matches_casadi_for_every_operation():
    period, K, n = _every_operation(), 5, LANES + 3  # two groups, the second padded
    rng = np.random.default_rng(4)
    a0, g, p = rng.normal(size=(3, n)), rng.normal(size=(2, n)), rng.uniform(0.5, 1.5, (2, n))
    block = lane_blocks([period], [K])[0]
    assert block is not None
    a_all, y_all = block(n, a0, g, p)
    assert a_all.shape == (3, n, K) and y_all.shape == (period.nnz_out(1), n, K)
    acc = period.mapaccum(K)
    for s in range(n):
        ref_a, ref_y = (np.array(v) for v in acc(a0[:, s], ca.repmat(g[:, s], 1, K),
                                                 ca.repmat(p[:, s], 1, K)))
        # the same IEEE operations and the same C library: equal to the last bit
        assert np.array_equal(a_all[:, s], ref_a) and np.array_equal(y_all[:, s], ref_y)


def test_operation_without_lane_code_is_refused_and_falls_back(caplog):
    a, g, p = ca.SX.sym("a", 1), ca.SX.sym("g", 1), ca.SX.sym("p", 1)
    period = ca.Function("erfinv_period", [a, g, p], [a + ca.erfinv(0.5 * ca.tanh(a)), a])
    with pytest.raises(Unsupported, match="operation"):
        block_source(period, "x")
    with caplog.at_level(logging.WARNING):
        assert lane_blocks([period], [2]) == [None]
    assert "mapped CasADi" in caplog.text


def test_waiting_is_called_while_the_compilers_run(monkeypatch):
    """A Monte Carlo chunk beats its job while the lane blocks compile (once per machine)."""
    import time

    import engine.simulation.lane_blocks as lb

    load = lb._load
    monkeypatch.setattr(lb, "_load", lambda *a: (time.sleep(1.6), load(*a))[1])
    calls = []
    blocks = lane_blocks([_every_operation()], [2], waiting=lambda: calls.append(1))
    assert blocks[0] is not None and len(calls) >= 1
