"""Steady (STEL) loads at the analysis times: N(x) from thrust, drag and axial inertia; V(x) and
M(x) from the aerodynamic normal load, the TVC trim force and the lateral and angular relief.

Rigid formulation, with the optional static aeroelastic correction through the first bending
mode (``loads.stel_aeroelastic``, ``aeroelastic``): an increment of the normal-load
distribution, ``Model.normal_cell_N``, before the lateral solve.

3-DoF assumption: the trajectory has no attitude dynamics and no TVC; the vehicle is taken as
trimmed (zero angular acceleration) by a side force at the gimbaled thrust points of the burning
elements, shared in proportion to their thrust (``loads.trim = 'tvc'``). A 6-DoF run can impose
its own side-force history instead (``tvc_force_N``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .aeroelastic import Correction, stel_correction
from .distribution import (
    MassDistribution,
    StationGrid,
    attached_mask,
    mass_distribution,
    normal_force_slope,
    stack_extent,
    station_grid,
)
from .flight import Flight
from .quasi_static import Axial, Lateral, axial_loads, lateral_loads


@dataclass(frozen=True)
class Model:
    """The discretized vehicle at the analysis times."""

    grid: StationGrid
    attached: np.ndarray  # [T, E]
    mass: MassDistribution
    shape: np.ndarray  # [T, n]: normal-force distribution, rows sum to 1 (or 0)
    cn_alpha_per_rad: np.ndarray  # [T]: total normal-force slope used for increments
    reference_area_m2: np.ndarray  # [T]
    normal_cell_N: np.ndarray  # [T, n]: steady aerodynamic normal load per cell
    gimbal_weights: np.ndarray  # [T, n + 1]
    gimbal_thrust_N: np.ndarray  # [T]: thrust of the gimbaled burning elements


def build_model(scn, flight: Flight) -> Model:
    loads = scn.loads
    grid = station_grid(loads)
    attached = attached_mask(scn, flight.phase_index)
    mass = mass_distribution(scn, grid, attached, flight.propellant_kg)
    cna = normal_force_slope(scn, grid, attached, flight.phase_index, flight.mach)
    total = cna.sum(axis=1)
    shape = np.divide(cna, total[:, None], out=np.zeros_like(cna), where=total[:, None] > 0)
    area, model_cna = _aero_model(scn, flight)
    weights, gimbal_thrust = _gimbal_weights(scn, grid, flight)
    if loads.aero.normalize == "trajectory":
        slope, force = model_cna, flight.normal_aero_N
    else:
        slope, force = total, flight.q_Pa * area * total * flight.alpha_rad
    return Model(grid=grid, attached=attached, mass=mass, shape=shape, cn_alpha_per_rad=slope,
                 reference_area_m2=area, normal_cell_N=shape * force[:, None],
                 gimbal_weights=weights, gimbal_thrust_N=gimbal_thrust)


def _aero_model(scn, flight: Flight) -> tuple[np.ndarray, np.ndarray]:
    """Reference area and total C_N_alpha (1/rad, times cn_scale) of the flown aerodynamic
    model at each time; zeros where none is flown. Tables: the slope of their first alpha
    interval."""
    v = scn.vehicle
    area, slope = np.zeros(flight.n), np.zeros(flight.n)
    for j, i in enumerate(flight.phase_index):
        name = v.configuration(scn.mission.phases[int(i)].configuration).aerodynamics
        if name is None:
            continue
        aero = v.aero(name)
        area[j] = aero.reference_area_m2
        m = float(flight.mach[j])
        if aero.slope is not None:
            slope[j] = np.interp(m, aero.slope.mach, aero.slope.cn_alpha_per_rad)
        else:
            t = aero.tables
            cn1 = np.interp(m, t.mach, [row[1] for row in t.cn])
            slope[j] = cn1 / np.radians(t.alpha_deg[1])
    return area, slope * v.cn_scale


def _gimbal_weights(scn, grid: StationGrid, flight: Flight) -> tuple[np.ndarray, np.ndarray]:
    """([T, n + 1] share of the side force at each gimbal node (by thrust), [T] the
    gimbaled thrust)."""
    loads = scn.loads
    index = {e.name: k for k, e in enumerate(scn.vehicle.elements)}
    w = np.zeros((flight.n, grid.x_m.size))
    for tp in loads.thrust_points:
        if tp.gimbaled:
            w[:, grid.node(tp.x_m)] += flight.element_thrust_N[:, index[tp.element]]
    total = w.sum(axis=1, keepdims=True)
    return np.divide(w, total, out=np.zeros_like(w), where=total > 0), total[:, 0]


def thrust_nodes(scn, grid: StationGrid, element_force_N: np.ndarray) -> np.ndarray:
    """[T, n + 1]: per-element axial forces (forward positive) at their thrust points."""
    index = {e.name: k for k, e in enumerate(scn.vehicle.elements)}
    out = np.zeros((element_force_N.shape[0], grid.x_m.size))
    for tp in scn.loads.thrust_points:
        out[:, grid.node(tp.x_m)] += element_force_N[:, index[tp.element]]
    return out


def drag_nodes(scn, grid: StationGrid, attached: np.ndarray, axial_aero_N: np.ndarray):
    """[T, n + 1]: the aerodynamic axial force (aft) at the drag stations, clipped to the stack."""
    front, aft = stack_extent(scn, attached)
    out = np.zeros((attached.shape[0], grid.x_m.size))
    rows = np.arange(attached.shape[0])
    for x, frac in zip(scn.loads.aero.drag_station_m, scn.loads.aero.drag_fraction, strict=True):
        xs = np.clip(x, front, aft)
        nodes = np.argmin(np.abs(grid.x_m[None, :] - xs[:, None]), axis=1)
        np.add.at(out, (rows, nodes), -frac * axial_aero_N)
    return out


@dataclass(frozen=True)
class Steady:
    axial: Axial
    lateral: Lateral
    aeroelastic: Correction | None = None  # with loads.stel_aeroelastic


def steady_loads(scn, model: Model, flight: Flight,
                 tvc_force_N: np.ndarray | None = None) -> Steady:
    """STEL loads at every analysis time."""
    axial_f = thrust_nodes(scn, model.grid, flight.element_thrust_N) + drag_nodes(
        scn, model.grid, model.attached, flight.axial_aero_N)
    axial = axial_loads(model.grid, model.mass, axial_f)
    zero_nodes = np.zeros((flight.n, model.grid.x_m.size))
    trimmed = scn.loads.trim == "tvc" or tvc_force_N is not None
    weights = model.gimbal_weights if trimmed else None
    cells, correction = model.normal_cell_N, None
    if scn.loads.stel_aeroelastic:
        correction = stel_correction(scn, model, flight, weights, tvc_force_N)
        cells = cells + correction.increment_cell_N
    lateral = lateral_loads(model.grid, model.mass, cells, zero_nodes, gimbal_weights=weights,
                            tvc_force_N=tvc_force_N)
    return Steady(axial=axial, lateral=lateral, aeroelastic=correction)


def unit_alpha_loads(model: Model, flight: Flight) -> Lateral:
    """Untrimmed loads of a 1 rad increment of angle of attack (q S C_N_alpha spread by the
    distribution): the rigid response to a sudden gust, before the TVC reacts."""
    force = flight.q_Pa * model.reference_area_m2 * model.cn_alpha_per_rad
    cells = model.shape * force[:, None]
    return lateral_loads(model.grid, model.mass, cells, np.zeros((flight.n, cells.shape[1] + 1)))
