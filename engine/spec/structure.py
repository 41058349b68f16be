"""Loads section of a scenario: vehicle stations, distributed mass, aerodynamic normal-force
distribution, allowables and the load cases (``engine.spec.loadcases``).

Station axis, stated once for the whole loads model: **x is the distance from the nose of the
lift-off vehicle (tip of the fairing), aft positive, in metres**. Every configuration uses this
same axis; after a separation the remaining stack simply spans fewer stations. Lateral loads are
given in the plane of the total angle of attack (the vehicle is treated as axisymmetric).

Masses are tied to the elements of ``vehicle.elements`` so that what is attached follows the
flown configuration and the propellant left in each tank follows the trajectory.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import SpecModel, quantity, require_increasing, require_length, text
from .loadcases import (
    AnalysisTimes,
    Bending,
    Buffet,
    Combination,
    GustCase,
    NasaDiscreteGust,
    ThrustOscillation,
    TunedCosineGust,
    UncertaintyFactors,
    VonKarmanTurbulence,
)


class MassSegment(SpecModel):
    """Structural (inert) mass of an element spread uniformly over [x_start_m, x_end_m]; a
    point mass when both are equal."""

    element: str = text(description="Element of vehicle.elements this mass belongs to")
    name: str = text("", description="Label, such as 'interstage' or 'engine section'")
    x_start_m: float = quantity(unit="m", description="Forward end of the segment (station)", ge=0)
    x_end_m: float = quantity(unit="m", description="Aft end of the segment (station)", ge=0)
    mass_kg: float = quantity(
        unit="kg", description="Mass of the segment, for all units of a booster group", ge=0)

    @model_validator(mode="after")
    def _check(self) -> MassSegment:
        if self.x_end_m < self.x_start_m:
            raise ValueError("x_end_m: must be >= x_start_m")
        return self


class Tank(SpecModel):
    """A propellant tank (or a solid grain) of an element; its mass follows the trajectory."""

    element: str = text(description="Element of vehicle.elements whose propellant this holds")
    name: str = text("", description="Label, such as 'LOX' or 'RP-1'")
    x_start_m: float = quantity(unit="m", description="Forward end of the tank (station)", ge=0)
    x_end_m: float = quantity(unit="m", description="Aft end of the tank (station)", ge=0)
    share: float = quantity(
        1.0, unit="1", description="Fraction of the element's propellant held in this tank; the "
        "shares of an element sum to 1", gt=0, le=1)
    fill: Literal["settled", "uniform"] = text(
        "settled", description="settled: the liquid lies in the aft part of the tank, its "
        "length in proportion to the fill (constant cross-section, accelerating forward); "
        "uniform: the mass stays spread over the whole tank (a solid grain)")

    @model_validator(mode="after")
    def _check(self) -> Tank:
        if self.x_end_m <= self.x_start_m:
            raise ValueError("x_end_m: must be > x_start_m")
        return self


class ThrustPoint(SpecModel):
    """Where the thrust of an element enters the structure, and whether it is steered."""

    element: str = text(description="Element with propulsion")
    x_m: float = quantity(unit="m", description="Station of the thrust take-out (gimbal)", ge=0)
    gimbaled: bool = text(
        True, description="The nozzle is steered (TVC): it carries the trim side force")


class NormalForceTable(SpecModel):
    """Sectional normal-force slope dC_N/dx per station vs Mach for one aerodynamic model."""

    aerodynamics: str = text(description="Name of the vehicle aerodynamic model it refines")
    mach: list[float] = quantity(unit="1", description="Mach breakpoints, increasing", min_length=1)
    station_m: list[float] = quantity(
        unit="m", description="Stations, increasing", min_length=2)
    dcn_dx_per_rad_m: list[list[float]] = quantity(
        unit="1/(rad*m)", description="dC_N_alpha/dx[mach][station], on the model's reference "
        "area; linear between stations, zero outside")

    @model_validator(mode="after")
    def _check(self) -> NormalForceTable:
        require_increasing(self.mach, "mach")
        require_increasing(self.station_m, "station_m")
        if len(self.dcn_dx_per_rad_m) != len(self.mach) or any(
                len(r) != len(self.station_m) for r in self.dcn_dx_per_rad_m):
            raise ValueError(f"dcn_dx_per_rad_m: must be {len(self.mach)} rows (mach) of "
                             f"{len(self.station_m)} (station)")
        return self


class NormalForceComponent(SpecModel):
    """Component build-up: a part's C_N_alpha spread uniformly over its stations, counted while
    its element is attached (nose, cylinder, flare, boattail, fins)."""

    name: str = text(description="Component name, such as 'nose cone' or 'interstage flare'")
    element: str = text(description="Element carrying the component")
    x_start_m: float = quantity(unit="m", description="Forward end (station)", ge=0)
    x_end_m: float = quantity(unit="m", description="Aft end (station)", ge=0)
    mach: list[float] = quantity(
        [0.0], unit="1", description="Mach breakpoints of cn_alpha_per_rad, increasing",
        min_length=1)
    cn_alpha_per_rad: list[float] = quantity(
        unit="1/rad", description="Normal-force slope of the component at each Mach, on the "
        "reference area of the aerodynamic model flown")

    @model_validator(mode="after")
    def _check(self) -> NormalForceComponent:
        if self.x_end_m <= self.x_start_m:
            raise ValueError("x_end_m: must be > x_start_m")
        require_increasing(self.mach, "mach")
        require_length(self.cn_alpha_per_rad, len(self.mach), "cn_alpha_per_rad", "mach")
        return self


class AeroDistribution(SpecModel):
    """How the normal and axial aerodynamic forces spread along the stations."""

    tables: list[NormalForceTable] = Field(
        default_factory=list, description="dC_N/dx tables; a table applies to the "
        "configurations that fly its aerodynamic model and wins over the components")
    components: list[NormalForceComponent] = Field(
        default_factory=list, description="Component build-up of the normal-force slope")
    normalize: Literal["trajectory", "none"] = text(
        "trajectory", description="trajectory: the distribution gives the shape and the "
        "trajectory's normal force (and the aerodynamic model's C_N_alpha for gusts) its "
        "size; none: q S alpha dC_N/dx as given")
    drag_station_m: list[float] = quantity(
        [0.0], unit="m", description="Stations where the aerodynamic axial force enters "
        "(clipped to the stack flown)", min_length=1)
    drag_fraction: list[float] = quantity(
        [1.0], unit="1", description="Fraction of the axial force at each drag station (sum 1)")

    @model_validator(mode="after")
    def _check(self) -> AeroDistribution:
        require_length(self.drag_fraction, len(self.drag_station_m), "drag_fraction",
                       "drag_station_m")
        if abs(sum(self.drag_fraction) - 1.0) > 1e-6 or min(self.drag_fraction) < 0:
            raise ValueError("drag_fraction: entries must be >= 0 and sum to 1")
        return self


class Allowables(SpecModel):
    """Limit-load capability per station, linear between stations, unchecked outside them.
    Give any of the kinds; the load indicator takes the largest ratio."""

    station_m: list[float] = quantity(unit="m", description="Stations, increasing", min_length=2)
    axial_compression_N: list[float] | None = quantity(
        None, unit="N", description="Allowable axial compression")
    bending_moment_Nm: list[float] | None = quantity(
        None, unit="N*m", description="Allowable bending moment")
    shear_N: list[float] | None = quantity(None, unit="N", description="Allowable shear force")
    equivalent_axial_N: list[float] | None = quantity(
        None, unit="N", description="Allowable equivalent axial load P + 2M/R (compression)")
    radius_m: list[float] | None = quantity(
        None, unit="m", description="Shell radius R at each station (for P + 2M/R)")

    @model_validator(mode="after")
    def _check(self) -> Allowables:
        require_increasing(self.station_m, "station_m")
        n = len(self.station_m)
        kinds = ("axial_compression_N", "bending_moment_Nm", "shear_N", "equivalent_axial_N")
        for name in (*kinds, "radius_m"):
            values = getattr(self, name)
            require_length(values, n, name, "station_m")
            if values is not None and any(v <= 0 for v in values):
                raise ValueError(f"{name}: every entry must be > 0")
        if all(getattr(self, k) is None for k in kinds):
            raise ValueError("axial_compression_N: give at least one kind of allowable")
        if self.equivalent_axial_N is not None and self.radius_m is None:
            raise ValueError("radius_m: required with equivalent_axial_N")
        return self


def default_gusts() -> list[GustCase]:
    """The gust cases of a loads section that names none: one of each kind, at its defaults."""
    return [NasaDiscreteGust(), TunedCosineGust(), VonKarmanTurbulence()]


class Loads(SpecModel):
    """Ascent loads model: stations, mass, aerodynamics, allowables and load cases."""

    description: str = text("", description="Free text, such as the sources of the figures")
    length_m: float = quantity(unit="m", description="Length of the lift-off stack (stations "
                               "run from 0 at the nose to length_m at the tail)", gt=0)
    n_stations: int = quantity(
        101, unit="1", description="Output stations spread evenly over the length (the "
        "boundaries of segments, tanks and thrust points are added)", ge=3, le=2000)
    structure: list[MassSegment] = text(description="Structural mass segments", min_length=1)
    tanks: list[Tank] = Field(default_factory=list, description="Propellant tanks and grains")
    thrust_points: list[ThrustPoint] = Field(
        default_factory=list, description="Thrust take-out of each element with propulsion")
    aero: AeroDistribution = Field(default_factory=AeroDistribution,
                                   description="Aerodynamic load distribution")
    allowables: Allowables | None = text(None, description="Allowables per station")
    qalpha_allowable_Pa_deg: float | None = quantity(
        None, unit="Pa*deg", description="Allowable Q-alpha (the Q-alpha load indicator)", gt=0)
    trim: Literal["tvc", "none"] = text(
        "tvc", description="tvc: a side force at the gimbaled thrust points trims the "
        "aerodynamic pitching moment (3-DoF flies trimmed); none: untrimmed, the moment is "
        "balanced by angular acceleration")
    uncertainty: UncertaintyFactors = Field(
        default_factory=UncertaintyFactors, description="Uncertainty factors (reference 002 "
        "Table 1)")
    gusts: list[GustCase] = Field(default_factory=default_gusts, description="Gust cases")
    bending: Bending = Field(default_factory=Bending, description="First bending mode")
    stel_aeroelastic: bool = text(
        False, description="Static aeroelastic correction of the STEL loads through the first "
        "bending mode (needs bending.shape_x_m and bending.shape)")
    buffet: list[Buffet] = Field(default_factory=list, description="Buffet loads")
    thrust_oscillation: list[ThrustOscillation] = Field(
        default_factory=list, description="Thrust oscillation of burning elements")
    combination: Combination = Field(default_factory=Combination,
                                     description="Combination rule")
    times: AnalysisTimes = Field(default_factory=AnalysisTimes, description="Analysis times")

    @model_validator(mode="after")
    def _check(self) -> Loads:
        L = self.length_m
        groups = (("structure", self.structure, ("x_start_m", "x_end_m")),
                  ("tanks", self.tanks, ("x_start_m", "x_end_m")),
                  ("thrust_points", self.thrust_points, ("x_m",)),
                  ("aero.components", self.aero.components, ("x_start_m", "x_end_m")))
        for where, items, keys in groups:
            for i, item in enumerate(items):
                for k in keys:
                    if getattr(item, k) > L + 1e-9:
                        raise ValueError(f"{where}[{i}].{k}: beyond length_m ({L} m)")
        self._check_mode_shape()
        names = [g.name for g in self.gusts]
        for i, n in enumerate(names):
            if n in names[:i]:
                raise ValueError(f"gusts[{i}].name: duplicate name {n!r}")
        return self

    def _check_mode_shape(self) -> None:
        xs = self.bending.shape_x_m
        if xs is None:
            if self.stel_aeroelastic:
                raise ValueError("stel_aeroelastic: needs a mode shape (bending.shape_x_m and "
                                 "bending.shape)")
            return
        tol = 1e-6 * self.length_m
        if xs[0] > tol or xs[-1] < self.length_m - tol:
            raise ValueError(f"bending.shape_x_m: must span the stations 0 to length_m "
                             f"({self.length_m} m)")


def check_loads(scenario) -> None:
    """Cross-references of ``scenario.loads`` against the vehicle (element and aerodynamic
    model names, masses, tank shares, thrust points). Raises ValueError with the field path."""
    loads = scenario.loads
    if loads is None:
        return
    v = scenario.vehicle
    elements = {e.name: e for e in v.elements}
    _check_names(loads, elements, {a.name for a in v.aerodynamics})
    _check_masses(loads, elements)
    _check_propulsion(loads, elements)
    _check_aero_cover(loads, v)


def _check_names(loads: Loads, elements: dict, aero_names: set[str]) -> None:
    lists = (("structure", loads.structure), ("tanks", loads.tanks),
             ("thrust_points", loads.thrust_points), ("aero.components", loads.aero.components),
             ("thrust_oscillation", loads.thrust_oscillation))
    for where, items in lists:
        for i, item in enumerate(items):
            if item.element not in elements:
                raise ValueError(f"loads.{where}[{i}].element: no element named {item.element!r}")
    for i, t in enumerate(loads.aero.tables):
        if t.aerodynamics not in aero_names:
            raise ValueError(f"loads.aero.tables[{i}].aerodynamics: no aerodynamic model "
                             f"named {t.aerodynamics!r}")


def _check_masses(loads: Loads, elements: dict) -> None:
    """Segments describe how each element's dry mass is distributed; their total is scaled to
    the element's dry mass (which edits and Monte Carlo dispersions change), so only an element
    with dry mass but no segments at all is an error."""
    for name, el in elements.items():
        dry = el.dry_mass_kg * el.count
        given = sum(s.mass_kg for s in loads.structure if s.element == name)
        if dry > 0 and given <= 0:
            raise ValueError(f"loads.structure: no segment holds the dry mass of element "
                             f"{name!r} ({dry:.1f} kg)")
        shares = [t.share for t in loads.tanks if t.element == name]
        if el.propellant_mass_kg > 0 and abs(sum(shares) - 1.0) > 1e-6:
            raise ValueError(f"loads.tanks: the tank shares of element {name!r} sum to "
                             f"{sum(shares):.6g}, not 1")
        if el.propellant_mass_kg == 0 and shares:
            raise ValueError(f"loads.tanks: element {name!r} has no propellant")


def _check_propulsion(loads: Loads, elements: dict) -> None:
    for name, el in elements.items():
        n = sum(1 for t in loads.thrust_points if t.element == name)
        if el.has_propulsion and n != 1:
            raise ValueError(f"loads.thrust_points: element {name!r} needs exactly one thrust "
                             f"point (has {n})")
        if not el.has_propulsion and n:
            raise ValueError(f"loads.thrust_points: element {name!r} has no propulsion")
    for i, to in enumerate(loads.thrust_oscillation):
        if not elements[to.element].has_propulsion:
            raise ValueError(f"loads.thrust_oscillation[{i}].element: element {to.element!r} "
                             "has no propulsion")


def _check_aero_cover(loads: Loads, vehicle) -> None:
    tabled = {t.aerodynamics for t in loads.aero.tables}
    for i, c in enumerate(vehicle.configurations):
        if c.aerodynamics is None or c.aerodynamics in tabled:
            continue
        if not any(comp.element in c.elements for comp in loads.aero.components):
            raise ValueError(f"loads.aero: configuration {c.name!r} (vehicle.configurations[{i}])"
                             " flies aerodynamics but no table or component covers it")
