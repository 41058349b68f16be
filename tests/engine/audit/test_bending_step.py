"""The audit's RK4 step check on bending modes (``engine.audit.integration``).

The damping rate the classical RK4 step adds to an undamped oscillator is checked against a
second method, the oscillator stepped by RK4 itself (Hairer & Wanner, Solving ODEs II, sec.
IV.2: the step's stability function R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 on z = i w h).
"""

import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from engine.audit.integration import STEP_SHARE, coarse_bending_step, rate_for, rk4_damping_rate
from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def _rk4_decay(w: float, h: float, steps: int = 200) -> float:
    """-ln(amplitude ratio) / time of x'' = -w^2 x stepped by RK4 (energy norm)."""
    f = lambda y: np.array([y[1], -w * w * y[0]])  # noqa: E731
    y = np.array([1.0, 0.0])
    for _ in range(steps):
        k1 = f(y)
        k2 = f(y + h / 2 * k1)
        k3 = f(y + h / 2 * k2)
        k4 = f(y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    amp = math.hypot(y[0], y[1] / w)
    return -math.log(amp) / (steps * h)


@pytest.mark.parametrize("f_hz, rate_hz", [(25.0, 100.0), (15.0, 100.0), (30.0, 400.0)])
def test_rk4_damping_rate_matches_the_oscillator_stepped_by_rk4(f_hz, rate_hz):
    w, h = 2 * math.pi * f_hz, 1 / rate_hz
    assert rk4_damping_rate(w, h) == pytest.approx(_rk4_decay(w, h), rel=1e-9)


def test_the_rate_found_holds_the_step_to_its_share_of_the_structural_damping():
    w, zeta = 2 * math.pi * 25.0, 0.01
    r = rate_for(w, zeta)
    assert rk4_damping_rate(w, 1 / r) == pytest.approx(STEP_SHARE * zeta * w, rel=1e-6)


def _result(scn, rate_hz):
    """A 6-DoF result's shape for the check: 400 s with the phases in turn, 50 s each."""
    scn = scn.model_copy(update={"gnc": scn.gnc.model_copy(update={
        "sixdof": scn.gnc.sixdof.model_copy(update={"dynamics_rate_hz": rate_hz})})})
    t = np.linspace(0.0, 400.0, 401)
    phase = np.minimum(t // 50, len(scn.mission.phases) - 1).astype(int)
    return SimpleNamespace(dof=6, scenario=scn, time_s=t, phase_index=phase)


def test_the_small_example_warns_at_100_hz_and_not_at_the_rate_it_names():
    scn = scenario_from_dict(json.loads(EXAMPLE.read_text()))
    found = coarse_bending_step(_result(scn, 100.0))
    assert [f.code for f in found] == ["bending_step_coarse"]
    assert found[0].channel == "vehicle.flexibility.bending[0].frequency_hz"
    named = float(found[0].message.split("dynamics_rate_hz = ")[1].split(" Hz")[0])
    assert named % scn.gnc.autopilot.rate_hz == 0
    assert coarse_bending_step(_result(scn, named)) == []
    assert coarse_bending_step(SimpleNamespace(dof=3, scenario=scn)) == []
