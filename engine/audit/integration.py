"""Audit check of the 6-DoF integration: a bending mode too fast for the fixed RK4 step.

The 6-DoF steps its dynamics with classical RK4 at ``gnc.sixdof.dynamics_rate_hz`` in every
burning phase; the check reads the phases with a TVC loop. On a lightly damped mode x'' + 2 zeta w x' + w^2 x = 0 the step multiplies
the mode's amplitude by |R(i w h)| with R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, the method's
stability function (Hairer & Wanner, Solving Ordinary Differential Equations II, 2nd ed.,
sec. IV.2; Butcher, Numerical Methods for ODEs, sec. 238). |R(i theta)| < 1 for
0 < theta < 2 sqrt(2): the step adds a damping rate -ln|R(i w h)| / h of its own, about
w^6 h^5 / 144 for small w h. Where it exceeds the structural rate zeta w, the simulated mode
is twice as damped as specified, and it may hide a bending-loop instability the linear
analysis (exact in the mode) finds; the check warns beyond ``STEP_SHARE`` of it. At 100 Hz
a 25 Hz mode (w h = 1.57) is damped by the step 5 times more than by a 1 % structure.
"""

from __future__ import annotations

import math

import numpy as np

from .finding import Finding

STEP_SHARE = 0.2
"""Largest share of a mode's structural damping rate the step may add: a bending mode's
phase-stabilization or gain-stabilization is read at its specified damping, and a
lightly damped mode is where the step's damping matters most."""

THETA_STABLE = 2.0 * math.sqrt(2.0)
"""w h beyond which RK4 amplifies an undamped oscillation (|R(i theta)| > 1)."""


def rk4_damping_rate(omega: float, h: float) -> float:
    """The damping rate (1/s) the RK4 step of size h adds to an oscillation of omega rad/s
    (module docstring); negative where the step amplifies it."""
    th = omega * h
    re = 1.0 - th**2 / 2.0 + th**4 / 24.0
    im = th - th**3 / 6.0
    return -math.log(math.hypot(re, im)) / h


def rate_for(omega: float, zeta: float) -> float:
    """The lowest dynamics rate (Hz) whose RK4 damping of the mode is at most ``STEP_SHARE``
    of its structural rate zeta omega (bisection on the monotone small-step branch)."""
    lo, hi = 1e-7, min(THETA_STABLE, 2.5) / omega  # h: lo meets the bound, hi does not
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        ok = rk4_damping_rate(omega, mid) <= STEP_SHARE * zeta * omega
        lo, hi = (mid, hi) if ok else (lo, mid)
    return 1.0 / lo


def _multiple(scn, rate: float) -> float:
    """The lowest multiple of the autopilot rate at or above ``rate`` (the dynamics rate must
    be one)."""
    ap = scn.gnc.autopilot.rate_hz
    return ap * math.ceil(rate / ap - 1e-9)


def _loop_times(res):
    """Recorded times of the phases where a gimballed engine burns: the dynamics rate's step,
    and the TVC loop the mode is in (``engine.dynamics.tvc.phase_tvc``)."""
    from engine.dynamics.tvc import phase_tvc
    from engine.vehicle.model import VehicleModel

    model = VehicleModel(res.scenario)
    loops = [i for i in range(len(res.scenario.mission.phases))
             if phase_tvc(model, model.phase(i)) is not None]
    return np.asarray(res.time_s)[np.isin(res.phase_index, loops)]


def coarse_bending_step(res) -> list[Finding]:
    """Warning (6-DoF): a bending mode whose RK4 damping at the dynamics rate exceeds
    ``STEP_SHARE`` of its structural damping (or that the step amplifies) where TVC flies;
    the mode's tables are read as the 6-DoF reads them (linear in time, held beyond the ends)."""
    scn = res.scenario
    if res.dof != 6 or not scn.gnc.sixdof.blocks.bending:
        return []
    times = _loop_times(res)
    if times.size == 0:
        return []
    rate = scn.gnc.sixdof.dynamics_rate_hz
    out = []
    for j, mode in enumerate(scn.vehicle.flexibility.bending):
        w = 2 * np.pi * np.interp(times, mode.time_s, mode.frequency_hz)
        zw = np.interp(times, mode.time_s, mode.damping) * w
        num = np.array([rk4_damping_rate(x, 1.0 / rate) if x / rate < THETA_STABLE else np.inf
                        for x in w])
        k = int(np.argmax(num / np.maximum(zw, 1e-12)))
        if num[k] <= STEP_SHARE * zw[k]:
            continue
        wh, f = w[k] / rate, w[k] / (2 * np.pi)
        what = (f"the RK4 step amplifies it (w h = {wh:.2f} > 2.83)" if not np.isfinite(num[k])
                else f"the RK4 step damps it at {num[k]:.3g} 1/s, {num[k] / zw[k]:.1f} times "
                     f"its structural {zw[k]:.3g} 1/s")
        need = "" if not np.isfinite(num[k]) or zw[k] <= 0 else (
            f"; gnc.sixdof.dynamics_rate_hz = {_multiple(scn, rate_for(w[k], zw[k] / w[k])):g}"
            f" Hz keeps it under {STEP_SHARE:.0%} of that")
        out.append(Finding(
            "warning", "bending_step_coarse",
            f"bending mode '{mode.name}' ({f:.3g} Hz at t = {times[k]:.1f} s): at {rate:g} Hz "
            f"dynamics {what}, so the 6-DoF under-reads its loop{need}", float(times[k]),
            f"vehicle.flexibility.bending[{j}].frequency_hz"))
    return out
