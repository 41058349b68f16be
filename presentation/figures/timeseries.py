"""The time-series figure machinery of the dashboards: channel access with unit conversion to
display units, events marked on time axes, and the generic time and path figure builders that
the public builders (``presentation.figures.trajectory``, ``presentation.figures.sixdof``) compose.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import plotly.graph_objects as go

from presentation.figures import _style, look, phases

Series = Mapping[str, Any]
Units = Mapping[str, str]
Events = Sequence[Mapping[str, Any]]
FigureDict = dict[str, Any]
# (channel key, legend label, preferred display unit)
Channel = tuple[str, str, str]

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
    ("_deg_s", "deg/s"),
    ("_frequency_hz", "Hz"),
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


def _new_figure() -> go.Figure:
    """An empty figure without Plotly's default template: validating and copying a template
    into every figure took most of the build time. ``_as_dict`` writes the template in
    (``look.inline_template``)."""
    return go.Figure(layout={"template": {}})


def _untemplated(layout: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in layout.items() if k != "template"}


def defer(fig: go.Figure, layout: Mapping[str, Any] | None = None,
          traces: Sequence[Mapping[str, Any]] = ()) -> None:
    """Layout entries (merged one level deep: ``xaxis`` keeps its title) and trace dicts that
    ``_as_dict`` adds to the exported figure. Plotly validates every property set through
    ``update_layout``, which cost more than the rest of a figure's build for the shapes and
    buttons of the phases; these are plain JSON, written as such."""
    pending = fig.__dict__.setdefault("_deferred", {"layout": [], "traces": []})
    if layout:
        pending["layout"].append(dict(layout))
    pending["traces"].extend(dict(tr) for tr in traces)


def _merge(layout: dict[str, Any], extra: Mapping[str, Any]) -> None:
    for key, value in extra.items():
        if isinstance(value, Mapping) and isinstance(layout.get(key), dict):
            layout[key].update(value)
        elif key == "shapes":
            layout[key] = [*layout.get(key, []), *value]
        else:
            layout[key] = value


def _as_dict(fig: go.Figure) -> FigureDict:
    """``fig.to_dict()`` of a figure from ``_new_figure``, with the ``_style.TEMPLATE`` layout
    template written in (``look.inline_template``) and plain lists, without a deep copy of every sample: the traces carry their
    samples as numpy arrays (``_style.float_array``), exported once here; then the entries
    of ``defer``."""
    layout = _export(fig._layout)
    data = [_export(trace) for trace in fig._data]
    pending = fig.__dict__.get("_deferred") or {"layout": [], "traces": []}
    for extra in pending["layout"]:
        _merge(layout, _export(extra))
    data += [_export(tr) for tr in pending["traces"]]
    return look.inline_template({"data": data, "layout": layout})


# --------------------------------------------------------------------------- generic builders


# Aerodynamic angles mean nothing where the air is too thin to act: they are not drawn where
# the dynamic pressure is below ``AERO_Q_MIN_PA`` (a vacuum coast showed 150 deg).
AERO_ANGLES = frozenset({"alpha_deg", "alpha_pitch_deg", "beta_deg"})
AERO_Q_MIN_PA = 1.0


def _masks(series: Series, keys: Sequence[str], valid_from: float | None, n: int
           ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, float]]]:
    """Channels of ``keys`` with the samples a figure must not draw set to NaN (aerodynamic
    angles below ``AERO_Q_MIN_PA``, everything before ``valid_from``), and the mask of each
    (``meta.mask`` of its trace: the dashboard applies it again to the samples of a zoom)."""
    q = _values(series, "q_Pa", n)
    t = _time(series)
    masked: dict[str, np.ndarray] = {}
    rules: dict[str, dict[str, float]] = {}
    for key in keys:
        values = _values(series, key, n)
        if values is None:
            continue
        rule: dict[str, float] = {}
        hide = np.zeros(n, dtype=bool)
        if key in AERO_ANGLES and q is not None:
            hide |= ~(q >= AERO_Q_MIN_PA)
            rule["q_min_Pa"] = AERO_Q_MIN_PA
        if valid_from is not None:
            hide |= ~(t >= valid_from)
            rule["from_s"] = valid_from
        if rule:
            masked[key] = np.where(hide, np.nan, values)
            rules[key] = rule
    return masked, rules


def _time_figure(
    title: str,
    series: Series,
    units: Units | None,
    events: Events | None,
    left: tuple[str, Sequence[Channel]],
    right: tuple[str, Sequence[Channel]] | None = None,
    valid_from: float | None = None,
) -> go.Figure:
    """Channels against time on a left and an optional right y axis, phases shaded.

    If every left-axis channel is missing, the right-axis group moves to the left. The figure
    opens on the powered ascent (``phases.ascent_window``, named in ``layout.meta.window`` for
    the page's range toolbar); with ``valid_from`` (s) it draws nothing before that time and
    opens there instead.
    """
    t = _time(series)
    (left_label, left_channels), (right_label, right_channels) = left, right or ("", ())
    keys = [c[0] for c in (*left_channels, *right_channels)]
    masked, rules = _masks(series, keys, valid_from, t.size)
    view = {**series, **masked} if masked else series
    left_items = _collect(view, units, left_channels, t.size)
    right_items = _collect(view, units, right_channels, t.size)
    left_keys = [c[0] for c in left_channels if _values(view, c[0], t.size) is not None]
    right_keys = [c[0] for c in right_channels if _values(view, c[0], t.size) is not None]
    if not left_items:
        left_label, left_items, right_items = right_label, right_items, []
        left_keys, right_keys = right_keys, []
    fig = _new_figure()
    for index, (name, y, unit) in enumerate(left_items):
        fig.add_trace(_style.line_trace(t, y, name, unit, index, mask=rules.get(left_keys[index])))
    for index, (name, y, unit) in enumerate(right_items, start=len(left_items)):
        fig.add_trace(_style.line_trace(t, y, name, unit, index, yaxis="y2",
                                        mask=rules.get(right_keys[index - len(left_items)])))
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
        layout["margin"]["r"] = _style.MARGIN_RIGHT_SECONDARY
    fig.update_layout(_untemplated(layout))
    if not fig.data:
        _style.annotate_no_data(fig)
    t_min, t_max = _time_span(t)
    if valid_from is not None and t_min < valid_from < t_max:
        defer(fig, {"xaxis": {"range": [valid_from, t_max], "autorange": False}})
        t_min = valid_from
    elif (window := phases.ascent_window(series, t_min, t_max)) is not None:
        defer(fig, phases.open_on(window))
    _style.fit_legend(fig)
    marks = phases.phase_marks(events, t_min, t_max) if fig.data else None
    if marks is not None:  # a figure without data stays empty: the dashboard leaves it out
        defer(fig, *marks)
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
    _style.fit_legend(fig)
    return fig
