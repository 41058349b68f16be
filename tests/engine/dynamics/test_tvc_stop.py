"""The TVC actuator against its hard stop and its rate limit.

The rule (scenario schema ``gnc.actuator``: "Second-order TVC actuator per axis, with rate and
position limits"; README ``gnc``: "TVC actuator (second order, rate and position limits)"): the
deflection follows the command through a rate-limited second-order servo, and the gimbal's
``max_deflection_deg`` is a mechanical stop, which the deflection never passes. The steps here
are RK4 steps of the actuator's right-hand side followed by the stop projection, as the 6-DoF
simulator takes them (``engine.simulation.sixdof.functions._rk4``), at dynamics steps of 1-10 ms
(wn h <= 0.6, where RK4 follows the servo).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from engine.dynamics.tvc import PhaseTvc, actuator_rates, stop_projection
from engine.spec.gnc import Actuator

LIMIT_DEG, RATE_DEG_S = 6.0, 20.0


def _tvc() -> PhaseTvc:
    return PhaseTvc(hinge_m=10.0, first_moment_kg_m=0.0, inertia_kg_m2=0.0, roll_arm_m=0.0,
                    n_engines=1, max_deflection_rad=math.radians(LIMIT_DEG), nozzle_exit_m=10.0)


def _fly(command_deg: float, h: float, t_end: float, project: bool = True):
    """Final state, effective deflections, rates (deg, deg/s) and the state's largest
    deflection over the steps, for a held step command."""
    act = Actuator(natural_frequency_rad_s=60.0, damping=0.7, rate_limit_deg_s=RATE_DEG_S)
    tvc = _tvc()
    x, u = ca.SX.sym("x", 6), ca.SX.sym("u", 3)
    d_dot, d_dd, deflection, _ = actuator_rates(act, tvc, x[0:3], x[3:6], u, True)
    f = ca.Function("f", [x, u], [ca.vertcat(d_dot, d_dd)])
    k1 = f(x, u)
    k2 = f(x + h / 2 * k1, u)
    k3 = f(x + h / 2 * k2, u)
    k4 = f(x + h * k3, u)
    xn = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    if project:
        d, dd = stop_projection(tvc, xn[0:3], xn[3:6])
        xn = ca.vertcat(d, dd)
    step = ca.Function("step", [x, u], [xn])
    seen = ca.Function("seen", [x, u], [deflection, d_dot])
    state, cmd = np.zeros(6), np.radians([command_deg, -command_deg, 0.5 * command_deg])
    defl, rate, peak = [], [], 0.0
    for _ in range(int(round(t_end / h))):
        state = np.asarray(step(state, cmd)).ravel()
        peak = max(peak, float(np.max(np.abs(np.degrees(state[0:3])))))
        eff, r = seen(state, cmd)
        defl.append(np.degrees(np.asarray(eff).ravel()))
        rate.append(np.degrees(np.asarray(r).ravel()))
    return np.degrees(state[0:3]), np.array(defl), np.array(rate), peak


def test_deflection_never_passes_the_stop_for_a_command_far_past_it():
    """A 60 deg command against a 6 deg stop: the state and the effective deflection stay at
    or inside 6 deg on every step, and reach it (the stop, not the command, holds them)."""
    for h in (0.001, 0.002, 0.005, 0.01):
        final, defl, _, peak = _fly(60.0, h, 1.5)
        assert np.all(np.abs(defl) <= LIMIT_DEG * (1 + 1e-12)), h
        assert peak <= LIMIT_DEG * (1 + 1e-12), (h, peak)
        assert np.all(np.abs(final) <= LIMIT_DEG * (1 + 1e-12)), (h, final)
        assert np.allclose(np.abs(final), LIMIT_DEG, rtol=1e-12), (h, final)


def test_rate_limit_holds_on_the_way_to_the_stop():
    """The deflection rate never exceeds the actuator's rate limit, and the 6 deg travel takes
    at least 6 / 20 = 0.3 s (a rate-limited servo cannot be faster)."""
    h = 0.002
    _, defl, rate, _ = _fly(60.0, h, 1.0)
    assert np.all(np.abs(rate) <= RATE_DEG_S * (1 + 1e-12))
    first = int(np.argmax(np.abs(defl[:, 0]) >= LIMIT_DEG - 1e-9))
    assert (first + 1) * h >= LIMIT_DEG / RATE_DEG_S - h
    assert np.max(np.abs(rate[first + 1:, 0:2])) == 0.0  # stopped dead at the stop


def test_without_the_projection_the_step_overshoots():
    """The failure the projection removes (so the test above can fail): the free state ends a
    step past the stop by up to (rate limit) x (step)."""
    _, _, _, peak = _fly(60.0, 0.01, 1.5, project=False)
    assert peak > LIMIT_DEG * 1.001


def test_inside_the_stop_the_servo_is_unchanged():
    """A 3 deg command settles at 3 deg (second-order servo, unit DC gain)."""
    final, _, _, peak = _fly(3.0, 0.002, 2.0)
    assert np.allclose(final, [3.0, -3.0, 1.5], atol=1e-6)
