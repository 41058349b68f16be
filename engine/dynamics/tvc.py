"""TVC: the second-order actuator, the gimbal forces and moments, and tail-wags-dog.

Deflections delta = (pitch, yaw, roll) are positive when they make a positive moment about the
body axis. With l = x_hinge - x_cg (> 0, hinge aft of the CG) and the thrust T deflected by
delta_p about -y, the force on the vehicle at the hinge is F_z = T sin(delta_p) + S_e
delta_p'' and the pitch moment

    M_y = l F_z + I_e delta_p''    (so delta -> M has zeros at w^2 = T l / (S_e l + I_e))

and the same in yaw with F_y = -(T sin(delta_y) + S_e delta_y''). The roll channel is the
differential deflection of an engine pair at arm e_gp (reference 001 §4, product terms
neglected): M_x = T delta_r e_gp + n S_e e_gp delta_r'', whose zeros sit at sqrt(T/(n S_e)).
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
class PhaseTvc:
    """Gimbal data of the engines burning in a phase (none: no TVC authority)."""

    hinge_m: float
    first_moment_kg_m: float
    inertia_kg_m2: float
    roll_arm_m: float
    n_engines: int
    max_deflection_rad: float
    nozzle_exit_m: float


def _gimbals(model: VehicleModel, ph: PhaseStructure) -> list[tuple[Gimbal, int]]:
    out = []
    for k in ph.burning:
        el = model.elements[k]
        if el.solid_motor is not None and el.gimbal is not None:
            out.append((el.gimbal, el.count))
        for eng in el.engines:
            if eng.gimbal is not None:
                out.append((eng.gimbal, eng.count * el.count))
    return out


def phase_tvc(model: VehicleModel, ph: PhaseStructure) -> PhaseTvc | None:
    """The gimballed engines of a phase, lumped (the first gimbal gives the stations)."""
    gimbals = _gimbals(model, ph)
    if not gimbals:
        return None
    g0 = gimbals[0][0]
    n = sum(c for _, c in gimbals)
    return PhaseTvc(
        hinge_m=g0.hinge_m,
        first_moment_kg_m=sum(g.first_moment_kg_m * c for g, c in gimbals),
        inertia_kg_m2=sum(g.inertia_kg_m2 * c for g, c in gimbals),
        roll_arm_m=g0.roll_arm_m, n_engines=n,
        max_deflection_rad=math.radians(g0.max_deflection_deg),
        nozzle_exit_m=g0.nozzle_exit_m if g0.nozzle_exit_m is not None else g0.hinge_m,
    )


def saturate(v, limit: float):
    return ca.fmin(ca.fmax(v, -limit), limit)


def actuator_rates(act: Actuator, tvc: PhaseTvc | None, delta, delta_dot, command,
                   enabled: bool):
    """(delta', delta_dot') of the three channels; the effective deflection and its second
    derivative. With the block off the deflection follows the (limited) command at once."""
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
    return rate_eff, acc, delta, acc


def gimbal_loads(tvc: PhaseTvc | None, thrust, x_cg, delta, delta_ddot, tilt, twd: bool):
    """Force (body, beyond the thrust along x) and moment (body, about the CG) of the TVC.

    ``tilt`` = (pitch, yaw) section rotations of the bending modes at the hinge: the engine
    rotates with the structure, so the effective deflections are delta - tilt.
    """
    if tvc is None:
        return ca.DM.zeros(3), ca.DM.zeros(3)
    dp, dy = delta[0] - tilt[0], delta[1] - tilt[1]
    se = tvc.first_moment_kg_m if twd else 0.0
    ie = tvc.inertia_kg_m2 if twd else 0.0
    fz = thrust * ca.sin(dp) + se * delta_ddot[0]
    fy = -(thrust * ca.sin(dy) + se * delta_ddot[1])
    fx = thrust * (ca.cos(dp) * ca.cos(dy) - 1)
    lever = tvc.hinge_m - x_cg
    m_roll = tvc.roll_arm_m * (thrust * ca.sin(delta[2]) + se * delta_ddot[2])
    moment = ca.vertcat(m_roll, lever * fz + ie * delta_ddot[0], -lever * fy + ie * delta_ddot[1])
    return ca.vertcat(fx, fy, fz), moment


def tvc_from_scenario(scn: Scenario, model: VehicleModel, i: int) -> PhaseTvc | None:
    return phase_tvc(model, model.phase(i))
