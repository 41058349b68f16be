"""IPOPT runs with CasADi's OpenBLAS on one thread, restored afterwards (``optimization.blas``)."""

from __future__ import annotations

import sys

import casadi as ca
import pytest

from engine.optimization.blas import _casadi_openblas, single_threaded_blas


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the bundled library's name")
def test_blas_threads_are_one_inside_and_restored_after():
    x = ca.MX.sym("x", 2)
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": ca.sumsqr(x - 1)},
                       {"ipopt": {"print_level": 0, "sb": "yes"}, "print_time": False})
    lib = _casadi_openblas()  # loaded with the IPOPT plugin
    assert lib is not None
    lib.openblas_set_num_threads(2)
    with single_threaded_blas():
        assert lib.openblas_get_num_threads() == 1
        assert float(solver(x0=[0, 0])["f"]) < 1e-12
    assert lib.openblas_get_num_threads() == 2
