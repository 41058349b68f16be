"""6-DoF vehicle data: mass properties, gimbals, aerodynamic moments, slosh and bending.

Stations are distances along the vehicle axis from the nose, aft positive (m). The body frame B
has x forward along the axis, y to the right and z down in the trajectory plane at lift-off.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import SpecModel, quantity, require_increasing, require_length, text


class LiquidTank(SpecModel):
    """Propellant as a cylindrical slug filling the tank from its aft end (tank level)."""

    kind: Literal["liquid"] = text("liquid", description="Liquid propellant in a tank")
    top_m: float = quantity(unit="m", description="Station of the tank's forward end", ge=0)
    bottom_m: float = quantity(unit="m", description="Station of the tank's aft end", ge=0)
    radius_m: float = quantity(unit="m", description="Tank radius", gt=0)

    @model_validator(mode="after")
    def _check(self) -> LiquidTank:
        if self.bottom_m <= self.top_m:
            raise ValueError("bottom_m: must be aft of top_m (greater)")
        return self


class SolidGrain(SpecModel):
    """A cylindrical grain burning outward from its bore (radial burn-back)."""

    kind: Literal["solid"] = text("solid", description="Solid grain")
    top_m: float = quantity(unit="m", description="Station of the grain's forward end", ge=0)
    bottom_m: float = quantity(unit="m", description="Station of the grain's aft end", ge=0)
    outer_radius_m: float = quantity(unit="m", description="Grain outer radius (case)", gt=0)
    bore_radius_m: float = quantity(unit="m", description="Bore radius at ignition", ge=0)

    @model_validator(mode="after")
    def _check(self) -> SolidGrain:
        if self.bottom_m <= self.top_m:
            raise ValueError("bottom_m: must be aft of top_m (greater)")
        if self.bore_radius_m >= self.outer_radius_m:
            raise ValueError("bore_radius_m: must be < outer_radius_m")
        return self


class PropellantTable(SpecModel):
    """Propellant CG and inertia (about its own CG) given vs the fraction of propellant left."""

    kind: Literal["table"] = text("table", description="Tabulated mass properties")
    fraction: list[float] = quantity(
        unit="1", description="Propellant fraction left, increasing from 0 to 1", min_length=2)
    cg_m: list[float] = quantity(unit="m", description="Station of the propellant CG")
    ixx_kg_m2: list[float] = quantity(unit="kg*m^2", description="Roll inertia about its CG")
    iyy_kg_m2: list[float] = quantity(unit="kg*m^2", description="Pitch/yaw inertia about its CG")

    @model_validator(mode="after")
    def _check(self) -> PropellantTable:
        require_increasing(self.fraction, "fraction")
        if self.fraction[0] != 0.0 or self.fraction[-1] != 1.0:
            raise ValueError("fraction: must run from 0 to 1")
        n = len(self.fraction)
        for name in ("cg_m", "ixx_kg_m2", "iyy_kg_m2"):
            require_length(getattr(self, name), n, name, "fraction")
        return self


class MassProperties(SpecModel):
    """CG and inertia of one element unit: dry part plus propellant (reference 000 §3.3)."""

    dry_cg_m: float = quantity(unit="m", description="Station of the dry-mass CG", ge=0)
    dry_ixx_kg_m2: float = quantity(
        unit="kg*m^2", description="Dry roll inertia of one unit about its CG", ge=0)
    dry_iyy_kg_m2: float = quantity(
        unit="kg*m^2", description="Dry pitch/yaw inertia of one unit about its CG", ge=0)
    radial_offset_m: float = quantity(
        0.0, unit="m", description="Booster groups: distance of each unit's axis from the "
        "vehicle axis (units spaced evenly around it)", ge=0)
    propellant: LiquidTank | SolidGrain | PropellantTable | None = Field(
        None, discriminator="kind", description="How the propellant's CG and inertia vary")


class Gimbal(SpecModel):
    """A gimballed engine: hinge, engine inertia for tail-wags-dog, deflection limit."""

    hinge_m: float = quantity(unit="m", description="Station of the gimbal hinge", ge=0)
    engine_mass_kg: float = quantity(0.0, unit="kg", description="Mass of the moving engine", ge=0)
    first_moment_kg_m: float = quantity(
        0.0, unit="kg*m", description="S_e: engine mass times its CG distance aft of the hinge",
        ge=0)
    inertia_kg_m2: float = quantity(
        0.0, unit="kg*m^2", description="I_e: engine inertia about the hinge", ge=0)
    roll_arm_m: float = quantity(
        0.0, unit="m", description="e_gp: arm of differential deflection for roll control "
        "(0: no roll control by this engine set)", ge=0)
    max_deflection_deg: float = quantity(
        6.0, unit="deg", description="Deflection limit per axis", gt=0, le=30)
    nozzle_exit_m: float | None = quantity(
        None, unit="m", description="Station of the nozzle exit, for jet damping (default: "
        "the hinge)", ge=0)


class AeroMoments(SpecModel):
    """Centre of pressure and damping derivatives vs Mach (moments about the CG)."""

    mach: list[float] = quantity(unit="1", description="Mach breakpoints, increasing", min_length=2)
    x_cp_m: list[float] = quantity(unit="m", description="Centre of pressure station")
    cmq_per_rad: list[float] | None = quantity(
        None, unit="1/rad", description="Pitch damping C_mq (per q L / 2V), negative is damping")
    clp_per_rad: list[float] | None = quantity(
        None, unit="1/rad", description="Roll damping C_lp (per p L / 2V), negative is damping")

    @model_validator(mode="after")
    def _check(self) -> AeroMoments:
        require_increasing(self.mach, "mach")
        for name in ("x_cp_m", "cmq_per_rad", "clp_per_rad"):
            require_length(getattr(self, name), len(self.mach), name, "mach")
        return self


class SloshTank(SpecModel):
    """An equivalent spring-mass slosh mode of one tank (reference 001 §2).

    The frequency is given at 1 g of sensed acceleration and scales with the square root of
    the sensed acceleration normal to the free surface (eq. 4), so it vanishes in free flight.
    """

    name: str = text(description="Tank name")
    element: str = text(description="Element whose propellant sloshes")
    fill: list[float] = quantity(
        unit="1", description="Fill fractions (propellant left), increasing", min_length=2)
    mass_fraction: list[float] = quantity(
        unit="1", description="Slosh mass as a fraction of the element's propellant left")
    station_m: list[float] = quantity(unit="m", description="Station of the slosh-mass hinge")
    frequency_1g_hz: list[float] = quantity(
        unit="Hz", description="Slosh frequency at 1 g of sensed acceleration")
    damping: list[float] = quantity(unit="1", description="Damping ratio (baffles raise it)")
    model: Literal["vertical", "inclined"] = text(
        "vertical", description="vertical: slosh in the plane normal to the body axis; "
        "inclined: along the free surface set by the smoothed acceleration (reference 001 §2.1)")
    surface_time_constant_s: float = quantity(
        0.3, unit="s", description="Inclined model: averaging time of the acceleration that "
        "orients the free surface", gt=0)

    @model_validator(mode="after")
    def _check(self) -> SloshTank:
        require_increasing(self.fill, "fill")
        for name in ("mass_fraction", "station_m", "frequency_1g_hz", "damping"):
            require_length(getattr(self, name), len(self.fill), name, "fill")
        if any(not 0 <= f < 1 for f in self.mass_fraction):
            raise ValueError("mass_fraction: every entry must be in [0, 1)")
        return self


class BendingMode(SpecModel):
    """One lateral bending mode, the same in pitch and yaw, tabulated vs flight time.

    Shapes are lateral displacements per unit modal coordinate, slopes section rotations per
    unit modal coordinate, both given for the pitch plane (displacement along +z, rotation
    about +y); the yaw plane uses the same mode turned +90 deg about the body axis.
    """

    name: str = text("mode 1", description="Mode name")
    time_s: list[float] = quantity(unit="s", description="Flight times, increasing", min_length=2)
    frequency_hz: list[float] = quantity(unit="Hz", description="Natural frequency")
    damping: list[float] = quantity(unit="1", description="Structural damping ratio")
    generalized_mass_kg: list[float] = quantity(unit="kg", description="Generalized mass")
    shape_engine: list[float] = quantity(unit="1", description="Shape at the gimbal hinge")
    slope_engine_rad: list[float] = quantity(unit="rad", description="Slope at the hinge")
    shape_cp: list[float] = quantity(unit="1", description="Shape at the centre of pressure")
    slope_sensor_rad: list[float] = quantity(unit="rad", description="Slope at the rate sensor")

    @model_validator(mode="after")
    def _check(self) -> BendingMode:
        require_increasing(self.time_s, "time_s")
        for name in ("frequency_hz", "damping", "generalized_mass_kg", "shape_engine",
                     "slope_engine_rad", "shape_cp", "slope_sensor_rad"):
            require_length(getattr(self, name), len(self.time_s), name, "time_s")
        if any(v <= 0 for v in self.generalized_mass_kg):
            raise ValueError("generalized_mass_kg: every entry must be > 0")
        if any(v <= 0 for v in self.frequency_hz):
            raise ValueError("frequency_hz: every entry must be > 0")
        return self


class Flexibility(SpecModel):
    """Slosh tanks and bending modes of the vehicle."""

    slosh: list[SloshTank] = Field(default_factory=list, description="Slosh modes per tank")
    bending: list[BendingMode] = Field(default_factory=list, description="Bending modes")
