"""The latency ``gnc.autopilot.delay_s`` as an uncertain parameter of the robust analysis.

- Gradients of the margins in delay_s (implicit-function theorem, ``engine.robust.margins``)
  against central differences of the margins recomputed from scratch by ``loop_margins``,
  inside a sample and at the box's lower bound 0 (where the step adds the latency's state),
  and against the closed form d PM / d tau = -w_c, d DM / d tau = -1 (a delay multiplies L
  by e^{-jw tau}: Skogestad & Postlethwaite, Multivariable Feedback Control, 2nd ed.,
  section 2.4.3), which the sampled loop meets up to its aliased terms (about (w_c/w_s)^2).
- On the two-stage example, delay_s alone uncertain: the fast path, the phase-margin worst
  case at the box's top (the margin falls with the delay) and its reproduction by writing
  it into the scenario (item 5 of issue 22).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from robust_cases import delay_loops, short_example, short_trajectory

from engine.robust.batch import batch_margins
from engine.robust.margins import gradient, margins
from engine.robust.reproduce import reproduce
from engine.robust.run import robust
from engine.spec import scenario_from_dict

KEYS = ["gm_low_db", "gm_high_db", "pm_deg", "delay_margin_s"]
LOWER, UPPER = np.array([2.0, 0.0]), np.array([3.0, 0.03])


@pytest.mark.parametrize("tau", [0.013, 0.0])
def test_delay_gradients_match_differences_and_the_closed_form(tau):
    theta = np.array([2.5, tau])
    grad = gradient(delay_loops, theta, LOWER, UPPER, KEYS)
    base = margins(delay_loops(theta[None])[0])
    h = 1e-6
    up = margins(delay_loops((theta + [0, h])[None])[0])[1]
    if tau > 0:
        dn, step = margins(delay_loops((theta - [0, h])[None])[0])[1], 2 * h
    else:  # one-sided at the bound, as ``gradient`` steps there
        dn, step = base[1], h
    for k in KEYS:
        fd = (up[k] - dn[k]) / step
        assert grad[k][1] == pytest.approx(fd, rel=2e-4, abs=1e-6), k
    wc = base[0].gain_crossover_rad_s
    alias = (wc * 0.01 / (2 * math.pi)) ** 2
    assert grad["pm_deg"][1] == pytest.approx(-math.degrees(wc), rel=10 * alias)
    assert grad["delay_margin_s"][1] == pytest.approx(-1.0, abs=10 * alias)


def test_batched_margins_of_loops_with_and_without_the_latency_state():
    """Samples on both sides of a whole sample: the whole samples are the factor z^-d, so the
    loops have two sizes (with and without the fraction's state); the batch groups them and
    equals ``loop_margins`` loop by loop, of the factored loop and of the augmented one (the
    chain of poles at z = 0 in the states, defective from two samples on: direct solves)."""
    thetas = np.array([[2.5, 0.0], [2.4, 0.004], [2.6, 0.01], [2.5, 0.017], [2.7, 0.0],
                       [2.5, 0.025]])
    loops = delay_loops(thetas)
    assert len({s.A.shape for s, _ in loops}) == 2
    assert [s.output_delay for s, _ in loops] == [0, 0, 1, 1, 0, 2]
    got = batch_margins([s for s, _ in loops], [m for _, m in loops])
    for (sys, modes), g in zip(loops, got, strict=True):
        for lp in ((sys, modes), (sys.augmented(), modes)):
            for k, v in margins(lp)[1].items():
                assert g[k] == pytest.approx(v, abs=1e-8) if math.isfinite(v) else g[k] == v, k


@pytest.mark.parametrize(("tau", "d"), [(0.0, 0), (0.01, 1), (0.03, 3), (0.034, 3)])
def test_whole_sample_factor_equals_the_loop_with_the_delay_states(tau, d):
    """z^-d outside the states (``open_loop(..., factored_delay=True)``) against the loop
    with the d samples as controller states (``factored_delay=False``), evaluated by direct
    solves of (zI - A) x = B: L and dL/domega (``response``), the single-loop evaluation of
    ``loop_margins`` and the batch's, at frequencies up to Nyquist (d = 0, 1, 3 samples at
    100 Hz; 0.034 s: 3 samples and a fraction)."""
    from dataclasses import replace

    from robust_cases import POINT, autopilot

    from engine.linearization.builder import build_linear_model
    from engine.linearization.effects import Effects
    from engine.linearization.loop import open_loop
    from engine.linearization.margins import _Loop
    from engine.robust.batch import _Loops, _modal
    from engine.robust.margins import response

    model = build_linear_model(POINT, Effects(actuator=True))
    ap = replace(autopilot(), delay_s=tau)
    factored = open_loop(model, ap, factored_delay=True)
    states = open_loop(model, ap)
    assert factored.output_delay == d
    assert states.A.shape[0] - factored.A.shape[0] == d
    w = np.array([1e-3, 0.7, 5.0, 31.0, 180.0, 314.0])
    z = np.exp(1j * w * ap.sample_time_s)

    def solved(sys):
        n = sys.A.shape[0]
        x = np.linalg.solve(z[:, None, None] * np.eye(n) - sys.A,
                            np.broadcast_to(sys.B, (w.size, n, 1)).astype(complex))
        return (sys.C @ x)[:, 0, 0] + sys.D[0, 0]

    direct = solved(states)
    scale = np.abs(direct)
    assert np.all(np.abs(solved(factored.augmented()) - direct) <= 1e-10 * scale)
    L, dL = response(factored, w)
    L_ref, dL_ref = response(states, w)
    assert np.all(np.abs(L - direct) <= 1e-10 * scale)
    assert np.all(np.abs(dL - dL_ref) <= 1e-9 * np.abs(dL_ref))
    assert np.all(np.abs(_Loop(factored)(w) - direct) <= 1e-10 * scale)
    lam, res, ok, A, B, C = _modal([factored])
    assert ok[0]
    batch = _Loops(lam, res, factored.D[0], A, B, C, ok, np.array([d]))(z[None, :])[0]
    assert np.all(np.abs(batch - direct) <= 1e-10 * scale)


def test_example_with_an_uncertain_delay_reproduces_its_worst_case():
    data = short_example()
    data["robust"] = {"parameters": [{"path": "gnc.autopilot.delay_s", "mode": "absolute",
                                      "distribution": {"kind": "uniform", "low": 0.0,
                                                       "high": 0.025}}]}
    scn = scenario_from_dict(data)
    traj = short_trajectory()
    res = robust(scn, samples=4, times=[30.0], trajectory=traj, verify=False, rerun=False)
    assert res.summary["fast_path"]
    worst = {w["margin"]: w for w in res.worst_cases}
    assert worst["pm_deg"]["parameters"]["gnc.autopilot.delay_s"] == pytest.approx(0.025)
    assert worst["pm_deg"]["value"] < worst["pm_deg"]["nominal"]
    for w in res.worst_cases:
        again = reproduce(scn, traj, w["time_s"], w["parameters"])
        assert again[w["margin"]] == pytest.approx(w["value"], abs=1e-6), w
