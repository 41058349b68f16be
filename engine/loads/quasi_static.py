"""Quasi-static station loads of a free-free vehicle: axial force N(x), shear V(x), moment M(x).

Conventions (stations x from the nose, aft positive; lateral direction along the aerodynamic
normal force, in the plane of the total angle of attack):

- V(x) is the resultant lateral force, applied plus d'Alembert inertia, on the part of the
  vehicle forward of x; M(x) is the moment about x of those forces (positive for a positive
  force ahead of x). So dV/dx = w and dM/dx = V, and a free-free vehicle in dynamic
  equilibrium has V = M = 0 at both ends.
- N(x) is the internal axial force, compression positive: the resultant of the axial forces
  (applied and inertial, forward positive) on the part ahead of x, with its sign changed.
- Gravity acts on every mass in proportion and so produces no internal load: the inertial
  loads use the sensed (non-gravitational) acceleration.

Loads come as cell integrals (uniform in a cell) and node point forces; V is then piecewise
linear between nodes and the trapezoidal integral of V is exact for M. Rigid-body relief:
a = F/m along the normal, and angular acceleration = M_cg/I_cg, with the lateral acceleration
at x equal to a + angular (x - x_cg). Each cell's inertia acts at its centre, consistently in
the rigid-body sums and in the beam integration, so the end residuals are round-off only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .distribution import MassDistribution, StationGrid


def resultants(x: np.ndarray, cell_f: np.ndarray, node_f: np.ndarray):
    """(V just forward of each node, V just aft of it, M at each node), each [T, n + 1]."""
    T = cell_f.shape[0]
    cum_cell = np.concatenate([np.zeros((T, 1)), np.cumsum(cell_f, axis=1)], axis=1)
    cum_node = np.cumsum(node_f, axis=1)
    v_aft = cum_cell + cum_node
    v_fwd = v_aft - node_f
    dm = 0.5 * (v_aft[:, :-1] + v_fwd[:, 1:]) * np.diff(x)
    m = np.concatenate([np.zeros((T, 1)), np.cumsum(dm, axis=1)], axis=1)
    return v_fwd, v_aft, m


def station_value(fwd: np.ndarray, aft: np.ndarray) -> np.ndarray:
    """One value per node where a point force makes a jump: the side of larger magnitude."""
    return np.where(np.abs(fwd) >= np.abs(aft), fwd, aft)


@dataclass(frozen=True)
class RigidBody:
    mass_kg: np.ndarray  # [T]
    x_cg_m: np.ndarray
    inertia_kg_m2: np.ndarray  # about the CG, lateral axis


def rigid_body(grid: StationGrid, mass: MassDistribution) -> RigidBody:
    """Mass, CG and lateral moment of inertia, with each cell's mass at its centre."""
    xc, xn = grid.centre_m, grid.x_m
    m = mass.total_kg
    safe = np.where(m > 0, m, 1.0)
    x_cg = (mass.cell_kg @ xc + mass.node_kg @ xn) / safe
    inertia = (mass.cell_kg * (xc - x_cg[:, None]) ** 2).sum(axis=1) + (
        mass.node_kg * (xn - x_cg[:, None]) ** 2).sum(axis=1)
    return RigidBody(mass_kg=m, x_cg_m=x_cg, inertia_kg_m2=inertia)


@dataclass(frozen=True)
class Lateral:
    shear_N: np.ndarray  # [T, n + 1], station values
    moment_Nm: np.ndarray
    tail_shear_N: np.ndarray  # [T]: V just aft of the last node (equilibrium residual)
    tail_moment_Nm: np.ndarray
    accel_m_s2: np.ndarray  # [T] lateral acceleration of the CG
    angular_accel_rad_s2: np.ndarray
    tvc_force_N: np.ndarray  # [T] total trim side force


def lateral_loads(grid: StationGrid, mass: MassDistribution, cell_f: np.ndarray,
                  node_f: np.ndarray, gimbal_weights: np.ndarray | None = None,
                  tvc_force_N: np.ndarray | None = None) -> Lateral:
    """Shear and moment from applied lateral loads balanced by the rigid-body inertia.

    ``gimbal_weights`` [T, n + 1] (rows summing to 1, or 0 where nothing steers) spread a trim
    side force over the gimbal nodes: the force that zeroes the moment about the CG (3-DoF
    flies trimmed). ``tvc_force_N`` [T] imposes the side force instead (a 6-DoF history); with
    neither, the loads are untrimmed and the moment drives an angular acceleration.
    """
    rb = rigid_body(grid, mass)
    xc, xn = grid.centre_m, grid.x_m
    arm_c, arm_n = xc - rb.x_cg_m[:, None], xn - rb.x_cg_m[:, None]
    moment_cg = (cell_f * arm_c).sum(axis=1) + (node_f * arm_n).sum(axis=1)
    tvc = np.zeros(cell_f.shape[0])
    if gimbal_weights is not None:
        lever = (gimbal_weights * arm_n).sum(axis=1)
        ok = np.abs(lever) > 1e-9
        tvc = np.where(ok, -moment_cg / np.where(ok, lever, 1.0), 0.0)
        if tvc_force_N is not None:
            tvc = np.asarray(tvc_force_N, dtype=float)
        node_f = node_f + gimbal_weights * tvc[:, None]
        moment_cg = moment_cg + tvc * lever
    force = cell_f.sum(axis=1) + node_f.sum(axis=1)
    safe_m = np.where(rb.mass_kg > 0, rb.mass_kg, 1.0)
    safe_i = np.where(rb.inertia_kg_m2 > 0, rb.inertia_kg_m2, 1.0)
    acc, ang = force / safe_m, moment_cg / safe_i
    cell_in = -mass.cell_kg * (acc[:, None] + ang[:, None] * arm_c)
    node_in = -mass.node_kg * (acc[:, None] + ang[:, None] * arm_n)
    v_fwd, v_aft, m = resultants(xn, cell_f + cell_in, node_f + node_in)
    return Lateral(shear_N=station_value(v_fwd, v_aft), moment_Nm=m, tail_shear_N=v_aft[:, -1],
                   tail_moment_Nm=m[:, -1], accel_m_s2=acc, angular_accel_rad_s2=ang,
                   tvc_force_N=tvc)


@dataclass(frozen=True)
class Axial:
    compression_N: np.ndarray  # [T, n + 1], station values
    tail_N: np.ndarray  # [T]: resultant aft of the last node (equilibrium residual)
    accel_m_s2: np.ndarray  # [T] sensed axial acceleration, forward positive


def axial_loads(grid: StationGrid, mass: MassDistribution, node_f: np.ndarray) -> Axial:
    """Axial force from applied node forces (thrust +, drag -; forward positive) balanced by
    the axial inertia of the distributed mass."""
    rb = rigid_body(grid, mass)
    acc = node_f.sum(axis=1) / np.where(rb.mass_kg > 0, rb.mass_kg, 1.0)
    cell_in = -mass.cell_kg * acc[:, None]
    node_in = -mass.node_kg * acc[:, None]
    v_fwd, v_aft, _ = resultants(grid.x_m, cell_in, node_f + node_in)
    return Axial(compression_N=-station_value(v_fwd, v_aft), tail_N=v_aft[:, -1],
                 accel_m_s2=acc)
