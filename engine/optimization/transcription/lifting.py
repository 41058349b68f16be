"""Phase-wide quantities lifted into per-interval copies, so that the NLP stays banded.

A phase's start time and duration, and the entries of p that depend on decision variables
(start and ignition times, a kick angle, the payload mass, the launch azimuth), enter the
dynamics at every node. Passed as they are, each is a dense row and column of the Hessian of the
Lagrangian, coupled to every node of the phase and of the phases after it. CasADi's star
colouring of that Hessian, when the NLP is built, then costs O(n) per dense row and column
(a large part of a problem's set-up), and the factorization carries them too.

Here each interval of the phase gets its own copy of these quantities as decision variables,
chained by linear equalities (copy 0 equals the quantities, copy k+1 equals copy k), the usual
device of direct transcription that trades a few variables for sparsity (Betts, Practical
Methods for Optimal Control Using Nonlinear Programming, 2nd ed., SIAM 2010). Every nonlinear
row then involves one interval's states, controls and copy only. The problem is the same: the
equalities are linear and hold at the initial guess. Radau collocation uses it (a shorter set-up;
benchmarks/README.md); multiple shooting, whose cost is the RK4
derivatives, gains nothing from it and does not.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .base import NLP


def interval_copies(nlp: NLP, name: str, value: ca.MX, n: int
                    ) -> tuple[ca.MX, slice, np.ndarray]:
    """n chained copies of the column ``value`` (a function of earlier decision variables), as
    an (m x n) matrix whose column k interval k uses, with their slice of w and scale (m,).
    Each entry is scaled by its magnitude at the initial guess (at least 1)."""
    m = value.numel()
    w0 = np.concatenate([np.ravel(g) for g in nlp.w0])
    guess = np.array(ca.Function("copy_guess", [ca.vertcat(*nlp.w)], [value])(w0)).ravel()
    scale = np.maximum(np.abs(guess), 1.0)
    Z, sl = nlp.var(f"{name}.copies", m * n, -np.inf, np.inf, np.tile(guess, n),
                    np.tile(scale, n))
    Z = ca.reshape(Z, m, n)
    nlp.con(f"{name}.copy", Z[:, 0] - value, 0, 0, scale)
    if n > 1:
        nlp.con(f"{name}.copy_chain", Z[:, 1:] - Z[:, :-1], 0, 0, np.tile(scale, n - 1))
    return Z, sl, scale


def spread(Z: ca.MX, per_interval: int) -> ca.MX:
    """The copies of ``interval_copies`` repeated for each of the ``per_interval`` nodes of
    their interval (one sparse product, not a slice per node)."""
    n = Z.shape[1]
    E = ca.DM(ca.Sparsity.triplet(n, n * per_interval,
                                  list(np.repeat(np.arange(n), per_interval)),
                                  list(range(n * per_interval))), 1.0)
    return ca.mtimes(Z, E)
