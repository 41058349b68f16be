"""Distributions along the stations: the grid, mass per cell and node, the normal-force slope.

Stations (see ``engine.spec.structure``): x from the nose, aft positive. The grid has nodes
``x[0..n]`` and cells between them. A distributed quantity is stored as its integral over each
cell (kg, or 1/rad for the normal-force slope), taken as uniform within the cell; a point
quantity sits at a node (every segment end, tank end and thrust point is a node).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.spec.structure import Loads


@dataclass(frozen=True)
class StationGrid:
    x_m: np.ndarray  # nodes, increasing

    @property
    def dx_m(self) -> np.ndarray:
        return np.diff(self.x_m)

    @property
    def centre_m(self) -> np.ndarray:
        return 0.5 * (self.x_m[1:] + self.x_m[:-1])

    def node(self, x: float) -> int:
        return int(np.argmin(np.abs(self.x_m - x)))


def station_grid(loads: Loads) -> StationGrid:
    """Even stations over the length, plus every boundary of the mass and force model."""
    pts = [np.linspace(0.0, loads.length_m, loads.n_stations)]
    for s in (*loads.structure, *loads.tanks, *loads.aero.components):
        pts.append(np.array([s.x_start_m, s.x_end_m]))
    pts.append(np.array([t.x_m for t in loads.thrust_points] + list(loads.aero.drag_station_m)))
    x = np.unique(np.concatenate(pts))
    keep = np.concatenate([[True], np.diff(x) > 1e-6 * loads.length_m])
    return StationGrid(x_m=x[keep])


def overlap(x: np.ndarray, a, b) -> np.ndarray:
    """Fraction of the interval [a, b] in each cell of nodes x (uniform density); a and b may
    be arrays (shape [T]), giving [T, n]. A zero-length interval gives zeros."""
    a = np.asarray(a, dtype=float)[..., None]
    b = np.asarray(b, dtype=float)[..., None]
    lo, hi = np.maximum(x[:-1], a), np.minimum(x[1:], b)
    length = b - a
    return np.divide(np.clip(hi - lo, 0.0, None), length, out=np.zeros(np.broadcast_shapes(
        lo.shape, length.shape)), where=length > 0)


@dataclass(frozen=True)
class MassDistribution:
    cell_kg: np.ndarray  # [T, n]
    node_kg: np.ndarray  # [T, n + 1]

    @property
    def total_kg(self) -> np.ndarray:
        return self.cell_kg.sum(axis=1) + self.node_kg.sum(axis=1)


def attached_mask(scenario, phase_index: np.ndarray) -> np.ndarray:
    """[T, E]: element k attached at each analysis time."""
    names = [e.name for e in scenario.vehicle.elements]
    v = scenario.vehicle
    rows = []
    for i in phase_index:
        cfg = v.configuration(scenario.mission.phases[int(i)].configuration)
        rows.append([n in cfg.elements for n in names])
    return np.array(rows, dtype=bool)


def mass_distribution(scenario, grid: StationGrid, attached: np.ndarray,
                      propellant_kg: np.ndarray) -> MassDistribution:
    """Structure of the attached elements plus the propellant left in each tank."""
    loads, x = scenario.loads, grid.x_m
    index = {e.name: k for k, e in enumerate(scenario.vehicle.elements)}
    T = attached.shape[0]
    cell, node = np.zeros((T, x.size - 1)), np.zeros((T, x.size))
    scale = _dry_scale(scenario)
    for s in loads.structure:
        on = attached[:, index[s.element]].astype(float)[:, None]
        mass = s.mass_kg * scale[s.element]
        if s.x_end_m > s.x_start_m:
            cell += on * mass * overlap(x, s.x_start_m, s.x_end_m)
        else:
            node[:, grid.node(s.x_start_m)] += on[:, 0] * mass
    for tank in loads.tanks:
        k = index[tank.element]
        el = scenario.vehicle.elements[k]
        mass = attached[:, k] * propellant_kg[:, k] * tank.share
        if tank.fill == "settled":
            fill = np.clip(propellant_kg[:, k] / (el.propellant_mass_kg * el.count), 0.0, 1.0)
            top = tank.x_end_m - fill * (tank.x_end_m - tank.x_start_m)
        else:
            top = np.full(T, tank.x_start_m)
        cell += mass[:, None] * overlap(x, top, np.full(T, tank.x_end_m))
    return MassDistribution(cell_kg=cell, node_kg=node)


def _dry_scale(scenario) -> dict[str, float]:
    """Factor from the segments' total to each element's dry mass (edited or dispersed)."""
    out = {}
    for el in scenario.vehicle.elements:
        given = sum(s.mass_kg for s in scenario.loads.structure if s.element == el.name)
        out[el.name] = el.dry_mass_kg * el.count / given if given > 0 else 1.0
    return out


def stack_extent(scenario, attached: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Forward and aft station of the attached stack at each time."""
    loads = scenario.loads
    index = {e.name: k for k, e in enumerate(scenario.vehicle.elements)}
    items = [(index[s.element], s.x_start_m, s.x_end_m) for s in (*loads.structure, *loads.tanks)]
    front = np.full(attached.shape[0], np.inf)
    aft = np.full(attached.shape[0], -np.inf)
    for k, a, b in items:
        front = np.where(attached[:, k], np.minimum(front, a), front)
        aft = np.where(attached[:, k], np.maximum(aft, b), aft)
    return front, aft


def normal_force_slope(scenario, grid: StationGrid, attached: np.ndarray,
                       phase_index: np.ndarray, mach: np.ndarray) -> np.ndarray:
    """[T, n]: C_N_alpha (1/rad, on the flown model's reference area) carried by each cell.
    A table of the flown aerodynamic model wins; otherwise the attached components add up.
    Zero where the configuration flies no aerodynamics."""
    loads, x = scenario.loads, grid.x_m
    v = scenario.vehicle
    index = {e.name: k for k, e in enumerate(v.elements)}
    tables = {t.aerodynamics: t for t in loads.aero.tables}
    models = [v.configuration(ph.configuration).aerodynamics for ph in scenario.mission.phases]
    out = np.zeros((phase_index.size, x.size - 1))
    for comp in loads.aero.components:
        cna = np.interp(mach, comp.mach, comp.cn_alpha_per_rad)
        on = attached[:, index[comp.element]]
        out += (on * cna)[:, None] * overlap(x, comp.x_start_m, comp.x_end_m)
    for j, i in enumerate(phase_index):
        model = models[int(i)]
        if model is None:
            out[j] = 0.0
        elif model in tables:
            out[j] = _table_slope(tables[model], grid, float(mach[j]))
    return out


def _table_slope(table, grid: StationGrid, mach: float) -> np.ndarray:
    """Cell integrals of dC_N/dx (linear in x between stations, zero outside) at one Mach."""
    m = np.asarray(table.mach)
    rows = np.asarray(table.dcn_dx_per_rad_m, dtype=float)
    if m.size == 1:
        dcn = rows[0]
    else:
        dcn = np.array([np.interp(mach, m, rows[:, s]) for s in range(rows.shape[1])])
    xs = np.asarray(table.station_m)
    fine = np.union1d(grid.x_m, xs)
    f = np.interp(fine, xs, dcn, left=0.0, right=0.0)
    seg = 0.5 * (f[1:] + f[:-1]) * np.diff(fine)  # exact for the piecewise-linear dC_N/dx
    cell = np.searchsorted(grid.x_m, 0.5 * (fine[1:] + fine[:-1])) - 1
    inside = (cell >= 0) & (cell < grid.x_m.size - 1)
    return np.bincount(cell[inside], weights=seg[inside], minlength=grid.x_m.size - 1)
