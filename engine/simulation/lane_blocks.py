"""Compiled lane blocks (``lanes``) of a scenario's phases, cached by hash, called through ctypes.

Each phase's block is its own shared library, named by the sha256 of its source, the flags and
the machine's instruction set (``-march=native``), and the phases are compiled concurrently.
Floating-point contraction is off, so a lane computes exactly what CasADi's generated C
computes for one trajectory. Any failure (no compiler, an operation without lane code, a
compiler error) leaves the phase on the mapped CasADi path, with a warning logged.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import os
import platform
import subprocess
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, wait
from pathlib import Path

import casadi as ca
import numpy as np

from .compiled import build_library, cache_dir, compiler
from .lanes import LANES, Unsupported, block_source

log = logging.getLogger(__name__)

LANE_CFLAGS = ("-O2", "-march=native", "-ffp-contract=off", "-fno-math-errno", "-fPIC",
               "-shared")
_P = ctypes.POINTER(ctypes.c_double)


def _machine() -> str:
    """The instruction-set flags of this CPU (``-march=native`` code runs only where built)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return line
    except OSError:
        pass
    return platform.machine() + platform.processor()


class LaneBlock:
    """K periods of ``LANES`` trajectories per call; ``__call__`` takes any number of them."""

    def __init__(self, fn, n_a: int, n_y: int, per_block: int):
        self.fn, self.n_a, self.n_y, self.K = fn, n_a, n_y, per_block

    def __call__(self, n: int, a0: np.ndarray, g: np.ndarray, p: np.ndarray):
        """(a after each period (n_a, n, K), period outputs (n_y, n, K)) from a0 (n_a, n)."""
        groups = -(-n // LANES)
        cols = np.minimum(np.arange(groups * LANES), n - 1)  # the last group padded
        a_out = np.empty((groups, self.K, self.n_a, LANES))
        y_out = np.empty((groups, self.K, self.n_y, LANES))
        for k in range(groups):
            c = cols[k * LANES:(k + 1) * LANES]
            ins = [np.ascontiguousarray(v[:, c], dtype=float) for v in (a0, g, p)]
            self.fn(*(v.ctypes.data_as(_P) for v in ins), a_out[k].ctypes.data_as(_P),
                    y_out[k].ctypes.data_as(_P), self.K)
        # (groups, K, rows, lanes) -> (rows, groups * lanes, K), padding dropped
        a_all = a_out.transpose(2, 0, 3, 1).reshape(self.n_a, groups * LANES, self.K)[:, :n]
        y_all = y_out.transpose(2, 0, 3, 1).reshape(self.n_y, groups * LANES, self.K)[:, :n]
        return a_all, y_all


def lane_blocks(periods: list[ca.Function], per_block: list[int],
                waiting: Callable[[], object] | None = None) -> list[LaneBlock | None]:
    """A compiled lane block per period function, None where it could not be built.
    ``waiting()`` is called about once a second while compilers run (a job's heartbeat)."""
    cc = compiler()
    if cc is None:
        log.warning("no C compiler found; batches run on the mapped CasADi functions")
        return [None] * len(periods)
    jobs = []
    for i, f in enumerate(periods):
        name = f"lanes_{i}"
        try:
            source = block_source(f, name)
        except Unsupported as err:
            log.warning("%s; phase %d runs on the mapped CasADi functions", err, i)
            jobs.append(None)
            continue
        key = source + " ".join(LANE_CFLAGS) + _machine()
        digest = hashlib.sha256(key.encode()).hexdigest()[:24]
        jobs.append((name, source, cache_dir() / f"ascent_lanes_{digest}.so"))
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        futures = [pool.submit(lambda j=j: j and _load(cc, *j)) for j in jobs]
        while wait(futures, timeout=1.0).not_done:
            if waiting is not None:
                waiting()
        built = [f.result() for f in futures]
    return [None if fn is None else LaneBlock(fn, f.nnz_out(0), f.nnz_out(1), k)
            for fn, f, k in zip(built, periods, per_block, strict=True)]


def _load(cc: str, name: str, source: str, lib: Path):
    if not lib.exists():
        try:
            build_library(cc, source, lib, LANE_CFLAGS)
        except (OSError, subprocess.CalledProcessError) as err:
            log.warning("lane block %s did not compile (%s); using CasADi's", name, err)
            return None
    fn = getattr(ctypes.CDLL(str(lib)), f"{name}_block")
    fn.argtypes = [_P] * 5 + [ctypes.c_int]
    fn.restype = ctypes.c_int
    return fn
