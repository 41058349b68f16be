"""Physical coefficients of the launcher at one point of interest (reference 000 §4.1).

Conventions (the same for every field below):

- SI units; angles in rad.
- **Stations** ``*_station_m`` are distances along the vehicle axis measured from the nose,
  positive aft (the convention of ``engine.spec.vehicle``: ``x_cp_m`` "from the nose").
- The pitch plane is (X_D, Z_D) of reference 000 figure 2: z is the lateral displacement of the
  centre of gravity along Z_D and theta the rotation about Y_D; a positive theta moves the nose
  towards -Z_D, so a point at station x is displaced by ``z + (x - x_cg) * theta``.
- Lever arms of equations (1)-(9): ``l_CP = x_cg - x_cp`` (positive when the centre of
  pressure is ahead of the CG, i.e. aerodynamically unstable) and ``l_PVP = x_hinge - x_cg``.
- Bending mode shapes: ``displacement`` is the lateral (Z_D) displacement per unit modal
  coordinate eta (dimensionless, eta in m) and ``slope_per_m`` the section rotation in the
  theta sense per unit eta (rad/m), so a sensor at x measures ``theta + slope(x) * eta``.
  Modes are the free-free modes of the whole vehicle with propellant frozen and the engines
  locked (orthogonal to the rigid motions), with generalized mass ``generalized_mass_kg``.
- Engines (tail-wags-dog): ``first_moment_kg_m`` S_e = m_e l_e and ``hinge_inertia_kg_m2``
  I_e are per engine about its hinge; ``count`` engines gimbal together. ``thrust_n`` of the
  point is the total thrust, ``tvc_thrust_n`` the part the deflection turns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _finite(path: str, value: float) -> None:
    if not math.isfinite(value):
        raise ValueError(f"{path}: must be finite")


def _positive(path: str, value: float) -> None:
    _finite(path, value)
    if value <= 0.0:
        raise ValueError(f"{path}: must be > 0")


def _non_negative(path: str, value: float) -> None:
    _finite(path, value)
    if value < 0.0:
        raise ValueError(f"{path}: must be >= 0")


@dataclass(frozen=True)
class BendingMode:
    """One free-free bending mode in one plane, tabulated along the vehicle.

    ``station_m`` (m, increasing), ``displacement`` (1, per unit eta) and ``slope_per_m``
    (rad/m, per unit eta) are tables of equal length; values at any station (engine hinge,
    sensor, slosh tanks, aerodynamic stations) are linearly interpolated. Every station the
    model needs must lie inside the table.
    """

    frequency_rad_s: float  #: natural frequency omega (rad/s)
    damping_ratio: float  #: structural damping zeta (1)
    generalized_mass_kg: float  #: generalized (modal) mass mu (kg)
    station_m: tuple[float, ...]  #: table stations from the nose (m)
    displacement: tuple[float, ...]  #: mode shape phi at the stations (1)
    slope_per_m: tuple[float, ...]  #: mode slope sigma at the stations (rad/m)

    def at(self, station_m: float, path: str = "mode") -> tuple[float, float]:
        """(phi, sigma) at a station; raises if the station is outside the table."""
        x = np.asarray(self.station_m, dtype=float)
        if not x[0] <= station_m <= x[-1]:
            raise ValueError(
                f"{path}.station_m: table [{x[0]}, {x[-1]}] m does not cover station "
                f"{station_m} m"
            )
        phi = float(np.interp(station_m, x, self.displacement))
        sigma = float(np.interp(station_m, x, self.slope_per_m))
        return phi, sigma

    def validate(self, path: str) -> None:
        _positive(f"{path}.frequency_rad_s", self.frequency_rad_s)
        _non_negative(f"{path}.damping_ratio", self.damping_ratio)
        if self.damping_ratio >= 1.0:
            raise ValueError(f"{path}.damping_ratio: must be < 1")
        _positive(f"{path}.generalized_mass_kg", self.generalized_mass_kg)
        n = len(self.station_m)
        if n < 2:
            raise ValueError(f"{path}.station_m: needs at least 2 stations")
        for name in ("displacement", "slope_per_m"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{path}.{name}: must have the length of station_m ({n})")
            for i, v in enumerate(getattr(self, name)):
                _finite(f"{path}.{name}[{i}]", v)
        if np.any(np.diff(np.asarray(self.station_m, dtype=float)) <= 0.0):
            raise ValueError(f"{path}.station_m: must be strictly increasing")


@dataclass(frozen=True)
class SloshMass:
    """A spring-mass slosh model of one tank (the lateral displacement s is a state, in m).

    Equivalent to a pendulum of length L under axial acceleration a when
    ``frequency_rad_s**2 = a / L`` (displacement = L * pendulum angle).
    """

    mass_kg: float  #: sloshing mass m_s (kg), part of the point's total mass
    station_m: float  #: station of the mass at rest (m from the nose)
    frequency_rad_s: float  #: slosh natural frequency omega_s (rad/s), as at this point
    damping_ratio: float  #: slosh damping zeta_s (1)
    #: index of the tank in the scenario's ``vehicle.flexibility.slosh`` (the 6-DoF states it
    #: maps to, ``engine.linearization.jacobian``); None: its position in ``PlantPoint.slosh``
    tank_index: int | None = None

    def validate(self, path: str) -> None:
        _positive(f"{path}.mass_kg", self.mass_kg)
        _finite(f"{path}.station_m", self.station_m)
        _positive(f"{path}.frequency_rad_s", self.frequency_rad_s)
        _non_negative(f"{path}.damping_ratio", self.damping_ratio)
        if self.damping_ratio >= 1.0:
            raise ValueError(f"{path}.damping_ratio: must be < 1")


@dataclass(frozen=True)
class TvcEngine:
    """Gimballed engine mass data for tail-wags-dog (per engine, about its hinge)."""

    mass_kg: float  #: engine (moving part) mass m_e (kg)
    first_moment_kg_m: float  #: S_e = m_e * l_e, l_e the hinge-to-engine-CG distance (kg m)
    hinge_inertia_kg_m2: float  #: I_e, pitch inertia about the hinge (kg m^2)
    count: int = 1  #: number of engines gimballing together

    def validate(self, path: str) -> None:
        _positive(f"{path}.mass_kg", self.mass_kg)
        _non_negative(f"{path}.first_moment_kg_m", self.first_moment_kg_m)
        _non_negative(f"{path}.hinge_inertia_kg_m2", self.hinge_inertia_kg_m2)
        if self.count < 1:
            raise ValueError(f"{path}.count: must be >= 1")
        arm = self.first_moment_kg_m / self.mass_kg
        if self.hinge_inertia_kg_m2 < self.mass_kg * arm**2 * (1.0 - 1e-12):
            raise ValueError(
                f"{path}.hinge_inertia_kg_m2: must be >= S_e^2/m_e (parallel-axis theorem)"
            )


@dataclass(frozen=True)
class Actuator:
    """Second-order TVC actuator: delta'' = wn^2 (delta_cmd - delta) - 2 zeta wn delta'."""

    natural_frequency_rad_s: float  #: omega_n (rad/s)
    damping_ratio: float  #: zeta (1)

    def validate(self, path: str) -> None:
        _positive(f"{path}.natural_frequency_rad_s", self.natural_frequency_rad_s)
        _positive(f"{path}.damping_ratio", self.damping_ratio)


@dataclass(frozen=True)
class AeroStation:
    """One slice of the distributed normal-force slope (distributed aerodynamics)."""

    station_m: float  #: slice centre (m from the nose)
    dcn_alpha_dx_per_m: float  #: dC_N_alpha/dx over the slice (1/(rad m))
    length_m: float  #: slice length (m); the slice force slope is q S dC_N/dx length

    def validate(self, path: str) -> None:
        _finite(f"{path}.station_m", self.station_m)
        _finite(f"{path}.dcn_alpha_dx_per_m", self.dcn_alpha_dx_per_m)
        _positive(f"{path}.length_m", self.length_m)


@dataclass(frozen=True)
class PlantPoint:
    """The launcher at one time of interest: what equations (1)-(10) need, in SI.

    Required fields describe the rigid vehicle of equations (1)-(9); the optional ones feed
    the effects of Table 1 and are only read when the effect is switched on.
    """

    time_s: float  #: time of the point on the trajectory (s)
    mass_kg: float  #: total mass M, slosh masses and engines included (kg)
    pitch_inertia_kg_m2: float  #: I_yy about the CG (kg m^2)
    yaw_inertia_kg_m2: float  #: I_zz about the CG (kg m^2)
    cg_station_m: float  #: CG station (m from the nose)
    thrust_n: float  #: total thrust T (N)
    hinge_station_m: float  #: TVC pivot (hinge) station (m from the nose)
    dynamic_pressure_pa: float  #: Q (Pa)
    speed_m_s: float  #: airspeed V (m/s)
    reference_area_m2: float  #: aerodynamic reference area S (m^2)
    cn_alpha_per_rad: float  #: normal-force slope C_N_alpha (1/rad); N_z = Q S C_N_alpha
    cp_station_m: float  #: centre of pressure station (m from the nose)
    axial_force_n: float = 0.0  #: aerodynamic axial force D along the body axis (N)
    pitch_damping_n_m_s: float = 0.0  #: extra aerodynamic damping dM/d(theta') (N m s/rad)
    roll_inertia_kg_m2: float = 0.0  #: I_xx (kg m^2), for pitch-yaw coupling
    roll_rate_rad_s: float = 0.0  #: body roll rate p (rad/s), for pitch-yaw coupling
    axial_acceleration_m_s2: float | None = None  #: sensed axial accel.; None: (T - D)/M
    #: Flight-path angle and gravity at the point. Equations (1)-(9) do not use them (in the
    #: Cartesian D frame uniform gravity acts equally on the actual and reference vehicle);
    #: they are kept to document the point and for comparisons with the 6-DoF model.
    flight_path_angle_rad: float = 0.0
    gravity_m_s2: float = 0.0
    bending: tuple[BendingMode, ...] = ()  #: k pitch-plane modes (bending effect)
    bending_yaw: tuple[BendingMode, ...] | None = None  #: yaw modes; None: as pitch
    slosh: tuple[SloshMass, ...] = ()  #: S slosh masses (slosh effect)
    engine: TvcEngine | None = None  #: engine mass data (tail-wags-dog effect)
    mass_flow_kg_s: float = 0.0  #: propellant mass flow (jet damping effect) (kg/s)
    nozzle_exit_station_m: float | None = None  #: nozzle exit station (jet damping) (m)
    sensor_station_m: float | None = None  #: IMU / rate-gyro station (sensor effect) (m)
    actuator: Actuator | None = None  #: TVC actuator (actuator effect)
    aero_stations: tuple[AeroStation, ...] = ()  #: distributed aerodynamics slices
    #: thrust of the gimballed engines (N), which delta deflects; None: all of ``thrust_n``
    #: (boosters without a gimbal burn along the axis)
    tvc_thrust_n: float | None = None

    # -- derived coefficients (cheap properties, no caching) --
    @property
    def normal_force_slope_n_per_rad(self) -> float:
        """N_z = Q S C_N_alpha (N/rad)."""
        return self.dynamic_pressure_pa * self.reference_area_m2 * self.cn_alpha_per_rad

    @property
    def gimballed_thrust(self) -> float:
        """The thrust delta deflects (N): ``tvc_thrust_n`` or all of ``thrust_n``."""
        return self.thrust_n if self.tvc_thrust_n is None else self.tvc_thrust_n

    @property
    def cp_lever_arm_m(self) -> float:
        """l_CP = x_cg - x_cp (m); > 0 when the CP is ahead of the CG."""
        return self.cg_station_m - self.cp_station_m

    @property
    def tvc_lever_arm_m(self) -> float:
        """l_PVP = x_hinge - x_cg (m), hinge to CG."""
        return self.hinge_station_m - self.cg_station_m

    @property
    def axial_acceleration(self) -> float:
        """Sensed axial acceleration a (m/s^2): the given value or (T - D)/M."""
        if self.axial_acceleration_m_s2 is not None:
            return self.axial_acceleration_m_s2
        return (self.thrust_n - self.axial_force_n) / self.mass_kg

    def modes(self, axis: str) -> tuple[BendingMode, ...]:
        if axis == "yaw" and self.bending_yaw is not None:
            return self.bending_yaw
        return self.bending

    def validate(self, path: str = "point") -> None:
        """Check the rigid data; effect data is checked by ``validate_effects``."""
        for name in ("mass_kg", "pitch_inertia_kg_m2", "yaw_inertia_kg_m2", "speed_m_s"):
            _positive(f"{path}.{name}", getattr(self, name))
        for name in ("thrust_n", "dynamic_pressure_pa", "reference_area_m2", "roll_inertia_kg_m2"):
            _non_negative(f"{path}.{name}", getattr(self, name))
        for name in (
            "time_s", "cg_station_m", "hinge_station_m", "cn_alpha_per_rad", "cp_station_m",
            "axial_force_n", "pitch_damping_n_m_s", "roll_rate_rad_s", "flight_path_angle_rad",
            "gravity_m_s2",
        ):
            _finite(f"{path}.{name}", getattr(self, name))
        if self.axial_acceleration_m_s2 is not None:
            _finite(f"{path}.axial_acceleration_m_s2", self.axial_acceleration_m_s2)
        if self.tvc_thrust_n is not None:
            _non_negative(f"{path}.tvc_thrust_n", self.tvc_thrust_n)
            if self.tvc_thrust_n > self.thrust_n * (1 + 1e-12):
                raise ValueError(f"{path}.tvc_thrust_n: must be <= thrust_n")
        slosh_mass = sum(s.mass_kg for s in self.slosh)
        if slosh_mass >= self.mass_kg:
            raise ValueError(f"{path}.slosh: total slosh mass must be < mass_kg")
