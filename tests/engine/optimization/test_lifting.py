"""Lifted phase quantities keep the collocation NLP banded (``transcription.lifting``)."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from engine.optimization import transcription as tr
from engine.optimization.problem import build_problem
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_no_hessian_column_spans_a_phase():
    """Unlifted, a duration or a payload mass couples to every later node: columns of the
    two-stage Hessian held up to 3,521 entries. Lifted, no column holds more than one interval's
    worth, and the copies start equal to what they copy."""
    prob = build_problem(load_scenario(EXAMPLES / "small_launcher_2stage.json"))
    nlp = tr.make("collocation", degree=3).build(prob.ocp).nlp
    w, g = ca.vertcat(*nlp.w), ca.vertcat(*nlp.g)
    lag = nlp.f + ca.dot(ca.MX.sym("lam", g.numel()), g)
    H = ca.hessian(lag, w)[0].sparsity()
    degree = np.diff(np.array(H.colind()))
    assert degree.max() < 200, degree.max()
    a = nlp.arrays()
    gv = np.array(ca.Function("g", [w], [g])(a["x0"])).ravel()
    copies = [b for b in nlp.blocks if b.name.endswith((".copy", ".copy_chain"))]
    assert len(copies) >= len(prob.ocp.phases)
    for b in copies:
        assert np.max(np.abs(gv[b.start:b.stop])) < 1e-9, b.name
