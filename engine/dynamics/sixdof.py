"""6-DoF dynamics f(t, x, u, p) of one phase, composed of blocks (state: ``sixdof_layout``).

Input u = TVC commands (pitch, yaw, roll; rad). Blocks:
- translation: the 3-DoF block (``engine.dynamics.translation.forces``) with the body x axis as
  the vehicle axis, plus the TVC side force and the engine inertia reaction. Its state r_I,
  v_I is the CG of the whole vehicle, slosh masses included (internal slosh forces do not
  move it); the structure moves relative to it as the slosh masses swing;
- rotation: quaternion kinematics and Euler's equations with time-varying inertia and jet
  damping (``rotation``), moments about the vehicle's CG with the slosh masses at rest: from
  the TVC (``tvc``), the aerodynamic normal force at the centre of pressure (which sees the
  structure's velocity there, reference 000 eq. 3), aerodynamic damping; the slosh masses are
  separate bodies coupled to the rigid rest (``slosh_coupling``: the rigid inertia excludes
  them, their reaction to the tank's acceleration enters);
- TVC actuator (``tvc``), slosh (``slosh``), bending (``bending``).
Each optional block is switched by ``scenario.gnc.sixdof.blocks``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from engine.dynamics.bending import modal_accelerations, mode_data
from engine.dynamics.pad import constrained_acceleration, sensed_acceleration
from engine.dynamics.rotation import dcm_from_quat, quat_rate
from engine.dynamics.sixdof_layout import SixDofLayout
from engine.dynamics.slosh import TankState, tank_data, tank_state, window_rates
from engine.dynamics.slosh_coupling import coupled_rates
from engine.dynamics.translation import air_state, forces
from engine.dynamics.tvc import actuator_rates, gimbal_loads, phase_tvc
from engine.spec import Scenario
from engine.tables import lookup
from engine.vehicle.mass_properties import vehicle_mass_state
from engine.vehicle.model import N_KINEMATIC, VehicleModel


def sixdof_layout(scn: Scenario) -> SixDofLayout:
    b, flex = scn.gnc.sixdof.blocks, scn.vehicle.flexibility
    return SixDofLayout(len(scn.vehicle.elements), len(flex.slosh) if b.slosh else 0,
                        len(flex.bending) if b.bending else 0)


@dataclass
class SixDofEval:
    """One evaluation: the state derivative and what the outputs and the autopilot need."""

    xdot: ca.SX
    fr: object
    c_bi: ca.SX
    x_cg: ca.SX
    inertia: ca.SX
    v_air_B: ca.SX
    a_ng_B: ca.SX
    deflection: ca.SX
    deflection_rate: ca.SX
    sensor_slope: list = field(default_factory=list)
    slosh_hz: list = field(default_factory=list)
    a_sensed_B: ca.SX | None = None  #: specific force with the pad's reaction (``pad``)


def centre_of_pressure(scn: Scenario, aero, mach):
    """Centre-of-pressure station [m] of ``aero`` at ``mach`` (CasADi): the ``moments`` table,
    else the ``slope`` one; the 6-DoF model and its linearization read it alike."""
    if aero.moments is not None:
        grid, xcp = aero.moments.mach, aero.moments.x_cp_m
    elif aero.slope is not None and aero.slope.x_cp_m is not None:
        grid, xcp = aero.slope.mach, aero.slope.x_cp_m
        if not isinstance(xcp, list):  # a wind-axis slope's constant centre of pressure
            grid, xcp = [0.0], [float(xcp)]
    else:
        raise ValueError(f"vehicle.aerodynamics[{aero.name!r}].moments: the 6-DoF model needs "
                         "the centre of pressure (moments.x_cp_m or slope.x_cp_m)")
    return lookup("x_cp", grid, [xcp], mach, "ramps")[0]


def damping_moment(aero, mach, q, speed, omega, enabled: bool = True):
    """C_lp / C_mq damping moments (body); zero with the ``aero_damping`` block off."""
    mom = aero.moments
    if not enabled or mom is None or (mom.cmq_per_rad is None and mom.clp_per_rad is None):
        return ca.DM.zeros(3)
    names = ("cmq_per_rad", "clp_per_rad")
    look = dict(zip(names, lookup("aero_damping", mom.mach, [
        getattr(mom, n) or [0.0] * len(mom.mach) for n in names], mach, "ramps"), strict=True))
    ell = aero.reference_length_m
    k = q * aero.reference_area_m2 * ell * ell / (2 * ca.fmax(speed, 1.0))
    return k * ca.vertcat(look["clp_per_rad"] * omega[0], look["cmq_per_rad"] * omega[1],
                          look["cmq_per_rad"] * omega[2])


def _aero_velocity(scn, model, ph, air, x_cg, c_bi, omega, lam_rate_b):
    """Air velocity (I) the aerodynamic force sees: the structure's at the centre of pressure.

    The state's v_I is the CG of the whole vehicle, which moves with the slosh masses by
    c' = sum_j m_j lambda_j' / M; the structure moves at v_I - c' (rotation of c neglected,
    second order), and its point at the CP adds omega x r_CP with ``rate_alpha`` on, whose
    part normal to the flow is reference 000 eq. (3)'s -l_CP theta'/V.
    """
    v = air.v_air_I - c_bi.T @ lam_rate_b
    if ph.aero is None or not scn.gnc.sixdof.blocks.rate_alpha:
        return v
    mach = ca.norm_2(air.v_air_I) / air.sound_speed
    r_cp = ca.vertcat(x_cg - centre_of_pressure(scn, ph.aero, mach), 0, 0)
    return v + c_bi.T @ ca.cross(omega, r_cp)


def _aero_moment(scn, ph, fr, f_aero_B, x_cg, speed, omega):
    if ph.aero is None:
        return ca.DM.zeros(3)
    r_cp = ca.vertcat(x_cg - centre_of_pressure(scn, ph.aero, fr.mach), 0, 0)
    return ca.cross(r_cp, f_aero_B) + damping_moment(ph.aero, fr.mach, fr.q, speed, omega,
                                                     scn.gnc.sixdof.blocks.aero_damping)


def sixdof_eval(scn: Scenario, model: VehicleModel, lay: SixDofLayout, i: int, t, x, u,
                p) -> SixDofEval:
    """Evaluate the 6-DoF right-hand side of phase i."""
    blocks, ph = scn.gnc.sixdof.blocks, model.phase(i)
    tvc = phase_tvc(model, ph)
    x3, q, omega = x[0:lay.n3], x[lay.q], x[lay.omega]
    c_bi = dcm_from_quat(q)
    b_I = c_bi[0, :].T
    air = air_state(scn, model, t, x3, p, "ramps")
    ms = vehicle_mass_state(model, ph, x3, p)
    # the slosh masses' momentum (their spring forces need fr, their masses and rates do not)
    pre = _tanks(scn, model, lay, ph, x, x3, ms, 0.0, omega)
    lam_rate = sum((tk.mass * tk.lam_dot_b for tk in pre), ca.DM.zeros(3)) / ms.mass
    v_aero = _aero_velocity(scn, model, ph, air, ms.x_cg, c_bi, omega, lam_rate)
    fr = forces(scn, model, ph, t, x3, ca.vertcat(b_I, p[model.layout.ph("throttle")]), p, air,
                tables="ramps", v_aero_I=v_aero)
    tanks = _tanks(scn, model, lay, ph, x, x3, ms, ca.dot(b_I, fr.a_ng_I), omega)
    d_dot, d_dd, deflection, d_acc = actuator_rates(
        scn.gnc.actuator, tvc, x[lay.delta], x[lay.delta_dot], u, blocks.actuator)
    if tvc is None:  # nothing gimbals: the actuator states are held
        d_dot, d_dd, d_acc = ca.DM.zeros(3), ca.DM.zeros(3), ca.DM.zeros(3)
    modes = [mode_data(m, t) for m in scn.vehicle.flexibility.bending[:lay.n_modes]]
    tilt = ca.vertcat(sum((md.slope_engine * x[lay.mode(j)][0] for j, md in enumerate(modes)),
                          ca.SX(0)),
                      sum((-md.slope_engine * x[lay.mode(j)][1] for j, md in enumerate(modes)),
                          ca.SX(0)))
    f_tvc_B, m_tvc = gimbal_loads(tvc, fr.thrust_by_element, ms.x_cg, deflection, d_acc, tilt,
                                  blocks.tail_wags_dog, ca.dot(b_I, fr.a_ng_I))
    f_aero_I = fr.a_ng_I * fr.mass - fr.thrust * b_I
    f_aero_B = c_bi @ f_aero_I
    speed = ca.norm_2(air.v_air_I)
    moment = (m_tvc + _aero_moment(scn, ph, fr, f_aero_B, ms.x_cg, speed, omega)
              + _rcs(scn, tvc, u))
    a_ng_I = fr.a_ng_I + c_bi.T @ f_tvc_B / fr.mass
    a_ng_B = c_bi @ a_ng_I
    inertia = ca.vertcat(ms.ixx, ms.iyy, ms.iyy)
    mdot = -fr.xdot[N_KINEMATIC:]
    if blocks.inertia_rate:
        moment = moment - _inertia_rate(ms, x3, mdot) * omega
    if blocks.jet_damping and tvc is not None:
        jet = ca.sum1(mdot) * (tvc.nozzle_exit_m - ms.x_cg) ** 2
        moment = moment - jet * ca.vertcat(0, omega[1], omega[2])
    co = coupled_rates(inertia, omega, moment, a_ng_B, ms.mass, tanks)
    g_I = fr.gravity_I
    eps = 1e-6
    accel, omega_dot = a_ng_I + g_I, co.omega_dot
    a_sensed_B = a_ng_B
    if fr.pad is not None:  # held or on the rail: along it only, no rotation (``pad``)
        accel = constrained_acceleration(fr.pad, x3, accel)
        omega_dot = ca.if_else(fr.pad.on, ca.DM.zeros(3), omega_dot)
        a_sensed_B = c_bi @ sensed_acceleration(a_ng_I, accel, a_ng_I + g_I)
    xdot = [x3[3:6], accel, ca.sqrt(ca.dot(a_ng_I, a_ng_I) + eps**2) - eps,
            fr.xdot[N_KINEMATIC:], quat_rate(q, omega), omega_dot, d_dot, d_dd]
    xdot += [ca.vertcat(x[lay.slosh(s)][2:4], co.lambda_dd[s]) for s in range(len(tanks))]
    for s, tank in enumerate(scn.vehicle.flexibility.slosh[:lay.n_slosh]):
        d_k = tanks[s].d_k
        a_k = (co.a0_sensed + ca.cross(co.omega_dot, d_k)
               + ca.cross(omega, ca.cross(omega, d_k)))
        xdot += list(window_rates(tank, x[lay.surface(s)], x[lay.surface_rate(s)], a_k))
    for j, md in enumerate(modes):
        st = x[lay.mode(j)]
        if tvc is None:  # no gimballed thrust: the modes are held (see coast_rate_hz)
            xdot.append(ca.DM.zeros(4))
            continue
        xdot.append(ca.vertcat(st[2:4], modal_accelerations(md, st, f_tvc_B, f_aero_B)))
    return SixDofEval(
        xdot=ca.vertcat(*xdot), fr=fr, c_bi=c_bi, x_cg=ms.x_cg, inertia=inertia,
        v_air_B=c_bi @ air.v_air_I, a_ng_B=a_ng_B, deflection=deflection,
        deflection_rate=d_dot,
        sensor_slope=[md.slope_sensor for md in modes],
        slosh_hz=[tk.frequency_hz for tk in tanks], a_sensed_B=a_sensed_B)


def _rcs(scn: Scenario, tvc, u):
    """Reaction-control torque (body) on the axes without TVC authority; u = (pitch, yaw, roll)
    autopilot commands."""
    rcs = scn.gnc.rcs
    if rcs.torque_max_Nm <= 0:
        return ca.DM.zeros(3)
    axes = (1.0, 1.0, 1.0) if tvc is None else (0.0, 0.0, 1.0 if tvc.roll_arm_m <= 0 else 0.0)
    k = rcs.torque_max_Nm / rcs.full_command_rad
    tau = [axes[a] * ca.fmin(ca.fmax(k * u[a], -rcs.torque_max_Nm), rcs.torque_max_Nm)
           for a in range(3)]
    return ca.vertcat(tau[2], tau[0], tau[1])


def _inertia_rate(ms, x3, mdot):
    """I' = sum_k dI/dm_k m_k' (the propellant of each element burning)."""
    props = x3[N_KINEMATIC:]
    jac = ca.jacobian(ca.vertcat(ms.ixx, ms.iyy), props)
    rate = jac @ (-mdot)
    return ca.vertcat(rate[0], rate[1], rate[1])


def _tanks(scn, model, lay, ph, x, x3, ms, axial, omega) -> list[TankState]:
    """The slosh tanks (``engine.dynamics.slosh``); the vertical model's frequency from the
    sensed axial acceleration at the tank: ``axial`` (that of the CG from thrust and axial
    force) plus the centripetal part."""
    out = []
    for s, tank in enumerate(scn.vehicle.flexibility.slosh[:lay.n_slosh]):
        k = model.index(tank.element)
        prop = ca.fmax(x3[N_KINEMATIC + k], 0) if k in ph.attached else ca.SX(0)
        full = max(model.elements[k].propellant_mass_kg * model.elements[k].count, 1e-9)
        fill = prop / full
        d_k = ca.vertcat(ms.x_cg - tank_data(tank, fill)["station_m"], 0, 0)
        a_k = axial + ca.cross(omega, ca.cross(omega, d_k))[0]
        out.append(tank_state(tank, fill, prop, ms.x_cg, x[lay.slosh(s)], x[lay.surface(s)],
                              a_k))
    return out
