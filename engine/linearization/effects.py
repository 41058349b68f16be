"""Which effects of reference 000 Table 1 the analytic model includes, and their data checks."""

from __future__ import annotations

from dataclasses import dataclass, fields

from .point import PlantPoint

AXES = ("pitch", "yaw")


@dataclass(frozen=True)
class Effects:
    """Switches of reference 000 Table 1 (all off: the rigid model of equations (1)-(9)).

    ``aero_damping`` keeps the ``-l_CP theta'/V`` term of the angle of attack (equation 3);
    switching it off gives the textbook attitude-only aerodynamic model. It mirrors the
    6-DoF block ``rate_alpha``; the C_mq moment is the point's ``pitch_damping_n_m_s``
    (6-DoF block ``aero_damping``).
    """

    bending: bool = False  #: k flexible modes per plane (2k states)
    slosh: bool = False  #: S spring-mass slosh models (2S states)
    tail_wags_dog: bool = False  #: engine mass and inertia reactions (delta'' input or state)
    distributed_aero: bool = False  #: normal force from ``aero_stations`` instead of the CP
    jet_damping: bool = False  #: momentum carried by the exhaust: -mdot l_ne^2 theta'
    sensor: bool = False  #: attitude/rate/position outputs at the sensor station
    actuator: bool = False  #: 2nd-order actuator: input delta_cmd, states delta, delta'
    pitch_yaw_coupling: bool = False  #: roll-rate coupling (needs both axes)
    aero_damping: bool = True  #: the l_CP theta'/V term of equation (3)

    @classmethod
    def all(cls) -> Effects:
        """Every effect of Table 1 on."""
        return cls(**{f.name: True for f in fields(cls)})

    def enabled(self) -> tuple[str, ...]:
        return tuple(f.name for f in fields(self) if getattr(self, f.name))


def check_axes(axes: tuple[str, ...], effects: Effects) -> tuple[str, ...]:
    axes = tuple(axes)
    if not axes or len(set(axes)) != len(axes) or any(a not in AXES for a in axes):
        raise ValueError(f"axes: must be distinct values of {AXES}, got {axes}")
    axes = tuple(a for a in AXES if a in axes)
    if effects.pitch_yaw_coupling and axes != AXES:
        raise ValueError("effects.pitch_yaw_coupling: needs axes=('pitch', 'yaw')")
    return axes


def validate_actuator(point: PlantPoint, effects: Effects, path: str) -> None:
    """The actuator's part of ``validate_effects``."""
    if effects.actuator:
        if point.actuator is None:
            raise ValueError(f"{path}.actuator: effect 'actuator' needs actuator data")
        point.actuator.validate(f"{path}.actuator")


def validate_effects(point: PlantPoint, effects: Effects, axes: tuple[str, ...], path: str) -> None:
    """Check the point's data for the effects switched on; errors name the field path."""
    point.validate(path)
    if effects.bending:
        for axis in axes:
            name = "bending_yaw" if axis == "yaw" and point.bending_yaw is not None else "bending"
            modes = getattr(point, name)
            if not modes:
                raise ValueError(f"{path}.{name}: effect 'bending' is on but no modes are given")
            for i, mode in enumerate(modes):
                mode.validate(f"{path}.{name}[{i}]")
    if effects.slosh:
        if not point.slosh:
            raise ValueError(f"{path}.slosh: effect 'slosh' is on but no masses are given")
        for i, mass in enumerate(point.slosh):
            mass.validate(f"{path}.slosh[{i}]")
    if effects.tail_wags_dog:
        if point.engine is None:
            raise ValueError(f"{path}.engine: effect 'tail_wags_dog' needs engine data")
        point.engine.validate(f"{path}.engine")
    validate_actuator(point, effects, path)
    if effects.jet_damping:
        if point.nozzle_exit_station_m is None:
            raise ValueError(f"{path}.nozzle_exit_station_m: effect 'jet_damping' needs it")
        if not point.mass_flow_kg_s >= 0.0:
            raise ValueError(f"{path}.mass_flow_kg_s: must be >= 0")
    if effects.sensor and point.sensor_station_m is None:
        raise ValueError(f"{path}.sensor_station_m: effect 'sensor' needs it")
    if effects.distributed_aero:
        if not point.aero_stations:
            raise ValueError(f"{path}.aero_stations: effect 'distributed_aero' needs stations")
        for i, st in enumerate(point.aero_stations):
            st.validate(f"{path}.aero_stations[{i}]")
