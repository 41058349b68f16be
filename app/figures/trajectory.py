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

import copy
import functools
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import plotly.graph_objects as go

from app.figures import _style

Series = Mapping[str, Any]
Units = Mapping[str, str]
Events = Sequence[Mapping[str, Any]]
FigureDict = dict[str, Any]
# (channel key, legend label, preferred display unit)
Channel = tuple[str, str, str]

TITLE_ALT_VEL = "Altitude and velocity"
TITLE_ALT_DOWNRANGE = "Altitude vs downrange"
TITLE_GROUND_TRACK = "Ground track"
TITLE_Q = "Dynamic pressure and Q\u03b1"
TITLE_MACH = "Mach number"
TITLE_ATTITUDE = "Attitude and flight-path angles"
TITLE_LOADS = "Load factors"
TITLE_MASS_THRUST = "Mass, thrust and drag"
TITLE_ORBIT = "Osculating orbit"

_SCALE = {
    ("m", "km"): 1e-3,
    ("m/s", "km/s"): 1e-3,
    ("Pa", "kPa"): 1e-3,
    ("Pa*deg", "kPa*deg"): 1e-3,
    ("N", "kN"): 1e-3,
    ("kg", "t"): 1e-3,
    ("rad", "deg"): 180.0 / math.pi,
}
# Longest suffixes first so "_m_s" wins over "_s" and "_Pa_deg" over "_deg".
_SUFFIX_UNITS = (
    ("_Pa_deg", "Pa*deg"),
    ("_m_s", "m/s"),
    ("_deg", "deg"),
    ("_Pa", "Pa"),
    ("_kg", "kg"),
    ("_N", "N"),
    ("_m", "m"),
    ("_g", "g"),
    ("_s", "s"),
)


# --------------------------------------------------------------------------- data access


def _norm_unit(unit: str) -> str:
    return unit.strip().replace("\u00b7", "*").replace("\u22c5", "*").replace(" ", "*")


def _source_unit(key: str, units: Units | None) -> str:
    unit = (units or {}).get(key)
    if isinstance(unit, str) and unit.strip():
        return unit.strip()
    for suffix, inferred in _SUFFIX_UNITS:
        if key.endswith(suffix):
            return inferred
    return ""


def _convert(values: np.ndarray, src: str, dst: str) -> tuple[np.ndarray, str]:
    """Scale ``values`` from ``src`` to ``dst`` if known, else keep them in ``src``."""
    src_n, dst_n = _norm_unit(src), _norm_unit(dst)
    if src_n == dst_n:
        return values, dst
    factor = _SCALE.get((src_n, dst_n))
    if factor is None:
        return values, src
    return values * factor, dst


def _time(series: Series) -> np.ndarray:
    if "time_s" not in series:
        raise KeyError("series must contain a 'time_s' channel")
    t = np.asarray(series["time_s"], dtype=float)
    if t.ndim != 1:
        raise ValueError(f"'time_s' must be 1-D, got shape {t.shape}")
    return t


def _values(series: Series, key: str, n: int) -> np.ndarray | None:
    """Channel as a float array, or ``None`` when missing, non-numeric or all NaN."""
    if key not in series or series[key] is None:
        return None
    try:
        values = np.asarray(series[key], dtype=float)
    except (TypeError, ValueError):
        return None
    if values.shape != (n,):
        raise ValueError(f"channel {key!r} has shape {values.shape}, expected ({n},)")
    return values if np.isfinite(values).any() else None


def _scaled(
    series: Series, units: Units | None, channel: Channel, n: int
) -> tuple[str, np.ndarray, str] | None:
    key, label, display_unit = channel
    values = _values(series, key, n)
    if values is None:
        return None
    converted, unit = _convert(values, _source_unit(key, units), display_unit)
    return label, converted, unit


def _collect(
    series: Series, units: Units | None, channels: Sequence[Channel], n: int
) -> list[tuple[str, np.ndarray, str]]:
    found = (_scaled(series, units, channel, n) for channel in channels)
    return [item for item in found if item is not None]


def _units_text(items: Sequence[tuple[str, np.ndarray, str]]) -> str:
    return ", ".join(dict.fromkeys(unit for _, _, unit in items if unit))


def _time_span(t: np.ndarray) -> tuple[float, float]:
    finite = t[np.isfinite(t)]
    return (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)


def _event_points(
    t: np.ndarray, x: np.ndarray, y: np.ndarray, events: Events | None
) -> tuple[list[float], list[float], list[str], list[str]]:
    """Event positions on a parametric (x(t), y(t)) curve, by linear interpolation."""
    ok = np.isfinite(t) & np.isfinite(x) & np.isfinite(y)
    xs: list[float] = []
    ys: list[float] = []
    names: list[str] = []
    hover: list[str] = []
    if ok.sum() < 2:
        return xs, ys, names, hover
    tt, xx, yy = t[ok], x[ok], y[ok]
    for name, te in _style.clean_events(events):
        if tt[0] <= te <= tt[-1]:
            xs.append(float(np.interp(te, tt, xx)))
            ys.append(float(np.interp(te, tt, yy)))
            names.append(name)
            hover.append(f"{name} (t = {te:.2f} s)")
    return xs, ys, names, hover


def _export(value: Any) -> Any:
    """A JSON-ready copy: numpy arrays as plain lists (non-finite -> ``None``)."""
    if isinstance(value, dict):
        return {k: _export(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_export(v) for v in value]
    if isinstance(value, np.ndarray):
        return _style.plain_list(value) if value.dtype.kind in "fiu" else value.tolist()
    return value


@functools.cache
def _template(name: str) -> FigureDict:
    """The layout template ``name`` as exported by ``to_dict``, built once per process."""
    import plotly.io as pio

    return _export(pio.templates[name].to_plotly_json())


def _new_figure() -> go.Figure:
    """An empty figure without Plotly's default template: validating and copying a template
    into every figure took most of the build time. ``_as_dict`` puts the template back."""
    return go.Figure(layout={"template": {}})


def _untemplated(layout: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in layout.items() if k != "template"}


def _as_dict(fig: go.Figure) -> FigureDict:
    """``fig.to_dict()`` of a figure from ``_new_figure``, with the ``_style.TEMPLATE`` layout
    template and plain lists, without a deep copy of every sample: the traces carry their
    samples as numpy arrays (``_style.float_array``), exported once here."""
    layout = _export(fig._layout)
    layout["template"] = copy.deepcopy(_template(_style.TEMPLATE))
    return {"data": [_export(trace) for trace in fig._data], "layout": layout}


# --------------------------------------------------------------------------- generic builders


def _time_figure(
    title: str,
    series: Series,
    units: Units | None,
    events: Events | None,
    left: tuple[str, Sequence[Channel]],
    right: tuple[str, Sequence[Channel]] | None = None,
) -> go.Figure:
    """Channels against time on a left and an optional right y axis, events marked.

    If every left-axis channel is missing, the right-axis group moves to the left.
    """
    t = _time(series)
    (left_label, left_channels), (right_label, right_channels) = left, right or ("", ())
    left_items = _collect(series, units, left_channels, t.size)
    right_items = _collect(series, units, right_channels, t.size)
    if not left_items:
        left_label, left_items, right_items = right_label, right_items, []
    fig = _new_figure()
    for index, (name, y, unit) in enumerate(left_items):
        fig.add_trace(_style.line_trace(t, y, name, unit, index))
    for index, (name, y, unit) in enumerate(right_items, start=len(left_items)):
        fig.add_trace(_style.line_trace(t, y, name, unit, index, yaxis="y2"))
    layout = _style.base_layout(
        title,
        _style.axis_title("Time", _source_unit("time_s", units) or "s"),
        _style.axis_title(left_label, _units_text(left_items)),
    )
    layout["xaxis"]["hoverformat"] = ".2f"
    if right_items:
        layout["yaxis2"] = _style.secondary_yaxis(
            _style.axis_title(right_label, _units_text(right_items))
        )
    fig.update_layout(_untemplated(layout))
    if not fig.data:
        _style.annotate_no_data(fig)
    _style.mark_events(fig, events, *_time_span(t))
    return fig


def _path_figure(
    title: str,
    t: np.ndarray,
    xy: tuple[np.ndarray, np.ndarray] | None,
    axis_titles: tuple[str, str],
    events: Events | None,
    customdata: np.ndarray | None = None,
) -> go.Figure:
    """A spatial path y(x) with events as labelled markers.

    ``customdata`` rows must start with the time; it defaults to ``t`` alone.
    """
    fig = _new_figure()
    fig.update_layout(_untemplated(
        _style.base_layout(title, *axis_titles, hovermode=_style.HOVERMODE_SPATIAL)))
    if xy is None:
        _style.annotate_no_data(fig)
        return fig
    x, y = xy
    fig.add_trace(
        go.Scatter(
            x=_style.float_array(x),
            y=_style.float_array(y),
            customdata=_style.float_array(t[:, np.newaxis] if customdata is None else customdata),
            name="Trajectory",
            mode="lines",
            line={"color": _style.color(0), "width": 2},
            hovertemplate=(
                f"{axis_titles[0]}: %{{x:.4g}}<br>{axis_titles[1]}: %{{y:.4g}}"
                "<br>t = %{customdata[0]:.2f} s<extra></extra>"
            ),
        )
    )
    points = _event_points(t, x, y, events)
    if points[0]:
        fig.add_trace(_style.event_marker_trace(*points))
    return fig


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
    """Osculating perigee/apogee altitude (km, left) and inclination (deg, right)."""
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
    from app.figures.sixdof import BUILDERS as SIXDOF

    figures: list[tuple[str, FigureDict]] = []
    for title, builder in _BUILDERS + SIXDOF:
        if builder is dynamic_pressure_vs_time:
            fig = builder(series, units, events, limits)
        else:
            fig = builder(series, units, events)
        if fig.get("data"):
            figures.append((title, fig))
    return figures
