"""The discrete PID autopilot and the reference attitude it tracks, as CasADi expressions.

Reference attitude R: its x axis is the commanded vehicle axis (the phase's open-loop attitude
law, or the closed-loop guidance direction when guidance is active); its y axis is the
horizontal of the launch frame to the right of the launch azimuth, made normal to x, so the
vehicle keeps its lift-off roll attitude and pitches in the trajectory plane.

Controller state z, per axis in the order pitch, yaw, roll:
    [ error integral (rad s) | rate-filter states | bending-filter states ]
(filters in transposed direct form II), then the previous commanded axis b_ref (3, I), from
which the reference rate is fed forward (rate error = reference rate - measured rate), then,
with a latency ``gnc.autopilot.delay_s`` = d Ts + eps (0 <= eps < Ts), the queue of the last
d + (1 if eps else 0) commands, newest first: the command computed from the measurements
sampled at t_k reaches the actuator at t_k + delay_s. The commands out are u[k - d], held
from t_k + eps; before that, in the period, the queue's oldest, u[k - d - 1], still acts (the
period's sub-steps split at eps, ``engine.simulation.sixdof.functions.substeps``). Only the
burning phases' periods delay (their period is the autopilot's); in a coast, at the coast
rate, the commands pass straight through and fill the queue.

Guidance and navigation vector g (updated by Python at the guidance rate):
    [ lambda_I (3) | lambda_dot_I (3, 1/s) | t_ref (s) | active (0/1)
    | nav attitude error dpsi_B (3, rad) | nav position error dr_I (3, m)
    | nav velocity error dv_I (3, m/s) ]
The steering direction is unit(lambda + lambda_dot (t - t_ref)) while active. The autopilot
senses the navigated attitude: phi_sensed = phi_true - dpsi_B.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from engine.dynamics.rotation import small_angle_error
from engine.spec import Scenario
from engine.spec.gnc import AxisGains, DiscreteFilter

AXES = (("pitch", 1), ("yaw", 2), ("roll", 0))  # autopilot axis -> body axis index
N_GUIDANCE = 17
NAV_ATTITUDE = slice(8, 11)
NAV_POSITION = slice(11, 14)
NAV_VELOCITY = slice(14, 17)


def _order(f: DiscreteFilter | None) -> int:
    return 0 if f is None else max(len(f.num), len(f.den)) - 1


@dataclass(frozen=True)
class ControllerLayout:
    orders: tuple[tuple[int, int], ...]  # (rate filter, bending filter) per axis
    whole: int = 0  #: whole periods of latency, d (module docstring)
    fraction: bool = False  #: whether the latency has a fraction of a period, eps > 0

    @staticmethod
    def of(scn: Scenario, whole: int = 0, fraction: bool = False) -> ControllerLayout:
        ap = scn.gnc.autopilot
        return ControllerLayout(tuple((_order(g.rate_filter), _order(g.bending_filter))
                                      for g in (ap.pitch, ap.yaw, ap.roll)), whole, fraction)

    @property
    def delay(self) -> int:
        """The queue's length in commands."""
        return self.whole + int(self.fraction)

    def axis(self, a: int) -> tuple[int, int, int]:
        """(start, rate-filter order, bending-filter order) of axis a's block."""
        start = sum(1 + r + b for r, b in self.orders[:a])
        return start, self.orders[a][0], self.orders[a][1]

    @property
    def _base(self) -> int:
        return sum(1 + r + b for r, b in self.orders) + 3

    @property
    def size(self) -> int:
        return self._base + 3 * self.delay

    @property
    def previous_axis(self) -> slice:
        return slice(self._base - 3, self._base)

    @property
    def queue(self) -> slice:
        """The queued commands, 3 per period, newest first."""
        return slice(self._base, self.size)

    @property
    def early(self) -> slice:
        """The queue's oldest command: the one acting before eps in a period."""
        return slice(self.size - 3, self.size)


def filter_step(f: DiscreteFilter | None, s, u):
    """One step of b(z)/a(z) on input u with states s: (y, s_next)."""
    if f is None:
        return u, s
    n = _order(f)
    a0 = f.den[0]
    b = [c / a0 for c in f.num] + [0.0] * (n + 1 - len(f.num))
    a = [c / a0 for c in f.den] + [0.0] * (n + 1 - len(f.den))
    y = b[0] * u + (s[0] if n else 0)
    nxt = [(s[k + 1] if k + 1 < n else 0) + b[k + 1] * u - a[k + 1] * y for k in range(n)]
    return y, ca.vertcat(*nxt) if nxt else s


def _gain(g: AxisGains, name: str, t, q):
    values = getattr(g, name)
    if values is None:
        return 0.0
    if g.schedule == "constant":
        return values[0]
    s = t if g.schedule == "time" else q
    xs = np.asarray(g.x, dtype=float)
    sc = ca.fmin(ca.fmax(s, xs[0]), xs[-1])
    return ca.interpolant(f"gain_{name}", "linear", [xs], np.asarray(values, float))(sc)


def reference_frame(b_ref, c_il, azimuth):
    """C_RI (rows: reference axes in I) from the commanded axis b_ref (I)."""
    right = c_il @ ca.vertcat(-ca.sin(azimuth), ca.cos(azimuth), 0)
    z = ca.cross(b_ref, right)
    z = z / ca.norm_2(z)
    y = ca.cross(z, b_ref)
    return ca.vertcat(b_ref.T, y.T, z.T)


def steering(g, t, b_law):
    """The commanded axis: the guidance direction when g is active, else the law's."""
    d = g[0:3] + g[3:6] * (t - g[6])
    d = d / ca.sqrt(ca.dot(d, d) + 1e-30)
    return ca.if_else(g[7] > 0.5, d, b_law)


def engagement_blend(b_start, b_guided, tau):
    """The commanded axis a fraction ``tau`` (0..1) through closed-loop guidance's engagement:
    unit((1 - s) b_start + s b_guided) with s = 3 tau^2 - 2 tau^3, which leaves the axis at
    engagement and meets the guidance direction at zero rate. The commanded axis stepping onto the first
    guidance direction (a 19 deg step on the small example) drove the TVC to its stop and the
    command to 32 deg; a ramp at a constant rate instead jolts the rate feed-forward at both
    of its ends."""
    s = tau * tau * (3.0 - 2.0 * tau)
    b = (1.0 - s) * b_start + s * b_guided
    return b / ca.sqrt(ca.dot(b, b) + 1e-30)


MAX_REFERENCE_RATE = 0.1  # rad/s: a jump of the reference (phase change) is not fed forward


def reference_rate(c_bi, b_prev, b_ref, dt):
    """Body-axis rate of the commanded axis over the last period (0 at the first call)."""
    w_I = ca.cross(b_prev, b_ref) / dt
    n = ca.norm_2(w_I)
    w_I = ca.if_else(n > MAX_REFERENCE_RATE, 0 * w_I, w_I)
    return c_bi @ w_I


def autopilot_step(scn: Scenario, lay: ControllerLayout, t, z, c_bi, c_ri, omega_meas,
                   slope_correction, q, b_ref, dt: float, delayed: bool = True):
    """(z_next, commands (pitch, yaw, roll), attitude error phi (body)) of one period dt; the
    commands those of ``lay.delay`` periods ago when ``delayed`` (module docstring)."""
    ap = scn.gnc.autopilot
    phi = small_angle_error(c_bi, c_ri) - slope_correction
    omega_ref = reference_rate(c_bi, z[lay.previous_axis], b_ref, dt)
    z_next, cmd = [], []
    for a, (name, axis) in enumerate(AXES):
        gains: AxisGains = getattr(ap, name)
        start, nr, nb = lay.axis(a)
        integ = z[start]
        rate, s_rate = filter_step(gains.rate_filter, z[start + 1:start + 1 + nr],
                                   omega_meas[axis] - omega_ref[axis])
        err = phi[axis]
        u = (_gain(gains, "kp", t, q) * err + _gain(gains, "ki", t, q) * integ
             - _gain(gains, "kd", t, q) * rate)
        out, s_bend = filter_step(gains.bending_filter, z[start + 1 + nr:start + 1 + nr + nb], u)
        z_next += [integ + err * dt, s_rate, s_bend]
        cmd.append(out)
    cmds = ca.vertcat(cmd[0], cmd[1], cmd[2])
    z_next.append(b_ref)
    if lay.delay:
        queue = z[lay.queue]
        if delayed:
            z_next.append(ca.vertcat(cmds, queue[:-3]))
            if lay.whole:
                cmds = queue[3 * lay.whole - 3:3 * lay.whole]
        else:
            z_next.append(ca.repmat(cmds, lay.delay, 1))
    return ca.vertcat(*[v for v in z_next if v.numel() > 0]), cmds, phi
