"""TVC: the second-order actuator, the gimbal forces and moments, and tail-wags-dog.

Deflections delta = (pitch, yaw, roll) are positive when they make a positive moment about the
body axis. The gimballed engines form sets (one per engine entry with a gimbal, or a solid
motor's nozzle): set k has n_k engines at hinge station x_k, with per-engine first moment S_k
and hinge inertia I_k, roll arm e_k, and delivers thrust T_k (its share of its element's
thrust; ungimballed thrust, e.g. of boosters without a gimbal, is not deflected). With
l_k = x_k - x_cg (> 0, hinge aft of the CG) and every set deflected by delta_p about -y, the
force of set k on the vehicle at its hinge is F_z,k = T_k sin(delta_p) + n_k S_k delta_p'' and
the pitch moment about the CG

    M_y = sum_k [ l_k F_z,k + n_k I_k delta_p'' + a n_k S_k sin(delta_p) ]

(so for one set delta -> M has zeros at w^2 = (T l + a S) / (S l + I)); the same in yaw with
F_y = -(T sin(delta_y) + S delta_y''). The last term is the engine's pseudo-gravity (reference
000 Table 1, tail-wags-dog; the a S_e delta term of the analytic model,
``engine.linearization.plane``): the axial acceleration a the vehicle imposes on an engine
whose CG sits S/m aft of its hinge, deflected by delta, is a force m a through a point offset
laterally by (S/m) delta, a moment a S delta in the sense of the thrust's. The roll channel is
the differential deflection delta_r of each engine tangentially at its own arm (reference
001 §4, product terms neglected): each engine of set k adds e_k (T_k/n_k delta_r + S_k
delta_r''), so M_x = sum_k e_k (T_k delta_r + n_k S_k delta_r''); for one pair (n = 2, T the
pair's thrust) this is 001's T delta_r e_gp + 2 S_e e_gp delta_r'', with zeros at
sqrt(T / (2 S_e)). Axial forces make no roll moment, so there is no pseudo-gravity in roll.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from engine.spec import Scenario
from engine.spec.gnc import Actuator
from engine.spec.sixdof import Gimbal
from engine.vehicle.model import PhaseStructure, VehicleModel


@dataclass(frozen=True)
class GimbalSet:
    """n engines of one gimbal entry: the share of element ``element``'s thrust they give."""

    gimbal: Gimbal
    count: int
    element: int
    share_num: float  #: the set's vacuum thrust (N) ...
    share_den: float  #: ... over its element's (N), kept apart: a folded ratio may need 17
    #: digits, which CasADi's C prints with 16 (the SIMD lanes must equal it bit for bit)

    @property
    def thrust_share(self) -> float:
        return self.share_num / self.share_den

    def thrust(self, element_thrust):
        """The set's delivered thrust from its element's."""
        if self.share_num == self.share_den:
            return element_thrust
        return element_thrust * self.share_num / self.share_den


@dataclass(frozen=True)
class PhaseTvc:
    """Gimbal data of the engines burning in a phase (none: no TVC authority).

    The scalar fields lump the sets for the linear model and the rates (thrust-weighted hinge
    and roll arm, summed first moments and inertias); ``sets`` keeps each set at its own
    stations for the 6-DoF loads.
    """

    hinge_m: float
    first_moment_kg_m: float
    inertia_kg_m2: float
    roll_arm_m: float
    n_engines: int
    max_deflection_rad: float
    nozzle_exit_m: float
    sets: tuple[GimbalSet, ...] = ()


def _gimbal_sets(model: VehicleModel, ph: PhaseStructure) -> list[GimbalSet]:
    out = []
    for k in ph.burning:
        el = model.elements[k]
        if el.solid_motor is not None and el.gimbal is not None:
            out.append(GimbalSet(el.gimbal, el.count, k, 1.0, 1.0))
        total = sum(e.thrust_vac_N * e.count for e in el.engines)
        for eng in el.engines:
            if eng.gimbal is not None:
                out.append(GimbalSet(eng.gimbal, eng.count * el.count, k,
                                     eng.thrust_vac_N * eng.count, total))
    return out


def phase_tvc(model: VehicleModel, ph: PhaseStructure) -> PhaseTvc | None:
    """The gimballed engines of a phase (see ``PhaseTvc``)."""
    sets = _gimbal_sets(model, ph)
    if not sets:
        return None
    w = [s.thrust_share * max(_nominal_thrust(model, s.element), 1e-9) for s in sets]
    wsum = sum(w)
    g0 = sets[0].gimbal
    exit_m = [s.gimbal.nozzle_exit_m if s.gimbal.nozzle_exit_m is not None else s.gimbal.hinge_m
              for s in sets]
    return PhaseTvc(
        hinge_m=sum(wi * s.gimbal.hinge_m for wi, s in zip(w, sets, strict=True)) / wsum,
        first_moment_kg_m=sum(s.gimbal.first_moment_kg_m * s.count for s in sets),
        inertia_kg_m2=sum(s.gimbal.inertia_kg_m2 * s.count for s in sets),
        roll_arm_m=sum(wi * s.gimbal.roll_arm_m for wi, s in zip(w, sets, strict=True)) / wsum,
        n_engines=sum(s.count for s in sets),
        max_deflection_rad=math.radians(g0.max_deflection_deg),
        nozzle_exit_m=sum(wi * e for wi, e in zip(w, exit_m, strict=True)) / wsum,
        sets=tuple(sets),
    )


def _nominal_thrust(model: VehicleModel, k: int) -> float:
    el = model.elements[k]
    if el.solid_motor is not None:
        return max(el.solid_motor.thrust_vac_N) * el.count
    return sum(e.thrust_vac_N * e.count for e in el.engines) * el.count


def saturate(v, limit: float):
    return ca.fmin(ca.fmax(v, -limit), limit)


def actuator_rates(act: Actuator, tvc: PhaseTvc | None, delta, delta_dot, command,
                   enabled: bool):
    """(delta', delta_dot') of the three channels; the effective deflection and its second
    derivative. With the block off the deflection follows the (limited) command at once.

    The actuator (``gnc.actuator`` of the scenario: a second-order servo of natural frequency
    wn and damping zeta, rate-limited, driving the gimbal to the command limited to the
    gimbal's ``max_deflection_deg``) moves against a hard stop: at the stop and pushing into
    it the deflection rate is zero. The effective deflection is the state limited to the
    stop, so an RK4 stage that probes past it never swings the engine further than the
    hardware can; ``stop_projection`` puts the state itself back on the stop after each step.
    """
    limit = tvc.max_deflection_rad if tvc is not None else 0.0
    cmd = saturate(command, limit)
    if not enabled:
        return ca.DM.zeros(3), ca.DM.zeros(3), cmd, ca.DM.zeros(3)
    wn, zeta = act.natural_frequency_rad_s, act.damping
    rate = math.radians(act.rate_limit_deg_s)
    acc = wn**2 * (cmd - delta) - 2 * zeta * wn * delta_dot
    pushing = ca.logic_and(ca.fabs(delta_dot) >= rate, delta_dot * acc > 0)
    acc = ca.if_else(pushing, 0, acc)
    at_stop = ca.logic_and(ca.fabs(delta) >= limit, delta * delta_dot > 0)
    side = ca.sign(delta)
    acc = ca.if_else(at_stop, side * ca.fmin(side * acc, -wn * ca.fabs(delta_dot)), acc)
    rate_eff = ca.if_else(at_stop, 0, saturate(delta_dot, rate))
    return rate_eff, acc, saturate(delta, limit), acc


def stop_projection(tvc: PhaseTvc | None, delta, delta_dot):
    """The actuator state after a step, put back on the hard stop: the deflection limited
    to the gimbal's ``max_deflection_deg``, and its rate zeroed where it pushes into the
    stop (an inelastic stop: the gimbal stops dead, it does not rebound). A fixed-step
    integrator crosses the stop by up to (rate limit) x (step) in the step that reaches it;
    without the projection the deflection ends that far past the stop (issue 18: 6.04 deg
    against 6 deg). Without TVC (None) the state is returned unchanged."""
    if tvc is None:
        return delta, delta_dot
    limit = tvc.max_deflection_rad
    pushing = ca.logic_and(ca.fabs(delta) >= limit, delta * delta_dot > 0)
    return saturate(delta, limit), ca.if_else(pushing, 0, delta_dot)


def gimbal_loads(tvc: PhaseTvc | None, thrust_by_element, x_cg, delta, delta_ddot, tilt,
                 twd: bool, axial_accel=0.0):
    """Force (body, beyond the thrust along x) and moment (body, about the CG) of the TVC.

    ``thrust_by_element``: delivered thrust of each element (N); ``axial_accel``: the sensed
    axial acceleration a of the pseudo-gravity term (module docstring). ``tilt`` = (pitch,
    yaw) section rotations of the bending modes at the hinge: the engine rotates with the
    structure, so the effective deflections are delta - tilt.
    """
    if tvc is None:
        return ca.DM.zeros(3), ca.DM.zeros(3)
    dp, dy = delta[0] - tilt[0], delta[1] - tilt[1]
    sp, sy, sr = ca.sin(dp), ca.sin(dy), ca.sin(delta[2])
    force, moment = ca.DM.zeros(3), ca.DM.zeros(3)
    for s in tvc.sets:
        g, n = s.gimbal, s.count
        thrust = s.thrust(thrust_by_element[s.element])
        se = n * g.first_moment_kg_m if twd else 0.0
        ie = n * g.inertia_kg_m2 if twd else 0.0
        fz = thrust * sp + se * delta_ddot[0]
        fy = -(thrust * sy + se * delta_ddot[1])
        fx = thrust * (ca.cos(dp) * ca.cos(dy) - 1)
        lever = g.hinge_m - x_cg
        m_roll = g.roll_arm_m * (thrust * sr + se * delta_ddot[2])
        force = force + ca.vertcat(fx, fy, fz)
        moment = moment + ca.vertcat(
            m_roll, lever * fz + ie * delta_ddot[0] + axial_accel * se * sp,
            -lever * fy + ie * delta_ddot[1] + axial_accel * se * sy)
    return force, moment


def tvc_from_scenario(scn: Scenario, model: VehicleModel, i: int) -> PhaseTvc | None:
    return phase_tvc(model, model.phase(i))
