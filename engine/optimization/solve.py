"""Solve a transcribed problem with IPOPT: options, progress and cancellation per iteration,
and an honest report of the outcome (status, iterations, worst constraint, timings)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from .blas import single_threaded_blas
from .transcription.base import NLP, Built
from .transcription.derivatives import node_derivatives

log = logging.getLogger(__name__)

DEFAULT_IPOPT = {
    "mu_strategy": "adaptive",
    # MUMPS ICNTL(8) = 8, simultaneous row and column iterative scaling of the KKT matrix:
    # on the three-stage ascent it keeps MUMPS from delaying pivots, and a factorization costs
    # a sixth of IPOPT's default automatic choice (benchmarks/optimize.py).
    "mumps_scaling": 8,
    # MUMPS ICNTL(7) = 0, approximate minimum degree ordering of the KKT matrix: the same
    # iterates as MUMPS's automatic choice, a fifth less time in the linear algebra on the
    # three-stage ascent (benchmarks/optimize.py)
    "mumps_pivot_order": 0,
    "tol": 1e-8,
    "acceptable_tol": 1e-6,
    "max_iter": 500,
    "print_level": 0,
    "sb": "yes",
}

_STATUS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "acceptable",
    "Infeasible_Problem_Detected": "infeasible",
    "Restoration_Failed": "restoration_failed",
    "Maximum_Iterations_Exceeded": "iteration_limit",
    "Maximum_CpuTime_Exceeded": "time_limit",
    "User_Requested_Stop": "cancelled",
    "Search_Direction_Becomes_Too_Small": "search_direction_too_small",
    "Error_In_Step_Computation": "step_computation_error",
    "Invalid_Number_Detected": "invalid_number",
}


@dataclass
class SolveReport:
    """Outcome of a solve. ``converged`` is True only for optimal or acceptable points.
    ``objective`` is the NLP's (scaled) objective; the launcher result gives it in physical
    units. The worst constraint is the one worst in the NLP's scaling."""

    status: str
    ipopt_status: str
    converged: bool
    iterations: int
    objective: float
    max_constraint_violation: float  # of the worst constraint (scaled ranking), its own units
    worst_constraint: str
    setup_s: float
    solve_s: float
    function_eval_s: float
    violations: list[dict[str, Any]] = field(default_factory=list)
    max_constraint_violation_scaled: float = 0.0  # the same, divided by its NLP scale


class _Iteration(ca.Callback):
    """IPOPT iteration callback: progress, and a request to stop when cancelled."""

    def __init__(self, nx: int, ng: int, progress, should_cancel, max_iter: int):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.count = nx, ng, 0
        self.progress, self.should_cancel, self.max_iter = progress, should_cancel, max_iter
        self.construct("ascent_iteration", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        name = ca.nlpsol_out(i)
        if name == "f":
            return ca.Sparsity.scalar()
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if name in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        self.count += 1
        if self.progress is not None:
            self.progress(min(self.count / self.max_iter, 0.99), f"IPOPT iteration {self.count}")
        stop = self.should_cancel is not None and self.should_cancel()
        return [1 if stop else 0]


def violations(nlp: NLP, g: np.ndarray, lbg: np.ndarray, ubg: np.ndarray) -> list[dict]:
    """Worst violation per constraint block, worst first, ranked on the NLP's scaled values
    (g, lbg and ubg are divided by each block's scale), the measure IPOPT converges on. Raw
    values mix units: on a converged solve the terminal h.h (4.5e21 m^4/s^2) read 2.65e10,
    6e-12 of itself, and outranked every constraint. Each entry gives ``violation_scaled``
    and ``violation``, the same in the constraint's own units."""
    out = []
    for b in nlp.blocks:
        sl = slice(b.start, b.stop)
        scaled = np.maximum(lbg[sl] - g[sl], g[sl] - ubg[sl]).clip(min=0)
        if len(scaled):
            j = int(np.argmax(scaled))
            out.append({"name": b.name, "violation_scaled": float(scaled[j]),
                        "violation": float(scaled[j] * b.scale[j]), "index": j})
    return sorted(out, key=lambda v: -v["violation_scaled"])


def solve(built: Built, options: dict | None = None, progress: Callable | None = None,
          should_cancel: Callable | None = None, setup_s: float = 0.0) -> tuple[np.ndarray, SolveReport]:
    """Run IPOPT on a built transcription; never raises on a failed solve."""
    nlp = built.nlp
    t0 = time.perf_counter()
    opts = {**DEFAULT_IPOPT, **(options or {})}
    arrays = nlp.arrays()
    w, g = ca.vertcat(*nlp.w), ca.vertcat(*nlp.g)
    cb = _Iteration(w.numel(), g.numel(), progress, should_cancel, int(opts["max_iter"]))
    solver = ca.nlpsol("ascent_nlp", "ipopt", {"x": w, "f": nlp.f, "g": g},
                       {"ipopt": opts, "print_time": False, "iteration_callback": cb,
                        "error_on_fail": False, **node_derivatives(nlp)})
    setup_s += time.perf_counter() - t0
    t1 = time.perf_counter()
    with single_threaded_blas():
        sol = solver(x0=arrays["x0"], lbx=arrays["lbx"], ubx=arrays["ubx"],
                     lbg=arrays["lbg"], ubg=arrays["ubg"])
    solve_s = time.perf_counter() - t1
    stats = solver.stats()
    wopt = np.array(sol["x"]).ravel()
    gv = np.array(sol["g"]).ravel()
    viol = violations(nlp, gv, arrays["lbg"], arrays["ubg"])
    raw = stats.get("return_status", "unknown")
    status = _STATUS.get(raw, raw)
    feval = sum(v for k, v in stats.items() if k.startswith("t_wall_nlp_"))
    report = SolveReport(
        status=status, ipopt_status=raw, converged=status in ("optimal", "acceptable"),
        iterations=int(stats.get("iter_count", 0)), objective=float(sol["f"]),
        max_constraint_violation=viol[0]["violation"] if viol else 0.0,
        worst_constraint=viol[0]["name"] if viol else "", setup_s=setup_s, solve_s=solve_s,
        function_eval_s=float(feval), violations=[v for v in viol[:10] if v["violation"] > 0],
        max_constraint_violation_scaled=viol[0]["violation_scaled"] if viol else 0.0,
    )
    log.info("IPOPT %s after %d iterations (%.3f s)", raw, report.iterations, solve_s)
    return wopt, report
