"""engine.tables.lookup: both forms are numpy.interp (held beyond the ends) to rounding.

The reference is numpy's interp, which we did not write."""

import casadi as ca
import numpy as np
import pytest

from engine.tables import lookup

GRID = [0.0, 0.4, 1.1, 3.0, 7.5]
COLS = [[1.0, 2.0, 0.5, 5.0, 5.0], [3.0, 3.0, 3.0, 4.0, -2.0]]


@pytest.mark.parametrize("sym", [ca.SX, ca.MX])
@pytest.mark.parametrize("form", ["interpolant", "ramps"])
def test_lookup_is_numpy_interp_held_at_the_ends(sym, form):
    x = sym.sym("x")
    f = ca.Function("f", [x], lookup("t", GRID, COLS, x, form))
    xs = np.linspace(-2.0, 10.0, 1201)
    got = np.array([[float(v) for v in f(xv)] for xv in xs])
    for j, col in enumerate(COLS):
        assert np.allclose(got[:, j], np.interp(xs, GRID, col), rtol=1e-14, atol=1e-14)


def test_ramps_have_no_calls_and_numbers_work():
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], lookup("t", GRID, COLS, x, "ramps"))
    assert all(f.instruction_id(k) != ca.OP_CALL for k in range(f.n_instructions()))
    assert float(lookup("t", GRID, COLS, 2.0, "ramps")[0]) == pytest.approx(np.interp(2.0, GRID, COLS[0]))
    assert [float(v) for v in lookup("one", [2.0], [[5.0]], x)] == [5.0]


def test_bad_tables_are_refused():
    with pytest.raises(ValueError, match="strictly increasing"):
        lookup("t", [0.0, 1.0, 1.0], [[1.0, 2.0, 3.0]], 0.5)
    with pytest.raises(ValueError, match="3 values for 2"):
        lookup("t", [0.0, 1.0], [[1.0, 2.0, 3.0]], 0.5)
