"""Static aeroelastic (STEL) correction of the steady lateral loads through the first bending mode.

Conventions (those of ``quasi_static``: x from the nose, aft positive; lateral y along the
aerodynamic normal force). The mode shape phi(x) (``loads.bending.shape``, dimensionless) is the
lateral displacement per unit modal displacement eta (m), its slope sigma = dphi/dx (1/m).

Mode. The given shape is interpolated linearly to the station nodes and made free-free at each
time: its rigid-body part (translation and rotation about the CG, with respect to the loads mass
distribution) is removed, phi <- phi - a - b (x - x_cg), so the mode is mass-orthogonal to the
rigid-body motion and the rigid-body inertia relief does no modal work. The generalized mass is
M = sum m phi^2 (cells at their centres, point masses at their nodes) unless given.

Deflection. The vehicle flies toward -x; a section whose forward tangent (-1, -y') tilts toward
+y sees more angle of attack, so an elastic deflection y = phi eta changes the local angle of
attack by Delta alpha(x) = -sigma(x) eta (a rigid nose-toward-+y rotation theta, y = -theta
(x - x_cg), gives +theta). The normal load changes by Delta f = q S (dC_N/dx) Delta alpha =
eta g(x), g = -q S (dC_N/dx) sigma. With Q(f) = sum f phi the generalized force of an applied
lateral load (aero normal load plus the trim side force it calls for at the gimbals; the trim
is linear in the load), the static modal equation M w^2 eta = Q(f0 + eta g) gives

    eta = Q0 / (M w^2 - K_a),  K_a = Q(g)  (the aerodynamic stiffness of the mode),

Q0 the rigid generalized force; eta0 = Q0 / (M w^2) is the deflection without the aerodynamic
feedback and eta / eta0 = 1 / (1 - K_a / (M w^2)) = 1 / (1 - q / q_div), q_div the dynamic
pressure at which M w^2 = K_a (static divergence; Bisplinghoff, Ashley and Halfman,
Aeroelasticity, ch. 8). The divergence margin recorded is 1 - K_a / (M w^2) (= 1 - q / q_div);
M w^2 <= K_a raises ValueError. A 6-DoF side-force history (``tvc_force_N``) is held: the trim
then does not respond to Delta f. The loads are then solved with f0 + eta g.

Only the STEL case is corrected: the gust and buffet cases stay rigid. The mode shape is the
lift-off stack's, so the correction acts only at the times when the attached stack spans the
whole station axis, 0 to length_m; elsewhere (after staging or fairing jettison) the loads stay
rigid and eta, the amplification and the margin are NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .distribution import MassDistribution, StationGrid, stack_extent
from .quasi_static import lateral_loads, rigid_body


@dataclass(frozen=True)
class ModeShape:
    """The free-free mode on the station grid at each time."""

    node: np.ndarray  # [T, n + 1]: phi at the nodes
    cell: np.ndarray  # [T, n]: phi at the cell centres
    slope_per_m: np.ndarray  # [T, n]: dphi/dx in each cell
    generalized_mass_kg: np.ndarray  # [T]


@dataclass(frozen=True)
class Correction:
    """The static aeroelastic solution at each analysis time, [T] each."""

    eta_m: np.ndarray  # modal displacement with the aerodynamic feedback (NaN: not applied)
    eta_rigid_m: np.ndarray  # Q0 / (M w^2): without it
    amplification: np.ndarray  # eta / eta_rigid = 1 / (1 - K_a / (M w^2))
    divergence_margin: np.ndarray  # 1 - K_a / (M w^2) = 1 - q / q_div
    divergence_q_Pa: np.ndarray  # q M w^2 / K_a where K_a > 0, else inf
    modal_stiffness_N_m: np.ndarray  # M w^2
    aero_stiffness_N_m: np.ndarray  # K_a
    increment_cell_N: np.ndarray  # [T, n]: Delta f = eta g


def bending_frequency_hz(bending, time_s: np.ndarray) -> np.ndarray:
    """The first bending frequency [Hz] at the times [s]: the constant ``frequency_hz``, or
    the ``frequency_vs_time_hz`` table interpolated in time."""
    if bending.time_s is None:
        return np.full(time_s.shape, bending.frequency_hz)
    return np.interp(time_s, bending.time_s, bending.frequency_vs_time_hz)


def mode_shape(bending, grid: StationGrid, mass: MassDistribution) -> ModeShape:
    """The shape of ``bending`` on ``grid``, rigid-body part removed with respect to ``mass``."""
    T = mass.cell_kg.shape[0]
    raw = np.interp(grid.x_m, bending.shape_x_m, bending.shape)
    rb = rigid_body(grid, mass)
    xc, xn = grid.centre_m, grid.x_m
    arm_c, arm_n = xc - rb.x_cg_m[:, None], xn - rb.x_cg_m[:, None]
    phi_c = np.broadcast_to(0.5 * (raw[1:] + raw[:-1]), (T, xc.size))
    phi_n = np.broadcast_to(raw, (T, xn.size))
    m_safe = np.where(rb.mass_kg > 0, rb.mass_kg, 1.0)
    i_safe = np.where(rb.inertia_kg_m2 > 0, rb.inertia_kg_m2, 1.0)
    a = ((mass.cell_kg * phi_c).sum(axis=1) + (mass.node_kg * phi_n).sum(axis=1)) / m_safe
    b = ((mass.cell_kg * phi_c * arm_c).sum(axis=1)
         + (mass.node_kg * phi_n * arm_n).sum(axis=1)) / i_safe
    node = phi_n - a[:, None] - b[:, None] * arm_n
    cell = phi_c - a[:, None] - b[:, None] * arm_c
    slope = np.diff(node, axis=1) / grid.dx_m
    if bending.generalized_mass_kg is not None:
        gm = np.full(T, float(bending.generalized_mass_kg))
    else:
        gm = (mass.cell_kg * cell**2).sum(axis=1) + (mass.node_kg * node**2).sum(axis=1)
    return ModeShape(node=node, cell=cell, slope_per_m=slope, generalized_mass_kg=gm)


def generalized_force(mode: ModeShape, cell_f: np.ndarray, node_f: np.ndarray) -> np.ndarray:
    """[T]: Q = sum f phi of cell loads [T, n] and node forces [T, n + 1]."""
    return (cell_f * mode.cell).sum(axis=1) + (node_f * mode.node).sum(axis=1)


def _applied_Q(mode: ModeShape, grid, mass, cell_f, gimbal_weights, tvc_force_N) -> np.ndarray:
    """Q of the cell loads plus the trim force they call for (or the imposed one)."""
    zero = np.zeros((cell_f.shape[0], grid.x_m.size))
    lat = lateral_loads(grid, mass, cell_f, zero, gimbal_weights=gimbal_weights,
                        tvc_force_N=tvc_force_N)
    tvc_nodes = zero if gimbal_weights is None else gimbal_weights * lat.tvc_force_N[:, None]
    return generalized_force(mode, cell_f, tvc_nodes)


def stel_correction(scn, model, flight, gimbal_weights: np.ndarray | None,
                    tvc_force_N: np.ndarray | None) -> Correction:
    """The modal deflection under the steady loads of ``model`` (a ``stel.Model``) and the
    normal-load increment it makes; ``gimbal_weights`` and ``tvc_force_N`` as given to
    ``lateral_loads`` for the rigid solve. Raises ValueError at static divergence."""
    bending = scn.loads.bending
    grid, mass = model.grid, model.mass
    mode = mode_shape(bending, grid, mass)
    omega = 2.0 * np.pi * bending_frequency_hz(bending, flight.time_s)
    k_modal = mode.generalized_mass_kg * omega**2
    qs = flight.q_Pa * model.reference_area_m2 * model.cn_alpha_per_rad
    g = -(qs[:, None] * model.shape) * mode.slope_per_m  # Delta f per unit eta, [T, n]
    q0 = _applied_Q(mode, grid, mass, model.normal_cell_N, gimbal_weights, tvc_force_N)
    held = None if tvc_force_N is None else np.zeros(flight.n)
    k_aero = _applied_Q(mode, grid, mass, g, gimbal_weights, held)
    margin = 1.0 - k_aero / k_modal
    front, aft = stack_extent(scn, model.attached)
    tol = 1e-6 * scn.loads.length_m
    on = (front <= tol) & (aft >= scn.loads.length_m - tol)
    bad = np.flatnonzero(on & (margin <= 0.0))
    if bad.size:
        j = int(bad[0])
        raise ValueError(
            f"loads.stel_aeroelastic: static divergence at t = {flight.time_s[j]:.3f} s "
            f"(M w^2 = {k_modal[j]:.6g} N/m <= K_a = {k_aero[j]:.6g} N/m): the first bending "
            f"mode is too soft for the dynamic pressure {flight.q_Pa[j]:.6g} Pa")
    nan = np.where(on, 1.0, np.nan)
    eta = np.where(on, q0 / np.where(on, k_modal - k_aero, 1.0), 0.0)
    pos = on & (k_aero > 0)
    q_div = np.where(pos, flight.q_Pa * k_modal / np.where(pos, k_aero, 1.0), np.inf) * nan
    return Correction(eta_m=eta * nan, eta_rigid_m=q0 / k_modal * nan,
                      amplification=nan / np.where(on, margin, 1.0),
                      divergence_margin=margin * nan, divergence_q_Pa=q_div,
                      modal_stiffness_N_m=k_modal, aero_stiffness_N_m=k_aero,
                      increment_cell_N=eta[:, None] * g)
