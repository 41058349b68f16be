"""Tests for the pure Plotly figure builders in presentation.figures."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import plotly.graph_objects as go
import plotly.io as pio
import pytest

from presentation import figures
from presentation.figures import timeseries, trajectory

G0 = 9.80665

TIME_BUILDERS = [
    figures.altitude_velocity_vs_time,
    figures.dynamic_pressure_vs_time,
    figures.mass_thrust_vs_time,
    figures.attitude_vs_time,
    figures.load_factors_vs_time,
    figures.mach_vs_time,
    figures.orbital_elements_vs_time,
]
SPATIAL_BUILDERS = [figures.altitude_vs_downrange, figures.ground_track]
ALL_BUILDERS = TIME_BUILDERS + SPATIAL_BUILDERS


def make_series(n: int = 200, duration: float = 500.0) -> tuple[dict, dict, list[dict]]:
    """Synthetic two-stage ascent from Kourou: (series, units, events), SI units."""
    t = np.linspace(0.0, duration, n)
    x = t / duration
    alt = 200e3 * np.tanh((t / 210.0) ** 1.7)
    speed_e = 7400.0 * x**1.8 + 1.0
    speed_i = speed_e + 420.0
    fpa = 90.0 - 88.0 * np.sqrt(x)
    ground_speed = speed_e * np.cos(np.radians(fpa))
    downrange = np.concatenate(
        [[0.0], np.cumsum(0.5 * (ground_speed[1:] + ground_speed[:-1]) * np.diff(t))]
    )
    rho = 1.225 * np.exp(-alt / 7200.0)
    q = 0.5 * rho * speed_e**2
    alpha = 0.2 + 2.0 * np.exp(-(((t - 60.0) / 20.0) ** 2))
    stage1 = t <= 155.0
    stage2 = (t >= 162.0) & (t <= 490.0)
    mass = np.where(
        stage1, 300e3 - 210e3 * t / 155.0, 60e3 - 45e3 * np.clip((t - 162.0) / 328.0, 0, 1)
    )
    thrust = np.where(stage1, 4.5e6, np.where(stage2, 1.0e6, 0.0))
    drag = 0.3 * 10.0 * q
    sound = np.interp(alt, [0.0, 11e3, 1e6], [340.0, 295.0, 295.0])
    series = {
        "time_s": t,
        "phase_index": np.select([stage1, t < 162.0, stage2], [0, 1, 2], 3).astype(float),
        "alt_m": alt,
        "lat_deg": 5.24 + 0.2 * downrange / 111e3,
        "lon_deg": -52.77 + 0.95 * downrange / 111e3,
        "downrange_m": downrange,
        "speed_I_m_s": speed_i,
        "speed_E_m_s": speed_e,
        "flight_path_angle_deg": fpa,
        "heading_deg": np.full(n, 90.0),
        "mach": speed_e / sound,
        "q_Pa": q,
        "alpha_deg": alpha,
        "qalpha_Pa_deg": q * alpha,
        "n_axial_g": (thrust - drag) / mass / G0,
        "n_normal_g": 1e-5 * q * alpha / G0,
        "mass_kg": mass,
        "thrust_N": thrust,
        "drag_N": drag,
        "pitch_deg": fpa + alpha,
        "yaw_deg": 0.5 * np.sin(t / 80.0),
        "perigee_alt_m": -6371e3 + 6571e3 * x**3,
        "apogee_alt_m": alt + 60e3 * x,
        "inc_deg": 5.24 + 0.8 * x,
    }
    units = {key: timeseries._source_unit(key, None) for key in series}
    units["mach"] = "-"
    units["phase_index"] = ""
    return series, units, ascent_events(float(t[np.argmax(q)]))


def ascent_events(t_max_q: float) -> list[dict]:
    """Event list matching :func:`make_series`."""
    return [
        {"name": "Liftoff", "time_s": 0.0},
        {"name": "Max Q", "time_s": t_max_q},
        {"name": "MECO", "time_s": 155.0},
        {"name": "Stage separation", "time_s": 158.0},
        {"name": "Stage 2 ignition", "time_s": 162.0},
        {"name": "Fairing jettison", "time_s": 200.0},
        {"name": "SECO", "time_s": 490.0},
    ]


@pytest.fixture()
def data() -> tuple[dict, dict, list[dict]]:
    return make_series()


def _dotted_lines(fig: dict) -> list[dict]:
    shapes = fig["layout"].get("shapes", [])
    return [s for s in shapes if s.get("line", {}).get("dash") == "dot"]


def _dashed_lines(fig: dict) -> list[dict]:
    shapes = fig["layout"].get("shapes", [])
    return [s for s in shapes if s.get("line", {}).get("dash") == "dash"]


@pytest.mark.parametrize("builder", ALL_BUILDERS, ids=lambda b: b.__name__)
def test_every_builder_has_traces_with_points(builder, data):
    series, units, events = data
    fig = builder(series, units, events)
    assert isinstance(fig, dict) and fig["data"]
    for trace in fig["data"]:
        y = np.asarray(trace["y"], dtype=float)
        assert len(trace["x"]) == y.size > 0
        assert np.isfinite(y).any()
    go.Figure(fig)  # the dict is a valid figure
    json.dumps(fig, allow_nan=False)  # and strict JSON for the REST API


def _names(fig: dict) -> list[str]:
    """Names of the data traces (not the hover trace of the phases)."""
    return [tr["name"] for tr in fig["data"] if tr["name"] != "Phase"]


@pytest.mark.parametrize("builder", TIME_BUILDERS, ids=lambda b: b.__name__)
def test_events_and_phases_marked_on_every_time_plot(builder, data):
    """Each event inside the plotted span is a dotted line; the stretches between events are
    shaded bands, named by the hover trace; no piled vertical labels any more."""
    series, units, events = data
    fig = builder(series, units, events)
    t_min = max(fig["layout"]["xaxis"].get("range", [0.0])[0], 0.0)
    inside = sorted(e["time_s"] for e in events if t_min < e["time_s"] < 500.0)
    lines = _dotted_lines(fig)
    assert sorted(s["x0"] for s in lines) == pytest.approx(inside)
    assert all(s["yref"] == "paper" and s["x0"] == s["x1"] for s in lines)
    bands = [s for s in fig["layout"]["shapes"] if s["type"] == "rect"]
    assert len(bands) == len(inside) + 1
    assert not [a for a in fig["layout"].get("annotations", []) if a.get("textangle") == -90]
    hover = next(tr for tr in fig["data"] if tr["name"] == "Phase")
    assert hover["showlegend"] is False and hover["line"]["width"] == 0


def test_phase_names_on_hover(data):
    """A phase ending in "end of X" is X; others are named by the events that bound them."""
    series, units, _ = data
    events = [{"name": "lift-off", "time_s": 0.0}, {"name": "end of gravity turn", "time_s": 150.0},
              {"name": "stage 2 separation", "time_s": 400.0}]
    fig = figures.mach_vs_time(series, units, events)
    hover = next(tr for tr in fig["data"] if tr["name"] == "Phase")
    x, text = np.asarray(hover["x"]), hover["text"]
    assert text[int(np.searchsorted(x, 100.0))].startswith("phase: gravity turn (0.0 to 150.0 s)")
    assert text[int(np.searchsorted(x, 300.0))].startswith(
        "phase: end of gravity turn to stage 2 separation")
    assert text[-1].startswith("phase: after stage 2 separation")


@pytest.mark.parametrize("builder", TIME_BUILDERS, ids=lambda b: b.__name__)
def test_time_plot_style(builder, data):
    series, units, events = data
    exported = builder(series, units, events)
    assert "template" not in exported["layout"]  # written into the layout (presentation/figures/look.py)
    fig = go.Figure(exported)
    assert fig.layout.hovermode == "x unified"
    white = pio.templates["plotly_white"].layout
    assert fig.layout.plot_bgcolor == white.plot_bgcolor
    assert fig.layout.xaxis.gridcolor == white.xaxis.gridcolor
    assert fig.layout.yaxis.title.standoff == white.yaxis.title.standoff
    assert fig.layout.xaxis.title.text == "Time [s]"
    assert "[" in fig.layout.yaxis.title.text


@pytest.mark.parametrize("builder", SPATIAL_BUILDERS, ids=lambda b: b.__name__)
def test_spatial_plots_mark_events_as_labelled_markers(builder, data):
    series, units, events = data
    fig = builder(series, units, events)
    markers = [tr for tr in fig["data"] if tr["name"] == "Events"]
    assert len(markers) == 1
    assert list(markers[0]["text"]) == [e["name"] for e in events]
    assert not _dotted_lines(fig)


def test_unit_conversion_and_axis_titles(data):
    series, units, events = data
    fig = figures.altitude_velocity_vs_time(series, units, events)
    by_name = {tr["name"]: tr for tr in fig["data"]}
    assert np.max(by_name["Altitude"]["y"]) == pytest.approx(series["alt_m"].max() / 1e3)
    assert np.max(by_name["Inertial speed"]["y"]) == pytest.approx(
        series["speed_I_m_s"].max() / 1e3
    )
    assert by_name["Inertial speed"]["yaxis"] == "y2"
    assert fig["layout"]["yaxis"]["title"]["text"] == "Altitude [km]"
    assert fig["layout"]["yaxis2"]["title"]["text"] == "Speed [km/s]"
    mass = figures.mass_thrust_vs_time(series, units, events)
    assert mass["layout"]["yaxis"]["title"]["text"] == "Mass [t]"
    assert mass["layout"]["yaxis2"]["title"]["text"] == "Force [kN]"


def test_already_converted_and_unknown_units_are_respected(data):
    series, _, events = data
    km_series = {"time_s": series["time_s"], "alt_m": series["alt_m"] / 1e3}
    fig = figures.altitude_velocity_vs_time(km_series, {"alt_m": "km"}, events)
    assert np.max(fig["data"][0]["y"]) == pytest.approx(200.0, rel=0.05)
    fig = figures.altitude_velocity_vs_time(km_series, {"alt_m": "furlong"}, events)
    assert np.max(fig["data"][0]["y"]) == pytest.approx(km_series["alt_m"].max())
    assert fig["layout"]["yaxis"]["title"]["text"] == "Altitude [furlong]"


def test_missing_channels_are_skipped(data):
    series, units, events = data
    partial = {k: series[k] for k in ("time_s", "alt_m", "q_Pa")}
    fig = figures.altitude_velocity_vs_time(partial, units, events)
    assert _names(fig) == ["Altitude"]
    assert "yaxis2" not in fig["layout"] or not fig["layout"]["yaxis2"].get("overlaying")
    fig = figures.dynamic_pressure_vs_time(partial, units, events, {"max_qalpha_Pa_deg": 2e5})
    assert _names(fig) == ["Dynamic pressure q"]
    assert not _dashed_lines(fig)  # no Q-alpha channel, so no Q-alpha limit
    for builder in ALL_BUILDERS:
        builder(partial, units, events)
    titles = [title for title, _ in figures.dashboard_figures(partial, units, events)]
    assert titles == [trajectory.TITLE_ALT_VEL, trajectory.TITLE_Q]


def test_right_axis_group_moves_left_when_left_is_missing(data):
    series, units, events = data
    only_speed = {k: series[k] for k in ("time_s", "speed_E_m_s")}
    fig = figures.altitude_velocity_vs_time(only_speed, units, events)
    assert fig["data"][0]["yaxis"] in (None, "y")
    assert fig["layout"]["yaxis"]["title"]["text"] == "Speed [km/s]"


def test_time_only_series_gives_empty_figures_without_error(data):
    series, units, events = data
    bare = {"time_s": series["time_s"], "alt_m": None, "mach": np.full(200, np.nan)}
    for builder in ALL_BUILDERS:
        fig = builder(bare, units, events)
        assert fig["data"] == []
        assert any("No data" in a.get("text", "") for a in fig["layout"]["annotations"])
    assert figures.dashboard_figures(bare, units, events) == []


def test_invalid_series_raise_clear_errors(data):
    series, units, events = data
    with pytest.raises(KeyError, match="time_s"):
        figures.mach_vs_time({"mach": series["mach"]}, units, events)
    with pytest.raises(ValueError, match="mach"):
        figures.mach_vs_time({"time_s": series["time_s"], "mach": [1.0, 2.0]}, units, events)


def test_limits_drawn_as_dashed_lines_on_matching_axes(data):
    series, units, events = data
    limits = {"max_q_Pa": 45e3, "max_qalpha_Pa_deg": 150e3}
    fig = figures.dynamic_pressure_vs_time(series, units, events, limits)
    dashed = {s["yref"]: s["y0"] for s in _dashed_lines(fig)}
    assert dashed == {"y": pytest.approx(45.0), "y2": pytest.approx(150.0)}
    assert fig["layout"]["yaxis"]["title"]["text"] == "Dynamic pressure [kPa]"
    assert not _dashed_lines(figures.dynamic_pressure_vs_time(series, units, events))
    via_dashboard = dict(figures.dashboard_figures(series, units, events, limits))
    assert len(_dashed_lines(via_dashboard[trajectory.TITLE_Q])) == 2


def test_bad_and_out_of_range_events_are_ignored(data):
    series, units, _ = data
    events = [
        {"name": "ok", "time_s": 10.0},
        {"name": "late", "time_s": 1e6},
        {"name": "nan", "time_s": float("nan")},
        {"name": "no time"},
        {"name": "bad", "time_s": "soon"},
    ]
    fig = figures.mach_vs_time(series, units, events)
    assert [s["x0"] for s in _dotted_lines(fig)] == [10.0]
    assert figures.mach_vs_time(series, units, None)["data"]


def test_event_names_are_escaped(data):
    series, units, _ = data
    events = [{"name": "<b>sep</b> & go", "time_s": 100.0}]
    fig = figures.mach_vs_time(series, units, events)
    hover = next(tr for tr in fig["data"] if tr["name"] == "Phase")
    assert any("&lt;b&gt;sep&lt;/b&gt; &amp; go" in text for text in hover["text"])
    assert not any("<b>" in text for text in hover["text"])


def test_ground_track_is_offline_scatter_and_unwraps_antimeridian(data):
    series, units, events = data
    fig = figures.ground_track(series, units, events)
    assert all(tr["type"] == "scatter" for tr in fig["data"])
    assert fig["layout"]["yaxis"]["scaleanchor"] == "x"
    crossing = dict(series, lon_deg=(np.linspace(170.0, 200.0, 200) + 180.0) % 360.0 - 180.0)
    assert np.max(np.abs(np.diff(crossing["lon_deg"]))) > 300.0  # raw data jumps at 180
    fig = figures.ground_track(crossing, units, events)
    track = next(tr for tr in fig["data"] if tr["name"] == "Trajectory")
    assert np.max(np.abs(np.diff(track["x"]))) < 1.0
    wrapped = np.asarray(track["customdata"])[:, 1]
    assert wrapped.min() >= -180.0 and wrapped.max() < 180.0


def test_builders_are_pure_and_accept_lists_and_dataframes(data):
    series, units, events = data
    before = copy.deepcopy((series, units, events))
    first = pio.to_json(figures.attitude_vs_time(series, units, events))
    second = pio.to_json(figures.attitude_vs_time(series, units, events))
    assert first == second
    assert all(np.array_equal(series[k], before[0][k]) for k in series)
    assert (units, events) == before[1:]
    as_lists = {k: v.tolist() for k, v in series.items()}
    assert pio.to_json(figures.attitude_vs_time(as_lists, units, events)) == first
    frame = pd.DataFrame(series)
    assert len(figures.dashboard_figures(frame, units, events)) == len(trajectory._BUILDERS)


def test_dashboard_figures_lists_every_figure_with_its_title(data):
    series, units, events = data
    result = figures.dashboard_figures(series, units, events)
    assert [title for title, _ in result] == [title for title, _ in trajectory._BUILDERS]
    for title, fig in result:
        assert fig["layout"]["title"]["text"] == title
