"""Jacobian linearization of the nonlinear 6-DoF model, in the analytic model's coordinates.

At a point of interest (sample k of a ``Trajectory6``) CasADi differentiates the 6-DoF
right-hand side ``rhs_function(scn, model, i)`` (the function the simulator integrates):
``J_x = df/dx`` and ``J_u = df/du`` at the recorded state x_ref and the reference command.
A linear coordinate map then expresses them in the analytic model's states and inputs:

    xi = T dx,   dx = L xi   (T L = I),   A = T J_x L,   B = T J_u S_u  (+ wind columns)

with dx = x - x_ref the 6-DoF perturbation and the D frame frozen at the point: X_D, Y_D,
Z_D are the body axes of the reference vehicle (rows of C_BI(x_ref)), fixed in I.

- ``z = Z_D . (dr_I - sum_j m_j s_j / M)``, ``z_dot`` the same with dv_I (``y``, ``y_dot``
  with Y_D): the 6-DoF translational state is the composite CG, the analytic z the point of
  the rigid frame at the CG station (the slosh masses s_j move relative to it);
- ``theta = phi_y``, ``psi = phi_z`` with phi the small body rotation from the reference,
  ``C_BI = (I - [phi x]) C_BI,ref`` (linearized in the quaternion, whose norm drops out);
  ``theta_dot = d omega_y``, ``psi_dot = d omega_z``;
- actuator: ``delta_theta = -delta_pitch``, ``delta_psi = -delta_yaw`` (the analytic
  deflection makes a negative moment, the 6-DoF one a positive moment), and their rates;
- bending: ``eta_i = `` the 6-DoF modal coordinate of mode i (pitch: displacement along
  +z, slope about +y, as in the analytic pitch plane; yaw: along +y);
- slosh: ``slosh_j`` = lambda_z of tank j (pitch), lambda_y (yaw), and their rates;
- inputs: ``delta_theta(_cmd) = -u_pitch``, ``delta_psi(_cmd) = -u_yaw``. The 6-DoF has no
  wind input; the wind columns are the aerodynamic part of ``-df/dv_I`` along Z_D (Y_D),
  since the 6-DoF aerodynamics see v_I - wind (the kinematic row r' = v is left out). The
  analytic ``delta_ddot`` input (tail-wags-dog without actuator) has no 6-DoF counterpart:
  its column is 0.

Every other 6-DoF state (along-track position and velocity, v_ng, propellant, roll, the
surface filters, the other plane) is held at its reference value: the Jacobian model is the
restriction of the full Jacobian to the analytic coordinates. What the analytic model
neglects and the Jacobian keeps: the gravity gradient, Earth rotation in the air velocity,
the reference angle of attack and body rate, and the propellant and inertia variation over
the perturbation.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .linear_model import LinearModel
from .trajectory import Trajectory6, reference_command


@dataclass(frozen=True, eq=False)
class CoordinateMap:
    """xi = T dx, dx = L xi; u6 = S_u u_analytic (control columns); wind directions."""

    T: np.ndarray
    L: np.ndarray
    S_u: np.ndarray
    wind: dict[int, np.ndarray]  #: analytic input column -> direction in I of the wind


@functools.cache
def _quat_maps_function() -> ca.Function:
    """(q_ref) -> (T_q, L_q), built once per process (a pure function of q_ref)."""
    from engine.dynamics.rotation import dcm_from_quat, quat_mul

    q, q_ref = ca.SX.sym("q", 4), ca.SX.sym("q_ref", 4)
    m = dcm_from_quat(q) @ dcm_from_quat(q_ref).T
    asym = 0.5 * (m - m.T)
    phi = -ca.vertcat(asym[2, 1], asym[0, 2], asym[1, 0])
    t_q = ca.substitute(ca.jacobian(phi, q), q, q_ref)
    w = ca.SX.sym("w", 3)
    l_q = ca.jacobian(-0.5 * quat_mul(ca.vertcat(0, w), q_ref), w)
    return ca.Function("quat_maps", [q_ref], [t_q, l_q])


def _quat_maps(q_ref: np.ndarray, c_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T_q (3x4): dphi/dq, L_q (4x3): dq/dphi) at q_ref (C_BI,ref = ``c_ref``)."""
    t_q, l_q = _quat_maps_function()(q_ref)
    return np.array(t_q), np.array(l_q)


def coordinate_map(model: LinearModel, scn, x_ref: np.ndarray, slosh_masses: list[float],
                   mass: float, slosh_tanks: list[int] | None = None) -> CoordinateMap:
    """The map between the 6-DoF perturbation and the states/inputs of ``model``;
    ``slosh_tanks[j]``: the 6-DoF tank of the analytic ``slosh{j+1}`` (``SloshMass.tank_index``;
    default j, wrong once an emptied tank has dropped out of the point)."""
    from engine.dynamics.rotation import dcm_from_quat
    from engine.dynamics.sixdof import sixdof_layout

    lay = sixdof_layout(scn)
    n6, na = lay.size, len(model.states)
    c_ref = np.array(ca.DM(dcm_from_quat(ca.DM(x_ref[lay.q]))))
    t_q, l_q = _quat_maps(x_ref[lay.q], c_ref)
    qs, om, de, dd = lay.q.start, lay.omega.start, lay.delta.start, lay.delta_dot.start
    T, L = np.zeros((na, n6)), np.zeros((n6, na))
    for a, sig in enumerate(model.states):
        axis = 1 if sig.axis == "pitch" else 0  # body axis index offset helpers below
        e_lat = c_ref[2] if sig.axis == "pitch" else c_ref[1]
        rot = 1 if sig.axis == "pitch" else 2
        name = sig.name.replace("_yaw", "")
        rate = name.endswith("_dot")
        base = name.removesuffix("_dot")
        if sig.group == "rigid" and base in ("z", "y"):
            off = 3 if rate else 0
            T[a, off:off + 3], L[off:off + 3, a] = e_lat, e_lat
        elif sig.group == "rigid":
            if rate:
                T[a, om + rot], L[om + rot, a] = 1.0, 1.0
            else:
                T[a, qs:qs + 4], L[qs:qs + 4, a] = t_q[rot], l_q[:, rot]
        elif sig.group == "actuator":
            col = (dd if rate else de) + (0 if sig.axis == "pitch" else 1)
            T[a, col], L[col, a] = -1.0, -1.0
        elif sig.group == "bending":
            j = int(base.removeprefix("eta")) - 1
            col = lay.mode(j).start + (2 if rate else 0) + (0 if sig.axis == "pitch" else 1)
            T[a, col], L[col, a] = 1.0, 1.0
        elif sig.group == "slosh":
            j = int(base.removeprefix("slosh")) - 1
            tank = j if slosh_tanks is None else slosh_tanks[j]
            col = lay.slosh(tank).start + (2 if rate else 0) + axis
            T[a, col], L[col, a] = 1.0, 1.0
            off = 3 if rate else 0
            L[off:off + 3, a] = slosh_masses[j] / mass * e_lat
            rigid = model.index("state", ("z" if sig.axis == "pitch" else "y")
                                + ("_dot" if rate else ""))
            T[rigid, col] -= slosh_masses[j] / mass
        else:
            raise KeyError(f"state {sig.name!r}: no 6-DoF counterpart")
    err = np.abs(T @ L - np.eye(na)).max() if na else 0.0
    if err > 1e-9:
        raise ValueError(f"coordinate map: T L differs from I by {err:.3g}")
    S_u = np.zeros((3, len(model.inputs)))
    wind = {}
    for c, sig in enumerate(model.inputs):
        if sig.group == "control":
            S_u[0 if sig.axis == "pitch" else 1, c] = -1.0
        elif sig.group == "wind":
            wind[c] = c_ref[2] if sig.axis == "pitch" else c_ref[1]
    return CoordinateMap(T, L, S_u, wind)


def jacobian_function(scn, i: int) -> ca.Function:
    """(t, x, u, p) -> (f, df/dx, df/du) of phase i's 6-DoF right-hand side."""
    from engine.simulation.sixdof.functions import Sizes, rhs_function
    from engine.vehicle.model import VehicleModel

    model = VehicleModel(scn)
    sz = Sizes.of(scn, model)
    rhs = rhs_function(scn, model, i)
    t, x = ca.SX.sym("t"), ca.SX.sym("x", sz.lay.size)
    u, p = ca.SX.sym("u", 3), ca.SX.sym("p", sz.n_p)
    f = rhs(t, x, u, p)
    return ca.Function(f"jac6_{i}", [t, x, u, p], [f, ca.jacobian(f, x), ca.jacobian(f, u)])


class JacobianLinearizer:
    """Jacobians of a trajectory's 6-DoF model at its samples (one function per phase)."""

    def __init__(self, traj: Trajectory6):
        self.traj = traj
        self._f: dict[int, ca.Function] = {}

    def function(self, i: int) -> ca.Function:
        if i not in self._f:
            self._f[i] = jacobian_function(self.traj.scenario, i)
        return self._f[i]

    def jacobians(self, k: int, u: np.ndarray | None = None):
        """(f, J_x, J_u) at sample k with command u (default: the reference command)."""
        tr = self.traj
        u = reference_command(tr, k) if u is None else u
        f, jx, ju = self.function(int(tr.phase[k]))(tr.time_s[k], tr.x[k], u, tr.p_at(k))
        return np.array(f).ravel(), np.array(jx), np.array(ju)

    def model(self, k: int, analytic: LinearModel, slosh_masses: list[float],
              mass: float, cmap: CoordinateMap | None = None) -> LinearModel:
        """The Jacobian model at sample k in the coordinates (and outputs) of ``analytic``
        (``cmap``: its coordinate map, if already made)."""
        _, jx, ju = self.jacobians(k)
        if cmap is None:
            cmap = coordinate_map(analytic, self.traj.scenario, self.traj.x[k], slosh_masses,
                                  mass)
        return project(jx, ju, cmap, analytic)


def project(jx: np.ndarray, ju: np.ndarray, cmap: CoordinateMap,
            analytic: LinearModel) -> LinearModel:
    """A = T J_x L, B = T J_u S_u plus the wind columns; C, D those of ``analytic`` (the
    outputs are algebraic in the analytic states)."""
    A = cmap.T @ jx @ cmap.L
    B = cmap.T @ ju @ cmap.S_u
    if cmap.wind:
        aero = jx[:, 3:6].copy()
        aero[0:3] = 0.0  # r' = v is kinematics, not aerodynamics
        for c, e in cmap.wind.items():
            B[:, c] = -cmap.T @ aero @ e
    info = dict(analytic.info) | {"source": "jacobian"}
    return LinearModel(analytic.time_s, A, B, analytic.C.copy(), analytic.D.copy(),
                       analytic.states, analytic.inputs, analytic.outputs, analytic.effects,
                       info)


def finite_difference(f: ca.Function, t: float, x: np.ndarray, u: np.ndarray, p: np.ndarray,
                      h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Central differences (J_x, J_u) of f(t, x, u, p), step h scaled by max(1, |x_j|)."""
    def ev(xx, uu):
        return np.array(f(t, xx, uu, p)).ravel()

    def cols(v, which):
        out = []
        for j in range(v.size):
            step = h * max(1.0, abs(v[j]))
            vp, vm = v.copy(), v.copy()
            vp[j] += step
            vm[j] -= step
            fp = ev(vp, u) if which == "x" else ev(x, vp)
            fm = ev(vm, u) if which == "x" else ev(x, vm)
            out.append((fp - fm) / (2 * step))
        return np.array(out).T

    return cols(np.asarray(x, float), "x"), cols(np.asarray(u, float), "u")
