"""The collocation NLP's structured derivatives (``transcription.derivatives``) against CasADi's
automatic differentiation of the whole NLP expression graph, and against finite differences."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from engine.optimization import transcription as tr
from engine.optimization.problem import build_problem
from engine.optimization.transcription.derivatives import node_derivatives
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture(scope="module")
def nlp():
    """The two-stage problem on a coarse grid (every phase kind, all path constraints)."""
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    ts = scn.optimization.transcription
    coarse = ts.model_copy(update={"intervals": 2, "max_interval_burn_s": 60.0,
                                   "max_interval_coast_s": 1000.0})
    scn = scn.model_copy(update={"optimization": scn.optimization.model_copy(
        update={"transcription": coarse})})
    prob = build_problem(scn, screen_paths=False)
    return tr.make("collocation", degree=3).build(prob.ocp).nlp


def _point(nlp, seed: int):
    """The initial guess, moved off it so that no defect is zero."""
    rng = np.random.default_rng(seed)
    w0 = nlp.arrays()["x0"]
    return w0 * (1 + 1e-3 * rng.standard_normal(w0.size)), rng.standard_normal(nlp.blocks[-1].stop)


def test_terms_cover_every_collocation_and_path_block(nlp):
    names = {b.name for b in nlp.blocks}
    assert sum(n.endswith(".collocation") for n in names) == 7
    assert len(nlp.terms) > 7  # the path constraints are node terms too (none screened)


@pytest.mark.parametrize("seed", [0, 1])
def test_jacobian_and_hessian_equal_casadi_automatic_ones(nlp, seed):
    w, g = ca.vertcat(*nlp.w), ca.vertcat(*nlp.g)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    auto_j = ca.Function("J", [w], [ca.jacobian(g, w)])
    auto_h = ca.Function("H", [w, lam_f, lam_g],
                         [ca.triu(ca.hessian(lam_f * nlp.f + ca.dot(lam_g, g), w)[0])])
    fns = node_derivatives(nlp)
    wv, lv = _point(nlp, seed)
    p = np.zeros(0)
    gv, J = fns["jac_g"](wv, p)
    H = fns["hess_lag"](wv, p, 0.7, lv)
    J_ref, H_ref = auto_j(wv), auto_h(wv, 0.7, lv)
    assert np.allclose(np.array(gv).ravel(), np.array(ca.Function("g", [w], [g])(wv)).ravel(),
                       rtol=0, atol=1e-12)
    for mine, ref in ((J, J_ref), (H, H_ref)):
        # every nonzero of the reference lies in the structured sparsity, and the values agree
        assert ca.sparsify(ref).sparsity().is_subset(mine.sparsity())
        diff = np.abs(np.array((mine - ref).nonzeros()))
        scale = max(1.0, float(np.max(np.abs(np.array(ref.nonzeros())))))
        assert diff.max() <= 1e-11 * scale, diff.max()


def test_jacobian_columns_match_central_differences(nlp):
    """Columns of a state, a control and a copied duration against central differences of g."""
    w, g = ca.vertcat(*nlp.w), ca.vertcat(*nlp.g)
    g_fn = ca.Function("g", [w], [g])
    wv, _ = _point(nlp, 2)
    _, J = node_derivatives(nlp)["jac_g"](wv, np.zeros(0))
    J = J.sparse().toarray()
    offsets = np.cumsum([0] + [s.numel() for s in nlp.w])
    picks = [int(offsets[k]) + 5 for k, s in enumerate(nlp.w)
             if str(s).endswith(("stage 2.x", "stage 2.u", "stage 2.copies"))]
    assert len(picks) == 3
    for col in picks:
        h = 1e-6 * max(1.0, abs(wv[col]))
        up, down = wv.copy(), wv.copy()
        up[col] += h
        down[col] -= h
        fd = (np.array(g_fn(up)).ravel() - np.array(g_fn(down)).ravel()) / (2 * h)
        assert np.allclose(J[:, col], fd, rtol=1e-5, atol=1e-6), col
