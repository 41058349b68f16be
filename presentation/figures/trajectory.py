"""Pure Plotly figure builders for 3-DoF ascent simulation results.

Every public builder maps plain result data to a Plotly figure dict
(``go.Figure.to_dict()``), so the web dashboards (fed JSON series by the REST
API) and the CLI HTML report draw identical plots.  Inputs:

``series``
    Mapping channel name -> 1-D sequence, all of the length of ``time_s``
    (which is mandatory).  A pandas DataFrame works as well.
``units``
    Mapping channel name -> unit string.  Channels without an entry fall back
    to the unit encoded in the name suffix (``alt_m`` -> ``m``).  Values are
    converted to display units (km, km/s, kPa, t, kN) only when the source unit
    is recognised; otherwise they are plotted unconverted with their own unit.
``events``
    Sequence of mappings with at least ``name`` and ``time_s``.

Missing, ``None`` or all-NaN channels are skipped; a channel whose length
differs from ``time_s`` raises ``ValueError`` because that is a caller bug.
The returned dicts are strict JSON (``json.dumps(fig, allow_nan=False)``
works): arrays are plain lists and non-finite samples are ``None`` (line gaps).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import plotly.graph_objects as go

from presentation.figures import _style
from presentation.figures.phases import insertion_time
from presentation.figures.timeseries import (
    Events,
    FigureDict,
    Series,
    Units,
    _as_dict,
    _convert,
    _norm_unit,
    _path_figure,
    _scaled,
    _time,
    _time_figure,
)

TITLE_ALT_VEL = "Altitude and velocity"
TITLE_ALT_DOWNRANGE = "Altitude vs downrange"
TITLE_GROUND_TRACK = "Ground track"
TITLE_Q = "Dynamic pressure and Q\u03b1"
TITLE_MACH = "Mach number"
TITLE_ATTITUDE = "Attitude and flight-path angles"
TITLE_LOADS = "Load factors"
TITLE_MASS_THRUST = "Mass, thrust and drag"
TITLE_ORBIT = "Osculating orbit"


# --------------------------------------------------------------------------- public builders


def altitude_velocity_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Geodetic altitude (km, left axis) and inertial/Earth-relative speed (km/s, right)."""
    fig = _time_figure(
        TITLE_ALT_VEL,
        series,
        units,
        events,
        ("Altitude", [("alt_m", "Altitude", "km")]),
        (
            "Speed",
            [
                ("speed_I_m_s", "Inertial speed", "km/s"),
                ("speed_E_m_s", "Earth-relative speed", "km/s"),
            ],
        ),
    )
    return _as_dict(fig)


def altitude_vs_downrange(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Altitude against downrange distance (km vs km), events as labelled markers."""
    t = _time(series)
    dr = _scaled(series, units, ("downrange_m", "Downrange", "km"), t.size)
    alt = _scaled(series, units, ("alt_m", "Altitude", "km"), t.size)
    xy = (dr[1], alt[1]) if dr and alt else None
    titles = (
        _style.axis_title("Downrange", dr[2] if dr else "km"),
        _style.axis_title("Altitude", alt[2] if alt else "km"),
    )
    return _as_dict(_path_figure(TITLE_ALT_DOWNRANGE, t, xy, titles, events))


def ground_track(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Latitude against longitude as a plain scatter (no map tiles, works offline).

    Longitude is unwrapped so a track crossing the antimeridian stays continuous;
    hover shows the true longitude in [-180, 180).  The y axis is scaled by
    1/cos(mean latitude) so the track keeps its ground shape.
    """
    t = _time(series)
    lat = _scaled(series, units, ("lat_deg", "Latitude", "deg"), t.size)
    lon = _scaled(series, units, ("lon_deg", "Longitude", "deg"), t.size)
    titles = (_style.axis_title("Longitude", "deg"), _style.axis_title("Latitude", "deg"))
    if not (lat and lon):
        return _as_dict(_path_figure(TITLE_GROUND_TRACK, t, None, titles, events))
    lon_deg, lat_deg = lon[1], lat[1]
    finite = np.isfinite(lon_deg)
    unwrapped = lon_deg.copy()
    unwrapped[finite] = np.rad2deg(np.unwrap(np.deg2rad(lon_deg[finite])))
    wrapped = (lon_deg + 180.0) % 360.0 - 180.0
    custom = np.column_stack([t, wrapped])
    fig = _path_figure(TITLE_GROUND_TRACK, t, (unwrapped, lat_deg), titles, events, custom)
    fig.update_traces(
        selector={"name": "Trajectory"},
        hovertemplate=(
            "lon %{customdata[1]:.3f}\u00b0, lat %{y:.3f}\u00b0"
            "<br>t = %{customdata[0]:.2f} s<extra></extra>"
        ),
    )
    mean_lat = float(np.nanmean(lat_deg))
    ratio = 1.0 / max(math.cos(math.radians(mean_lat)), 0.1)
    fig.update_yaxes(scaleanchor="x", scaleratio=ratio, constrain="domain")
    return _as_dict(fig)


def dynamic_pressure_vs_time(
    series: Series,
    units: Units | None = None,
    events: Events | None = None,
    limits: Mapping[str, float] | None = None,
) -> FigureDict:
    """Dynamic pressure (kPa, left) and Q-alpha (kPa*deg, right) with optional limits.

    ``limits`` may hold ``max_q_Pa`` and ``max_qalpha_Pa_deg``; each is drawn as a
    horizontal dashed line on the axis of its channel when that channel is shown.
    """
    fig = _time_figure(
        TITLE_Q,
        series,
        units,
        events,
        ("Dynamic pressure", [("q_Pa", "Dynamic pressure q", "kPa")]),
        ("Q\u03b1", [("qalpha_Pa_deg", "Q\u03b1", "kPa\u00b7deg")]),
    )
    for limit_key, channel_name, src_unit in (
        ("max_q_Pa", "Dynamic pressure q", "Pa"),
        ("max_qalpha_Pa_deg", "Q\u03b1", "Pa*deg"),
    ):
        _add_channel_limit(fig, (limits or {}).get(limit_key), channel_name, src_unit)
    return _as_dict(fig)


def _add_channel_limit(fig: go.Figure, value: Any, trace_name: str, src_unit: str) -> None:
    """Draw ``value`` (in ``src_unit``) on the axis and in the unit of ``trace_name``."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return
    trace = next((tr for tr in fig.data if tr.name == trace_name), None)
    if trace is None or not math.isfinite(value):
        return
    shown_unit = trace.meta["unit"]
    converted, unit = _convert(np.asarray(value), src_unit, shown_unit)
    if _norm_unit(unit) != _norm_unit(shown_unit):
        return
    label = f"{trace_name} limit {float(converted):.4g} {unit}"
    _style.add_limit_line(fig, float(converted), trace.yaxis or "y", label)


def mach_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Mach number against time."""
    fig = _time_figure(TITLE_MACH, series, units, events, ("Mach", [("mach", "Mach", "-")]))
    return _as_dict(fig)


def attitude_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Thrust-axis pitch/yaw (launch frame), total angle of attack and flight-path angle."""
    channels = [
        ("pitch_deg", "Pitch", "deg"),
        ("yaw_deg", "Yaw", "deg"),
        ("alpha_deg", "Angle of attack \u03b1", "deg"),
        ("flight_path_angle_deg", "Flight-path angle \u03b3", "deg"),
    ]
    fig = _time_figure(TITLE_ATTITUDE, series, units, events, ("Angle", channels))
    return _as_dict(fig)


def load_factors_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Axial and normal load factors in g."""
    channels = [("n_axial_g", "Axial", "g"), ("n_normal_g", "Normal", "g")]
    fig = _time_figure(TITLE_LOADS, series, units, events, ("Load factor", channels))
    return _as_dict(fig)


def mass_thrust_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Vehicle mass (t, left axis), thrust and drag (kN, right axis)."""
    fig = _time_figure(
        TITLE_MASS_THRUST,
        series,
        units,
        events,
        ("Mass", [("mass_kg", "Mass", "t")]),
        ("Force", [("thrust_N", "Thrust", "kN"), ("drag_N", "Drag", "kN")]),
    )
    return _as_dict(fig)


def orbital_elements_vs_time(
    series: Series, units: Units | None = None, events: Events | None = None
) -> FigureDict:
    """Osculating perigee/apogee altitude (km, left) and inclination (deg, right), from
    insertion on (``phases.insertion_time``): before it the osculating "orbit" of a vehicle
    still climbing has a perigee thousands of km below the surface, which only hides the
    orbit's scale."""
    fig = _time_figure(
        TITLE_ORBIT,
        series,
        units,
        events,
        (
            "Altitude",
            [
                ("perigee_alt_m", "Perigee altitude", "km"),
                ("apogee_alt_m", "Apogee altitude", "km"),
            ],
        ),
        ("Inclination", [("inc_deg", "Inclination", "deg")]),
        valid_from=insertion_time(series),
    )
    return _as_dict(fig)


_BUILDERS: tuple[tuple[str, Callable[..., FigureDict]], ...] = (
    (TITLE_ALT_VEL, altitude_velocity_vs_time),
    (TITLE_ALT_DOWNRANGE, altitude_vs_downrange),
    (TITLE_GROUND_TRACK, ground_track),
    (TITLE_Q, dynamic_pressure_vs_time),
    (TITLE_MACH, mach_vs_time),
    (TITLE_ATTITUDE, attitude_vs_time),
    (TITLE_LOADS, load_factors_vs_time),
    (TITLE_MASS_THRUST, mass_thrust_vs_time),
    (TITLE_ORBIT, orbital_elements_vs_time),
)


def dashboard_figures(
    series: Series,
    units: Units | None = None,
    events: Events | None = None,
    limits: Mapping[str, float] | None = None,
) -> list[tuple[str, FigureDict]]:
    """``(title, figure)`` for every builder above, in dashboard order.

    Figures for which none of the channels are present are left out.
    """
    from presentation.figures.sixdof import BUILDERS as SIXDOF

    figures: list[tuple[str, FigureDict]] = []
    for title, builder in _BUILDERS + SIXDOF:
        if builder is dynamic_pressure_vs_time:
            fig = builder(series, units, events, limits)
        else:
            fig = builder(series, units, events)
        if fig.get("data"):
            figures.append((title, fig))
    return figures
