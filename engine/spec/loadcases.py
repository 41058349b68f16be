"""Load cases of the loads section: uncertainty factors, gusts, bending mode, buffet, thrust
oscillation, the combination rule and the analysis times.

Equation numbers refer to reference 002 (Irvine, Combined Ascent Loads for Launch Vehicle
Analysis, Rev J): (1)-(2) the tuned 1-cos gust, (3) JSC-65829 and (4) Titan IV combination,
Table 1 uncertainty factors, (2.73)-(2.74) the NASA discrete gust, (B-2) von Karman.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import SpecModel, quantity, require_increasing, require_length, text

FT = 0.3048  # m per international foot


class UncertaintyFactors(SpecModel):
    """Factors on each load source; defaults from reference 002 Table 1."""

    maneuvering: float = quantity(
        1.5, unit="1", description="Maneuvering loads (Table 1; not applied by the quasi-static "
        "3-DoF loads, which have no maneuver case)", ge=1)
    stel: float = quantity(1.25, unit="1", description="STEL, axial and lateral (Table 1)", ge=1)
    gust: float = quantity(1.3, unit="1", description="Gust (Table 1)", ge=1)
    buffet_loads: float = quantity(1.2, unit="1", description="Buffet loads (Table 1)", ge=1)
    buffet_acceleration: float = quantity(
        1.5, unit="1", description="Buffet accelerations (Table 1; recorded, not applied: no "
        "buffet accelerations are computed)", ge=1)
    thrust_oscillation: float = quantity(
        1.0, unit="1", description="Thrust oscillation (not in Table 1)", ge=1)


class NasaDiscreteGust(SpecModel):
    """Classical NASA discrete gust, eq. (2.73)-(2.74): 1-cos edges over 30 m, thickness 60-300
    m, 1-percent-risk amplitude from the base height. Flown through at the vertical speed."""

    kind: Literal["nasa_discrete"] = "nasa_discrete"
    name: str = text("NASA discrete gust", description="Case name")
    thickness_min_m: float = quantity(60.0, unit="m", description="Smallest gust thickness",
                                      ge=60, le=300)
    thickness_max_m: float = quantity(300.0, unit="m", description="Largest gust thickness",
                                      ge=60, le=300)
    n_thickness: int = quantity(9, unit="1", description="Thicknesses searched between min "
                                "and max", ge=1, le=100)
    amplitude_scale: float = quantity(1.0, unit="1", description="Factor on eq. (2.74)", gt=0)

    @model_validator(mode="after")
    def _check(self) -> NasaDiscreteGust:
        if self.thickness_max_m < self.thickness_min_m:
            raise ValueError("thickness_max_m: must be >= thickness_min_m")
        return self


class TunedCosineGust(SpecModel):
    """Discrete (1 - cos wt) gust normal to the flight, w = 2 pi V/L_G (eq. 1-2), its length
    searched for the peak response of the first bending mode."""

    kind: Literal["tuned_1cos"] = "tuned_1cos"
    name: str = text("tuned 1-cos gust", description="Case name")
    amplitude_m_s: float | None = quantity(
        None, unit="m/s", description="Peak gust velocity; none: eq. (2.74) at the altitude",
        gt=0)
    length_min_m: float = quantity(10.0, unit="m", description="Shortest gust length", gt=0)
    length_max_m: float = quantity(3000.0, unit="m", description="Longest gust length", gt=0)
    n_lengths: int = quantity(60, unit="1", description="Lengths searched (log-spaced)", ge=1,
                              le=1000)

    @model_validator(mode="after")
    def _check(self) -> TunedCosineGust:
        if self.length_max_m < self.length_min_m:
            raise ValueError("length_max_m: must be >= length_min_m")
        return self


class VonKarmanTurbulence(SpecModel):
    """Von Karman vertical gust spectrum, eq. (B-2); the bending moment is k_sigma times its RMS
    response. Defaults from reference 002 App. B: 85 ft/s to 30,000 ft, 30 ft/s at 80,000 ft,
    L = 2500 ft."""

    kind: Literal["von_karman"] = "von_karman"
    name: str = text("von Karman turbulence", description="Case name")
    rms_altitude_m: list[float] = quantity(
        [0.0, 30000 * FT, 80000 * FT], unit="m", description="Altitudes of rms_m_s, increasing",
        min_length=1)
    rms_m_s: list[float] = quantity(
        [85 * FT, 85 * FT, 30 * FT], unit="m/s",
        description="RMS gust velocity at each altitude (linear; held beyond the ends)")
    length_scale_m: float = quantity(2500 * FT, unit="m", description="Integral length scale L",
                                     gt=0)
    von_karman_constant: float = quantity(
        1.339, unit="1", description="a in eq. (B-2); 1.339 makes the spectrum integrate to "
        "v_rms^2 (reference 002 prints 1.330)", gt=0)
    k_sigma: float = quantity(
        1.0, unit="1", description="Design load in multiples of the RMS response (1: the FAA "
        "85 ft/s is a design intensity, not a measured RMS)", gt=0)

    @model_validator(mode="after")
    def _check(self) -> VonKarmanTurbulence:
        require_increasing(self.rms_altitude_m, "rms_altitude_m")
        require_length(self.rms_m_s, len(self.rms_altitude_m), "rms_m_s", "rms_altitude_m")
        return self


GustCase = Annotated[NasaDiscreteGust | TunedCosineGust | VonKarmanTurbulence,
                     Field(discriminator="kind")]


class Bending(SpecModel):
    """First free-free bending mode, used as a single-degree-of-freedom dynamic amplification
    of the gust and buffet loads (a hook: the 6-DoF bending data will replace it) and, with its
    shape, for the static aeroelastic correction of the STEL loads (``loads.stel_aeroelastic``,
    ``engine.loads.aeroelastic``). The shape is the lift-off stack's."""

    frequency_hz: float = quantity(
        3.0, unit="Hz", description="First bending frequency (3 Hz: a generic launcher)", gt=0)
    time_s: list[float] | None = quantity(
        None, unit="s", description="Mission times of frequency_vs_time_hz (optional)")
    frequency_vs_time_hz: list[float] | None = quantity(
        None, unit="Hz", description="First bending frequency at each time (overrides "
        "frequency_hz; linear, held beyond the ends)")
    damping_ratio: float = quantity(0.01, unit="1", description="Modal damping ratio", gt=0,
                                    lt=1)
    shape_x_m: list[float] | None = quantity(
        None, unit="m", description="Stations of the mode shape (x from the nose, aft "
        "positive), increasing, spanning 0 to length_m; for the static aeroelastic correction")
    shape: list[float] | None = quantity(
        None, unit="1", description="Free-free mode shape: lateral displacement (positive along "
        "the normal force) per unit modal displacement at each of shape_x_m (linear between; "
        "slopes by differentiation)")
    generalized_mass_kg: float | None = quantity(
        None, unit="kg", description="Generalized mass of the mode; none: sum of m(x) phi(x)^2 "
        "over the loads mass distribution at each time", gt=0)

    @model_validator(mode="after")
    def _check(self) -> Bending:
        if (self.shape_x_m is None) != (self.shape is None):
            raise ValueError("shape_x_m: give it together with shape")
        if self.shape_x_m is not None:
            if len(self.shape_x_m) < 3:
                raise ValueError("shape_x_m: needs at least 3 stations")
            require_increasing(self.shape_x_m, "shape_x_m")
            require_length(self.shape, len(self.shape_x_m), "shape", "shape_x_m")
            if not any(abs(v) > 0 for v in self.shape):
                raise ValueError("shape: must not be all zero")
        if (self.time_s is None) != (self.frequency_vs_time_hz is None):
            raise ValueError("time_s: give it together with frequency_vs_time_hz")
        if self.time_s is not None:
            require_increasing(self.time_s, "time_s")
            require_length(self.frequency_vs_time_hz, len(self.time_s), "frequency_vs_time_hz",
                           "time_s")
            if any(f <= 0 for f in self.frequency_vs_time_hz):
                raise ValueError("frequency_vs_time_hz: every entry must be > 0")
        return self



class BuffetAmplitude(SpecModel):
    """Buffet as a peak normal-force coefficient vs Mach, spread like the aerodynamic normal
    force and applied untrimmed (rigid-body inertia relief)."""

    kind: Literal["amplitude"] = "amplitude"
    name: str = text("buffet", description="Case name")
    mach: list[float] = quantity(unit="1", description="Mach breakpoints, increasing",
                                 min_length=2)
    delta_cn: list[float] = quantity(
        unit="1", description="Peak buffet normal-force coefficient (reference area of the "
        "model flown) at each Mach; zero outside the table")

    @model_validator(mode="after")
    def _check(self) -> BuffetAmplitude:
        require_increasing(self.mach, "mach")
        require_length(self.delta_cn, len(self.mach), "delta_cn", "mach")
        return self


class BuffetTable(SpecModel):
    """Buffet bending moment per station vs Mach (from wind-tunnel or CFD data)."""

    kind: Literal["table"] = "table"
    name: str = text("buffet", description="Case name")
    mach: list[float] = quantity(unit="1", description="Mach breakpoints, increasing",
                                 min_length=2)
    station_m: list[float] = quantity(unit="m", description="Stations, increasing", min_length=2)
    bending_moment_Nm: list[list[float]] = quantity(
        unit="N*m", description="Peak buffet bending moment[mach][station] (per Pa of q when "
        "per_q; unit then m^3); zero outside the Mach range")
    per_q: bool = text(False, description="The table is per unit dynamic pressure")

    @model_validator(mode="after")
    def _check(self) -> BuffetTable:
        require_increasing(self.mach, "mach")
        require_increasing(self.station_m, "station_m")
        if len(self.bending_moment_Nm) != len(self.mach) or any(
                len(r) != len(self.station_m) for r in self.bending_moment_Nm):
            raise ValueError(f"bending_moment_Nm: must be {len(self.mach)} rows (mach) of "
                             f"{len(self.station_m)} (station)")
        return self


Buffet = Annotated[BuffetAmplitude | BuffetTable, Field(discriminator="kind")]


class ThrustOscillation(SpecModel):
    """Thrust oscillation (SRM vortex shedding, pogo) of an element while it burns, as a
    fraction of its thrust, reacted quasi-statically by the vehicle's axial inertia."""

    element: str = text(description="Element with propulsion")
    amplitude_fraction: float = quantity(
        unit="1", description="Zero-to-peak oscillation as a fraction of the element's thrust",
        ge=0, le=1)
    mean_fraction: float = quantity(
        0.0, unit="1", description="Mean thrust offset of the oscillation ('mean TO' of eq. 3)",
        ge=-1, le=1)


class Combination(SpecModel):
    """Combination of STEL, gust, buffet and thrust oscillation (reference 002)."""

    rule: Literal["jsc_65829", "titan_iv"] = text(
        "jsc_65829", description="jsc_65829: eq. (3); titan_iv: eq. (4) (Titan IV maximum "
        "airloads), with the dispersion term")
    dispersion_fraction: float = quantity(
        0.0, unit="1", description="eq. (4): M_dispersions as a fraction of the STEL load", ge=0)


class AnalysisTimes(SpecModel):
    """When loads are computed: chosen times, plus samples across the trajectory."""

    max_q: bool = text(True, description="At maximum dynamic pressure")
    max_qalpha: bool = text(True, description="At maximum Q-alpha")
    max_axial_g: bool = text(True, description="At maximum axial acceleration")
    staging: bool = text(True, description="Just before each event that drops an element")
    extra_s: list[float] = quantity(
        [], unit="s", description="Further mission times (nearest trajectory sample)")
    trajectory_samples: int = quantity(
        200, unit="1", description="Samples across the powered or atmospheric flight (0: none)", ge=0,
        le=5000)
    min_q_Pa: float = quantity(
        10.0, unit="Pa", description="Unpowered samples below this q are left out", ge=0)
