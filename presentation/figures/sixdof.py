"""6-DoF dashboard figures: attitude, body rates, TVC, attitude errors, slosh and bending.

Pure functions of the time series, like ``presentation.figures.trajectory``; a 3-DoF result has none
of these channels, so its dashboard leaves them out.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from presentation.figures.timeseries import _as_dict, _time_figure

Series = Mapping[str, Sequence[float | None]]
FigureDict = dict[str, Any]

SLOSH_TANKS = 4
BENDING_MODES = 4


def attitude_6dof(series, units=None, events=None) -> FigureDict:
    """Attitude angles (2-3-1 from the lift-off vertical) and aerodynamic angles."""
    left = [("attitude_pitch_deg", "Pitch from vertical", "deg"),
            ("attitude_yaw_deg", "Yaw", "deg"), ("attitude_roll_deg", "Roll", "deg")]
    right = [("alpha_pitch_deg", "\u03b1 (pitch plane)", "deg"), ("beta_deg", "\u03b2", "deg")]
    return _as_dict(_time_figure("Attitude and aerodynamic angles (6-DoF)", series, units,
                                 events, ("Attitude", left), ("Aero angle", right)))


def rates_and_errors(series, units=None, events=None) -> FigureDict:
    left = [("p_deg_s", "Roll rate p", "deg/s"), ("q_deg_s", "Pitch rate q", "deg/s"),
            ("r_deg_s", "Yaw rate r", "deg/s")]
    right = [("att_err_pitch_deg", "Pitch error", "deg"), ("att_err_yaw_deg", "Yaw error", "deg"),
             ("att_err_roll_deg", "Roll error", "deg")]
    return _as_dict(_time_figure("Body rates and attitude errors", series, units, events,
                                 ("Rate", left), ("Error", right)))


def tvc(series, units=None, events=None) -> FigureDict:
    left = [("tvc_pitch_deg", "Pitch deflection", "deg"), ("tvc_yaw_deg", "Yaw deflection", "deg"),
            ("tvc_roll_deg", "Roll deflection", "deg"),
            ("tvc_cmd_pitch_deg", "Pitch command", "deg"), ("tvc_cmd_yaw_deg", "Yaw command", "deg")]
    right = [("tvc_rate_pitch_deg_s", "Pitch rate", "deg/s"),
             ("tvc_rate_yaw_deg_s", "Yaw rate", "deg/s")]
    return _as_dict(_time_figure("TVC commands, deflections and rates", series, units, events,
                                 ("Deflection", left), ("Rate", right)))


def slosh(series, units=None, events=None) -> FigureDict:
    left = [(f"slosh{s}_amplitude_m", f"Tank {s + 1} amplitude", "m") for s in range(SLOSH_TANKS)]
    right = [(f"slosh{s}_frequency_hz", f"Tank {s + 1} frequency", "Hz")
             for s in range(SLOSH_TANKS)]
    return _as_dict(_time_figure("Slosh", series, units, events, ("Amplitude", left),
                                 ("Frequency", right)))


def bending(series, units=None, events=None) -> FigureDict:
    left = [(f"bend{j}_{plane}", f"Mode {j + 1} {plane}", "1")
            for j in range(BENDING_MODES) for plane in ("pitch", "yaw")]
    return _as_dict(_time_figure("Bending modal coordinates", series, units, events,
                                 ("Modal coordinate", left)))


def mass_properties(series, units=None, events=None) -> FigureDict:
    return _as_dict(_time_figure(
        "Centre of gravity and inertia", series, units, events,
        ("CG station", [("x_cg_m", "CG from the nose", "m")]),
        ("Inertia", [("ixx_kg_m2", "I_xx", "kg*m^2"), ("iyy_kg_m2", "I_yy", "kg*m^2")])))


BUILDERS: tuple[tuple[str, Callable[..., FigureDict]], ...] = (
    ("Attitude (6-DoF)", attitude_6dof),
    ("Body rates and attitude errors", rates_and_errors),
    ("TVC", tvc),
    ("Slosh", slosh),
    ("Bending", bending),
    ("Mass properties", mass_properties),
)

CHANNELS = tuple(
    [c for c in ("attitude_pitch_deg", "attitude_yaw_deg", "attitude_roll_deg", "alpha_pitch_deg",
                 "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s", "att_err_pitch_deg",
                 "att_err_yaw_deg", "att_err_roll_deg", "tvc_pitch_deg", "tvc_yaw_deg",
                 "tvc_roll_deg", "tvc_cmd_pitch_deg", "tvc_cmd_yaw_deg", "tvc_rate_pitch_deg_s",
                 "tvc_rate_yaw_deg_s", "x_cg_m", "ixx_kg_m2", "iyy_kg_m2")]
    + [f"slosh{s}_{k}" for s in range(SLOSH_TANKS) for k in ("amplitude_m", "frequency_hz")]
    + [f"bend{j}_{p}" for j in range(BENDING_MODES) for p in ("pitch", "yaw")]
)
