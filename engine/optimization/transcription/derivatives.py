"""Exact derivatives of an NLP whose expensive rows are node terms (``base.NodeTerm``).

CasADi's automatic Jacobian and Hessian of a whole transcribed NLP colour the full matrices
and sweep the whole expression graph once per colour. A collocation row couples all the states
of its interval, so the Jacobian needs some 60 colours, and each colour re-evaluates the
dynamics' derivatives at every node (the dynamics see 17 inputs). The Hessian's star colouring
adds as many forward-over-reverse sweeps, and CasADi's set-up time goes into the colourings.

A node term's inputs are decision variables as they are, so its derivatives with respect to w
are those of one node function, scattered: the node function's Jacobian and the Hessian of its
multiplier-weighted outputs are generated once as SX functions, mapped over the nodes and
summed into the NLP's sparse matrices by a constant sparse matrix (the same index arithmetic as
any sparse assembly, e.g. finite elements). The rest of the NLP (linear defects and linkage,
copies, boundary constraints, the objective), which is cheap, keeps CasADi's automatic
derivatives. The results equal CasADi's own to rounding (tests/engine/optimization/
test_node_derivatives.py); IPOPT takes them as its ``jac_g`` and ``hess_lag`` functions.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .base import NLP, NodeTerm, columns

THREADS = 2
MIN_THREADED_NODES = 8


def node_derivatives(nlp: NLP) -> dict[str, ca.Function]:
    """IPOPT's ``jac_g`` (x, p) -> (g, jac_g_x) and ``hess_lag`` (x, p, lam_f, lam_g) ->
    triu(Hessian of the Lagrangian) for ``nlp``; empty when it has no node terms."""
    if not nlp.terms:
        return {}
    w, p = ca.vertcat(*nlp.w), ca.MX.sym("p", 0, 1)
    g, g_rest = ca.vertcat(*nlp.g), ca.vertcat(*nlp.g_rest)
    ng, nw = g.numel(), w.numel()
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    jac = ca.jacobian(g_rest, w) + _assemble(ng, nw, [_jacobian(t, w) for t in nlp.terms])
    lagrangian = lam_f * nlp.f + ca.dot(lam_g, g_rest)
    hess = ca.triu(ca.hessian(lagrangian, w)[0]) + _assemble(
        nw, nw, [_hessian(t, w, lam_g) for t in nlp.terms])
    return {
        "jac_g": ca.Function("nlp_jac_g", [w, p], [g, jac], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [w, p, lam_f, lam_g], [hess],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }


def _jacobian(t: NodeTerm, w: ca.MX) -> tuple[np.ndarray, np.ndarray, ca.MX]:
    """(rows, columns, values) of the term's entries of d g / d w."""
    z, d = ca.SX.sym("z", t.idx.shape[0]), ca.SX.sym("d", t.data.shape[0])
    fn = ca.Function(f"jac_{t.fn.name()}", [z, d], [ca.jacobian(t.fn(z, d), z)])
    r, c = fn.sparsity_out(0).get_triplet()
    n = t.idx.shape[1]
    values = _mapped(fn, n)(columns(w, t.idx), ca.DM(t.data))
    return (t.rows[np.asarray(r, dtype=int), :].ravel(order="F"),
            t.idx[np.asarray(c, dtype=int), :].ravel(order="F"), ca.vec(values.nz[:]))


def _hessian(t: NodeTerm, w: ca.MX, lam_g: ca.MX) -> tuple[np.ndarray, np.ndarray, ca.MX]:
    """(rows, columns, values) of the term's entries of the upper triangle of
    sum_j lam_j d2 g_j / d w2."""
    z, d = ca.SX.sym("z", t.idx.shape[0]), ca.SX.sym("d", t.data.shape[0])
    lam = ca.SX.sym("lam", t.rows.shape[0])
    h = ca.triu(ca.hessian(ca.dot(lam, t.fn(z, d)), z)[0])
    fn = ca.Function(f"hess_{t.fn.name()}", [z, d, lam], [h])
    a, b = (np.asarray(v, dtype=int) for v in fn.sparsity_out(0).get_triplet())
    n = t.idx.shape[1]
    values = _mapped(fn, n)(columns(w, t.idx), ca.DM(t.data), columns(lam_g, t.rows))
    ga, gb = t.idx[a, :].ravel(order="F"), t.idx[b, :].ravel(order="F")
    return np.minimum(ga, gb), np.maximum(ga, gb), ca.vec(values.nz[:])


def _mapped(fn: ca.Function, n: int) -> ca.Function:
    """fn over n nodes; a long map runs on two threads (the nodes are independent, so the
    values are those of a serial map), so IPOPT's Jacobian and Hessian evaluations use both
    cores of a small machine."""
    return fn.map(n, "thread", THREADS) if n >= MIN_THREADED_NODES else fn.map(n)


def _assemble(nrow: int, ncol: int, parts) -> ca.MX:
    """The sparse (nrow x ncol) matrix summing every part's (row, column, value) entries."""
    rows = np.concatenate([p[0] for p in parts])
    cols = np.concatenate([p[1] for p in parts])
    keys, slot = np.unique(cols.astype(np.int64) * nrow + rows, return_inverse=True)
    sp = ca.Sparsity.triplet(nrow, ncol, (keys % nrow).tolist(), (keys // nrow).tolist())
    k = len(rows)
    gather = ca.DM(ca.Sparsity.triplet(len(keys), k, slot.tolist(), list(range(k))), 1.0)
    return ca.MX(sp, ca.mtimes(gather, ca.vertcat(*[p[2] for p in parts])))
