"""One BLAS thread while IPOPT runs.

CasADi's IPOPT factorizes with MUMPS, which calls the OpenBLAS bundled with CasADi. On the small
dense fronts of a transcribed ascent, OpenBLAS's worker threads have next to nothing to do, and
they spin between calls, taking system time from the function evaluations, which compete for
the same cores. With one thread the solve is faster, with the same iterates
(benchmarks/optimize.py; figures in benchmarks/README.md). The thread count is restored
afterwards.
"""

from __future__ import annotations

import ctypes
import logging
import os
from collections.abc import Iterator
from contextlib import contextmanager

log = logging.getLogger(__name__)


_SONAME = "libcasadi-tp-openblas.so.0"  # as IPOPT's MUMPS loads it


def _casadi_openblas():
    """CasADi's OpenBLAS if the process has loaded it (the solver's plugin does), else None."""
    try:
        lib = ctypes.CDLL(_SONAME, mode=getattr(os, "RTLD_NOLOAD", 0) | os.RTLD_LAZY)
    except OSError as err:  # not loaded, or another platform's build: nothing to limit
        log.debug("no OpenBLAS thread control: %s", err)
        return None
    return lib if hasattr(lib, "openblas_set_num_threads") else None


@contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Run the block with CasADi's OpenBLAS on one thread (a no-op where there is none)."""
    lib = _casadi_openblas()
    if lib is None:
        yield
        return
    before = int(lib.openblas_get_num_threads())
    lib.openblas_set_num_threads(1)
    try:
        yield
    finally:
        lib.openblas_set_num_threads(before)
