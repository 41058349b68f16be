"""Low-overhead calls of CasADi functions on preallocated numpy buffers."""

from __future__ import annotations

import casadi as ca
import numpy as np


class FastCall:
    """Binds numpy arrays to a Function's inputs and outputs; ``__call__`` evaluates in place.

    Write inputs into ``args[i]`` (``args[i][:] = ...``) and read ``res[j]`` after the call.
    This avoids the conversion cost of ``Function.__call__`` (tens of microseconds per call).
    """

    def __init__(self, f: ca.Function):
        self.f = f
        self.args = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
        self.res = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        self._buf, self._eval = f.buffer()
        for i, a in enumerate(self.args):
            self._buf.set_arg(i, memoryview(a))
        for j, r in enumerate(self.res):
            self._buf.set_res(j, memoryview(r))
        self.calls = 0

    def __call__(self) -> None:
        self._eval()
        self.calls += 1
