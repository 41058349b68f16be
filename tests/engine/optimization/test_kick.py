"""A free kick in a time-ended phase: its law has no kink inside the phase, the last
collocation node included (``problem._kick_cap``, ``engine.gnc.attitude_laws.kick_angle``)."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from engine.optimization.problem import build_problem
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_the_kick_law_is_smooth_through_the_phase_end():
    """One-sided time derivatives of the pitch-over's acceleration at its end agree. With the
    law capped at the kick angle itself, the pitch rate jumps from kick/T to 0 at the end, where
    a Radau collocation node sits: IPOPT stalled on that kink."""
    prob = build_problem(load_scenario(EXAMPLES / "small_launcher_2stage.json"))
    j = [ph.name for ph in prob.ocp.phases].index("pitch-over")
    ph = prob.ocp.phases[j]
    t0, t1 = float(ph.guess.t[0]), float(ph.guess.t[-1])
    starts = [ca.DM(float(q.guess.t[0])) for q in prob.ocp.phases[: j + 1]]
    p = ca.DM(prob.ocp.params(j, ca.DM(prob.ocp.p_nominal), starts))
    x = ph.guess.x[-1]

    def accel(t: float) -> np.ndarray:
        return np.array(ph.dynamics(t, x, ca.DM.zeros(0), p)).ravel()[3:6]

    h = 1e-4
    left = (accel(t1) - accel(t1 - h)) / h
    right = (accel(t1 + h) - accel(t1)) / h
    mid = 0.5 * (t0 + t1)
    turning = (accel(mid + h) - accel(mid - h)) / (2 * h)  # while the axis pitches over
    assert t1 > t0
    assert np.linalg.norm(right - left) < 1e-3 * np.linalg.norm(turning)
