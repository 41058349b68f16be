"""CasADi functions of one 6-DoF phase: controller, one control period, blocks of periods.

A *period* is one autopilot step followed by ``n_sub`` RK4 steps of the dynamics with the
commands held (zero-order hold; with a latency of a fraction of a period, the step across the
command's switch split there, ``substeps``). A *block* is ``K`` periods (one guidance period), built with
``mapaccum`` so that one call of generated C advances a trajectory by K periods; ``map`` over
the columns steps a batch of trajectories, each with its own p and guidance command.

Accumulated vector a = [t (1) | x (sixdof_layout) | z (ControllerLayout)].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.dynamics.pad import RELEASE_PENDING_S
from engine.dynamics.sixdof import sixdof_eval, sixdof_layout
from engine.dynamics.sixdof_layout import SixDofLayout
from engine.dynamics.translation import launch_frame
from engine.dynamics.tvc import PhaseTvc, phase_tvc, stop_projection
from engine.gnc.attitude_laws import attitude_law
from engine.gnc.autopilot import (
    N_GUIDANCE,
    NAV_ATTITUDE,
    ControllerLayout,
    autopilot_step,
    engagement_blend,
    reference_frame,
    steering,
)
from engine.gnc.peg_onboard import peg_phases
from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

N_PERIOD_OUT = 9  # commands, deflections, deflection rates


# open-loop phases: Python runs once per block, and a block runs on past its phase's end by
# up to its length (the periods after the end are dropped). Long blocks mean fewer passes
# through Python and the same trajectory to the bit, a block's periods being those of its
# phase (``benchmarks/simulate_6dof.py``)
BURN_BLOCK_S, COAST_BLOCK_S = 10.0, 60.0


@dataclass(frozen=True)
class Rates:
    """dt_ctrl: control period; n_sub: RK4 steps per period; per_guidance: periods per
    guidance period; burning: per phase, whether anything burns in it."""

    dt_ctrl: float
    n_sub: int
    per_guidance: int
    burning: tuple[bool, ...]

    @staticmethod
    def of(scn: Scenario) -> Rates:
        g = scn.gnc
        n_sub = round(g.sixdof.dynamics_rate_hz / g.autopilot.rate_hz)
        per = round(g.autopilot.rate_hz / g.guidance.rate_hz)
        return Rates(1.0 / g.autopilot.rate_hz, n_sub, per,
                     tuple(bool(ph.burning) for ph in scn.mission.phases))

    def phase_step(self, scn: Scenario, i: int) -> tuple[float, int]:
        """(control period, RK4 steps per period) of phase i. Where anything burns, the
        controller's rate and the dynamics rate, gimballed or not: the thrust and mass flow
        change fast there (a solid motor's table), and a coarse step across them integrates
        the wrong impulse. Where nothing burns, the coast rate (``coast_rate_hz``). A phase
        without a gimbal holds its actuator and bending states either way
        (``engine.dynamics.sixdof``)."""
        if self.burning[i]:
            return self.dt_ctrl, self.n_sub
        return 1.0 / scn.gnc.sixdof.coast_rate_hz, 1

    def per_block(self, scn: Scenario, i: int) -> int:
        """Periods per block of phase i: the guidance period in closed-loop phases and with
        navigation on, else ``BURN_BLOCK_S`` (burning) or ``COAST_BLOCK_S`` (coast), in whole
        guidance periods."""
        name = scn.mission.phases[i].name
        guided = any(pg.phase == name and pg.mode != "open_loop"
                     for pg in scn.gnc.guidance.phases)
        if guided or scn.gnc.sensors.navigation.mode != "ideal":
            dt = self.phase_step(scn, i)[0]
            return max(1, round(self.dt_ctrl * self.per_guidance / dt))
        if not self.burning[i]:
            return max(1, round(COAST_BLOCK_S * scn.gnc.sixdof.coast_rate_hz))
        return max(1, round(BURN_BLOCK_S / (self.dt_ctrl * self.per_guidance))) * self.per_guidance

    def record_stride(self, scn: Scenario, i: int) -> int:
        """Periods between recorded samples of phase i (the output steps)."""
        step = scn.gnc.sixdof.output_step_s
        if not scn.mission.phases[i].burning:
            step = max(step, scn.simulation.coast_output_step_s)
        return max(1, round(step / self.phase_step(scn, i)[0]))


@dataclass(frozen=True)
class Sizes:
    lay: SixDofLayout
    ctl: ControllerLayout
    n_p: int

    @staticmethod
    def of(scn: Scenario, model: VehicleModel) -> Sizes:
        d, eps = latency(scn)
        return Sizes(sixdof_layout(scn), ControllerLayout.of(scn, d, eps > 0.0),
                     model.layout.size)

    @property
    def n_acc(self) -> int:
        return 1 + self.lay.size + self.ctl.size


def latency(scn: Scenario) -> tuple[int, float]:
    """(d, eps): ``gnc.autopilot.delay_s`` in whole autopilot periods and the fraction of one
    left (s), as the linear loop splits it (``engine.linearization.autopilot.split_delay``)."""
    from engine.linearization.autopilot import split_delay

    ap = scn.gnc.autopilot
    return split_delay(ap.delay_s, 1.0 / ap.rate_hz)


def phase_fraction(scn: Scenario, i: int) -> float:
    """The latency's fraction of a period in phase i: eps in a burning phase, 0 in a coast
    (whose commands are not delayed, ``engine.gnc.autopilot``)."""
    return latency(scn)[1] if Rates.of(scn).burning[i] else 0.0


SPLIT_TOL = 1e-9  #: a switch this close (s) to a sub-step's end splits nothing (``KINK_TOL_S``)


def substeps(dt: float, n_sub: int, eps: float = 0.0) -> list[tuple[float, float, float, bool]]:
    """(start, length, end, early) from the period's start of its RK4 sub-steps: ``n_sub`` of
    dt / n_sub, the one across eps split there, so the command held changes on a step's end
    (a step across it would be first-order only). ``early``: before eps, where the previous
    command acts. Without a fraction the steps are k h and h exactly, as they always were."""
    h = dt / n_sub
    out = []
    for k in range(n_sub):
        a, b = k * h, (k + 1) * h
        if a + SPLIT_TOL < eps < b - SPLIT_TOL:
            out += [(a, eps - a, eps, True), (eps, b - eps, b, False)]
        else:
            out.append((a, h, b, b <= eps + SPLIT_TOL))
    return out


def steering_phase(scn: Scenario, i: int) -> int:
    """The phase whose attitude law the autopilot tracks in phase i: i itself, except in a coast
    that precedes a gravity-turn burn, which tracks that burn's law (the velocity direction) so
    the vehicle lights already oriented. Held inertially through a long coast, the axis had
    turned 39 deg from the velocity by the kick stage's ignition, and the reaction-controlled
    stage swung +-55 deg for 10 s of its burn."""
    phases = scn.mission.phases
    ph = phases[i]
    if ph.burning or ph.attitude.law != "coast" or i + 1 >= len(phases):
        return i
    nxt = phases[i + 1]
    return i + 1 if nxt.burning and nxt.attitude.law == "gravity_turn" else i


def engagement_blend_s(scn: Scenario, i: int) -> float | None:
    """``gnc.guidance.engagement_blend_s`` where phase i engages PEG after a phase PEG did not
    guide (PEG engages at the phase start), else None: a guided phase after a guided one
    continues the guidance command. The blend starts from the vehicle's axis at the phase
    start (the phase's hold axis, ``start.set_phase_params``), where the previous phase's
    command left it; the guided phase's own law is no start (an optimizer's table for it
    lay 30 deg off on the boosted example)."""
    blend = scn.gnc.guidance.engagement_blend_s
    guided = peg_phases(scn)
    if blend is None or i not in guided or (i - 1) in guided:
        return None
    return blend


def _controller(scn, model, sz: Sizes, i, t, x, z, g, p):
    """(z_next, commands, attitude error) from the state (ideal navigation)."""
    lay = sz.lay
    ev = sixdof_eval(scn, model, lay, i, t, x, ca.DM.zeros(3), p)
    x3 = x[0:lay.n3]
    c_il = launch_frame(scn, p, model)
    u_law = attitude_law(scn, model, steering_phase(scn, i), t, x3, p, c_il, ev.fr.v_air_I,
                         ev.fr.alt)
    b_ref = steering(g, t, u_law[0:3])
    blend = engagement_blend_s(scn, i)
    if blend is not None:
        L = model.layout
        tau = ca.fmin(ca.fmax((t - p[L.ph("t_start_s")]) / blend, 0.0), 1.0)
        axis0 = ca.vertcat(p[L.ph("hold_x")], p[L.ph("hold_y")], p[L.ph("hold_z")])
        b_ref = engagement_blend(axis0, b_ref, tau)
    c_ri = reference_frame(b_ref, c_il, p[model.layout.g("launch_azimuth_rad")])
    omega = x[lay.omega]
    slope = g[NAV_ATTITUDE]
    omega_meas = omega
    for j, sig in enumerate(ev.sensor_slope):
        st = x[lay.mode(j)]
        # the yaw-plane mode is the pitch-plane one turned +90 deg about x: its section rotation
        # about +z per unit displacement along +y is -sigma (``engine.dynamics.bending``)
        slope = slope + ca.vertcat(0, sig * st[0], -sig * st[1])
        omega_meas = omega_meas + ca.vertcat(0, sig * st[2], -sig * st[3])
    rates = Rates.of(scn)
    return autopilot_step(scn, sz.ctl, t, z, ev.c_bi, c_ri, omega_meas, slope, ev.fr.q, b_ref,
                          rates.phase_step(scn, i)[0], rates.burning[i])


def rhs_function(scn: Scenario, model: VehicleModel, i: int) -> ca.Function:
    sz = Sizes.of(scn, model)
    t, x = ca.SX.sym("t"), ca.SX.sym("x", sz.lay.size)
    u, p = ca.SX.sym("u", 3), ca.SX.sym("p", sz.n_p)
    ev = sixdof_eval(scn, model, sz.lay, i, t, x, u, p)
    return ca.Function(f"rhs6_{i}", [t, x, u, p], [ca.cse(ev.xdot)], ["t", "x", "u", "p"],
                       ["xdot"])


def controller_function(scn: Scenario, model: VehicleModel, i: int) -> ca.Function:
    sz = Sizes.of(scn, model)
    t, x, z = ca.SX.sym("t"), ca.SX.sym("x", sz.lay.size), ca.SX.sym("z", sz.ctl.size)
    g, p = ca.SX.sym("g", N_GUIDANCE), ca.SX.sym("p", sz.n_p)
    z_next, cmd, phi = _controller(scn, model, sz, i, t, x, z, g, p)
    return ca.Function(f"ctrl6_{i}", [t, x, z, g, p], [ca.cse(z_next), ca.cse(cmd), phi],
                       ["t", "x", "z", "g", "p"], ["z_next", "u", "phi"])


def release_index(scn: Scenario, model: VehicleModel) -> int | None:
    """p's release time with a hold-down (``engine.dynamics.pad``), else None."""
    if scn.mission.launch_site.hold_down is None:
        return None
    return model.layout.g("release_time_s")


def _rk4(rhs: ca.Function, lay: SixDofLayout, t, x, u, p, h, tvc: PhaseTvc | None = None,
         release: int | None = None):
    """One RK4 step; the quaternion renormalized and the TVC state put back on its hard stop
    (``engine.dynamics.tvc.stop_projection``).

    With a hold-down (p's ``release`` entry), the step is held throughout when it starts
    before the release: no step straddles it (it is a kink, ``kink_steps``), but the last
    stage of the step that ends on it is evaluated at the release itself, where the vehicle
    is already free; that stage then gave the step a sixth of the free acceleration, an
    error of h a / 6 in the speed (0.35 m/s at h = 0.01 s and 21 g)."""
    if release is not None:
        p = ca.vertcat(p[:release], ca.if_else(t < p[release], RELEASE_PENDING_S, p[release]),
                       p[release + 1:])
    k1 = rhs(t, x, u, p)
    k2 = rhs(t + h / 2, x + h / 2 * k1, u, p)
    k3 = rhs(t + h / 2, x + h / 2 * k2, u, p)
    k4 = rhs(t + h, x + h * k3, u, p)
    xn = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    q = xn[lay.q]
    xn = ca.vertcat(xn[0:lay.q.start], q / ca.norm_2(q), xn[lay.q.stop:])
    delta, delta_dot = stop_projection(tvc, xn[lay.delta], xn[lay.delta_dot])
    return ca.vertcat(xn[0:lay.delta.start], delta, delta_dot, xn[lay.delta_dot.stop:])


def step_function(rhs: ca.Function, lay: SixDofLayout, n_p: int, i: int,
                  tvc: PhaseTvc | None = None, release: int | None = None) -> ca.Function:
    """One RK4 step of size h with the commands held: (t, x, u, p, h) -> x_next."""
    t, h = ca.MX.sym("t"), ca.MX.sym("h")
    x, u, p = ca.MX.sym("x", lay.size), ca.MX.sym("u", 3), ca.MX.sym("p", n_p)
    return ca.Function(f"rk6_{i}", [t, x, u, p, h],
                       [_rk4(rhs, lay, t, x, u, p, h, tvc, release)],
                       ["t", "x", "u", "p", "h"], ["x_next"])


def period_function(scn: Scenario, model: VehicleModel, i: int, rhs: ca.Function,
                    ctrl: ca.Function) -> ca.Function:
    """(a, g, p) -> (a_next, [commands, deflections, rates]) over one control period."""
    sz, rates = Sizes.of(scn, model), Rates.of(scn)
    lay = sz.lay
    a, g, p = ca.MX.sym("a", sz.n_acc), ca.MX.sym("g", N_GUIDANCE), ca.MX.sym("p", sz.n_p)
    t, x, z = a[0], a[1:1 + lay.size], a[1 + lay.size:]
    z_next, u, _ = ctrl(t, x, z, g, p)
    dt, n_sub = rates.phase_step(scn, i)
    eps = phase_fraction(scn, i)
    u_early = z[sz.ctl.early] if eps else u  # the latency's previous command (autopilot)
    tvc = phase_tvc(model, model.phase(i))
    release = release_index(scn, model)
    for start, h, _, early in substeps(dt, n_sub, eps):
        x = _rk4(rhs, lay, t + start, x, u_early if early else u, p, h, tvc, release)
    rate = math.radians(scn.gnc.actuator.rate_limit_deg_s)
    out = ca.vertcat(u, x[lay.delta], ca.fmin(ca.fmax(x[lay.delta_dot], -rate), rate))
    return ca.Function(f"period6_{i}", [a, g, p], [ca.vertcat(t + dt, x, z_next), out],
                       ["a", "g", "p"], ["a_next", "y"])


def period_with_conditions(period: ca.Function, cond: ca.Function, n3: int) -> ca.Function:
    """The period function with the end-condition leaves at the period's end appended to y:
    (a, g, p) -> (a_next, [y; leaves]), the period of the blocks and of the lane blocks
    (``engine.simulation.lanes``): one call of a block then also says where its conditions
    fire, with no second call over its K states."""
    a, g, p = (ca.MX.sym(n, period.size_in(j)) for j, n in enumerate(("a", "g", "p")))
    a_next, y = period(a, g, p)
    leaves = cond(a_next[0], a_next[1:1 + n3], p)
    return ca.Function(f"{period.name()}_cond", [a, g, p], [a_next, ca.vertcat(y, leaves)],
                       ["a", "g", "p"], ["a_next", "y"])


def block_function(period: ca.Function, per_block: int, i: int) -> ca.Function:
    """K periods: (a, g, p) -> (a after each period (n_acc x K), period outputs (y x K))."""
    acc = period.mapaccum(per_block)
    a, g, p = (ca.MX.sym(n, period.size_in(j)) for j, n in enumerate(("a", "g", "p")))
    a_all, y = acc(a, g, p)
    return ca.Function(f"block6_{i}", [a, g, p], [a_all, y], ["a", "g", "p"], ["a_all", "y"])


def outputs_function(scn: Scenario, model: VehicleModel, i: int) -> ca.Function:
    """(t, x, z, g, p) -> every 3-DoF channel, then ``channels6.extra_channels``."""
    from engine.gnc.attitude_laws import angles_from_axis
    from engine.simulation.phase_functions import channels_function

    from .channels6 import extra_values

    sz = Sizes.of(scn, model)
    lay = sz.lay
    t, x, z = ca.SX.sym("t"), ca.SX.sym("x", lay.size), ca.SX.sym("z", sz.ctl.size)
    g, p = ca.SX.sym("g", N_GUIDANCE), ca.SX.sym("p", sz.n_p)
    _, u, phi = _controller(scn, model, sz, i, t, x, z, g, p)
    ev = sixdof_eval(scn, model, lay, i, t, x, u, p)
    c_il = launch_frame(scn, p, model)
    pitch, yaw = angles_from_axis(c_il, ev.c_bi[0, :].T)
    base = channels_function(scn, model, i, True)(t, x[0:lay.n3], ca.vertcat(pitch, yaw), p)
    c_ai = launch_attitude_frame(c_il, p[model.layout.g("launch_azimuth_rad")])
    values = ca.vertcat(base, *extra_values(ev, lay, x, u, phi, c_ai, g))
    return ca.Function(f"out6_{i}", [t, x, z, g, p], [ca.cse(values)],
                       ["t", "x", "z", "g", "p"], ["y"])


def launch_attitude_frame(c_il, azimuth):
    """C_AI of the lift-off reference attitude: x up, y right of the azimuth, z downrange."""
    up = -c_il[:, 2]
    return reference_frame(up, c_il, azimuth)


def period_summary_function(scn: Scenario, model: VehicleModel, i: int) -> ca.Function:
    """(t, x, p) -> [q (Pa), q alpha (Pa deg), axial load (g)] for the campaign scalars."""
    from engine.vehicle.propulsion import G0

    sz = Sizes.of(scn, model)
    lay = sz.lay
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", lay.size), ca.SX.sym("p", sz.n_p)
    ev = sixdof_eval(scn, model, lay, i, t, x, ca.DM.zeros(3), p)
    fr = ev.fr
    vals = ca.vertcat(fr.q, fr.q * fr.alpha * 180 / 3.141592653589793, ev.a_sensed_B[0] / G0)
    return ca.Function(f"psum6_{i}", [t, x, p], [ca.cse(vals)], ["t", "x", "p"], ["y"])
