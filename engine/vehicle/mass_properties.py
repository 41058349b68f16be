"""Mass, CG station and inertia of the attached elements vs propellant left, in CasADi.

Per element unit (reference 000 §3.3: the inertia evolves with the stage type):
- liquid tank: the propellant is a cylinder of the tank radius filling the tank from its aft
  end, so its CG moves aft as it drains;
- solid grain: a hollow cylinder whose bore grows as it burns (radial burn-back), its CG fixed;
- table: CG and inertia about its own CG vs the fraction left.
The vehicle's composite follows from the parallel-axis theorem about the composite CG. A booster
group of n units at radial offset d adds m d^2 to the roll inertia and m d^2 / 2 to pitch/yaw
(n >= 2 units spaced evenly). Inertias are principal: the vehicle is axisymmetric (Iyy = Izz).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from engine.spec.sixdof import LiquidTank, MassProperties, PropellantTable, SolidGrain
from engine.spec.vehicle import Element
from engine.tables import lookup
from engine.vehicle.model import N_KINEMATIC, PhaseStructure, VehicleModel


@dataclass
class MassState:
    mass: ca.SX
    x_cg: ca.SX
    ixx: ca.SX
    iyy: ca.SX


def _props(el: Element, where: str) -> MassProperties:
    if el.mass_properties is None:
        raise ValueError(f"{where}.mass_properties: required for a 6-DoF simulation")
    return el.mass_properties


def _propellant(mp: MassProperties, m, m_full: float):
    """(CG station, Ixx, Iyy about the propellant CG) of propellant mass m of one unit."""
    pr = mp.propellant
    f = ca.fmin(ca.fmax(m / max(m_full, 1e-9), 0), 1)
    if pr is None:
        return ca.SX(mp.dry_cg_m), ca.SX(0), ca.SX(0)
    if isinstance(pr, LiquidTank):
        h = f * (pr.bottom_m - pr.top_m)
        r2 = pr.radius_m**2
        return pr.bottom_m - h / 2, 0.5 * m * r2, m * (3 * r2 + h**2) / 12
    if isinstance(pr, SolidGrain):
        length = pr.bottom_m - pr.top_m
        ro2, ri02 = pr.outer_radius_m**2, pr.bore_radius_m**2
        ri2 = ro2 - f * (ro2 - ri02)
        return ((pr.top_m + pr.bottom_m) / 2, 0.5 * m * (ro2 + ri2),
                m * (3 * (ro2 + ri2) + length**2) / 12)
    return _table(pr, f)


def _table(pr: PropellantTable, f):
    """The tables vs fraction left (which runs from 0 to 1, so nothing is extrapolated)."""
    cg, ixx, iyy = lookup("mass_properties", pr.fraction,
                          [pr.cg_m, pr.ixx_kg_m2, pr.iyy_kg_m2], f, "ramps")
    return cg, ixx, iyy


def element_mass_state(el: Element, k: int, x, p, model: VehicleModel) -> MassState:
    """Mass properties of all units of element k (dry mass from p, so it can be dispersed)."""
    mp = _props(el, f"vehicle.elements[{k}]")
    n = el.count
    dry = p[model.layout.e(k, "dry_mass_kg")]
    dry_scale = dry / max(el.dry_mass_kg * n, 1e-9)
    prop = ca.fmax(x[N_KINEMATIC + k], 0)
    m_unit = prop / n
    cg_p, ixx_p, iyy_p = _propellant(mp, m_unit, el.propellant_mass_kg)
    mass = dry + prop
    x_cg = (dry * mp.dry_cg_m + prop * cg_p) / ca.fmax(mass, 1e-9)
    ixx_u = mp.dry_ixx_kg_m2 * dry_scale + ixx_p
    iyy_u = (mp.dry_iyy_kg_m2 * dry_scale + iyy_p + dry / n * (mp.dry_cg_m - x_cg) ** 2
             + m_unit * (cg_p - x_cg) ** 2)
    d2 = mp.radial_offset_m**2
    return MassState(mass, x_cg, n * ixx_u + mass * d2, n * iyy_u + mass * d2 / 2)


def vehicle_mass_state(model: VehicleModel, ph: PhaseStructure, x, p) -> MassState:
    """Composite of the attached elements about the composite CG."""
    parts = [element_mass_state(model.elements[k], k, x, p, model) for k in ph.attached]
    mass = sum(s.mass for s in parts)
    x_cg = sum(s.mass * s.x_cg for s in parts) / mass
    ixx = sum(s.ixx for s in parts)
    iyy = sum(s.iyy + s.mass * (s.x_cg - x_cg) ** 2 for s in parts)
    return MassState(mass, x_cg, ixx, iyy)
