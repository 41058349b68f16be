"""Figures an engineer reads: no line across missing data, the powered ascent first, aerodynamic
angles only where there is air, orbits from insertion, legends clear of titles.

The flights here are built by hand so that the reference (where the gap is, when the last
burnout is, where q is below 1 Pa) is known independently of the builders.
"""

from __future__ import annotations

import numpy as np
import pytest

from presentation import figures
from presentation.figures import gaps, phases
from presentation.figures.web import web_figures


def flight(coast_rows: bool = True) -> dict[str, np.ndarray]:
    """Burn 0-400 s at 1 s steps, coast to 3000 s at 10 s steps (none if not ``coast_rows``),
    burn 3000-3100 s, coast to 3200 s. q falls below 1 Pa above about 140 km."""
    burn1 = np.arange(0.0, 400.0, 1.0)
    coast = np.arange(400.0, 3000.0, 10.0) if coast_rows else np.array([400.0])
    burn2 = np.arange(3000.0, 3100.0, 1.0)
    coast2 = np.arange(3100.0, 3201.0, 10.0)
    t = np.concatenate([burn1, coast, burn2, coast2])
    thrust = np.where((t < 400.0) | ((t >= 3000.0) & (t < 3100.0)), 1e5, 0.0)
    alt = np.minimum(500e3, 1.5 * t ** 2)
    q = 40e3 * np.exp(-alt / 7000.0) * np.minimum(1.0, t / 60.0)
    perigee = np.where(t < 399.0, -6000e3 + 15e3 * t, 200e3)  # 200 km from burnout on
    return {"time_s": t, "thrust_N": thrust, "alt_m": alt, "q_Pa": q,
            "alpha_deg": np.full(t.size, 150.0), "n_axial_g": thrust / 2e4,
            "perigee_alt_m": perigee, "apogee_alt_m": perigee + 300e3,
            "inc_deg": np.full(t.size, 97.0), "mass_kg": 1e4 - t,
            "lat_deg": 5.0 + t / 1e3, "lon_deg": -52.0 + t / 1e2, "downrange_m": 2e3 * t}


EVENTS = [{"name": "lift-off", "time_s": 0.0}, {"name": "end of ascent", "time_s": 399.0},
          {"name": "end of coast", "time_s": 3000.0}, {"name": "end of circularization",
                                                       "time_s": 3099.0}]


def _segments(trace: dict) -> list[tuple[float, float]]:
    """(x_a, x_b) of every drawn line segment: consecutive points with both x and y set."""
    x, y = trace["x"], trace["y"]
    return [(x[i], x[i + 1]) for i in range(len(x) - 1)
            if None not in (x[i], y[i], x[i + 1], y[i + 1])]


def test_regular_coast_steps_are_no_gap_and_missing_rows_are():
    """1 s burn steps and 10 s coast steps are the output steps; a coast without rows
    (400 to 3000 s) is one gap."""
    assert gaps.gaps(flight()["time_s"]) == []
    assert gaps.gaps(flight(coast_rows=False)["time_s"]) == [(400.0, 3000.0)]


@pytest.mark.parametrize("builder", [figures.load_factors_vs_time, figures.ground_track,
                                     figures.altitude_vs_downrange, figures.mass_thrust_vs_time])
def test_no_line_across_a_gap(builder):
    """The 5 g to 0 g ramp and the straight ground track across a coast without rows."""
    series = gaps.break_gaps(flight(coast_rows=False))
    fig = builder(series, {}, EVENTS)
    time_of = {round(float(x), 6): float(t) for x, t in zip(
        fig["data"][0]["x"], series["time_s"], strict=False) if x is not None}
    for trace in fig["data"]:
        if trace["name"] in ("Phase", "Events"):
            continue
        for a, b in _segments(trace):
            ta, tb = (time_of.get(round(float(v), 6), v) for v in (a, b))
            assert not (ta <= 400.0 and tb >= 3000.0), (trace["name"], a, b)


def test_breaks_survive_downsampling_and_web_tags():
    """The dashboard downsamples; the break found on the full-rate series stays, and the
    traces keep their channel tags for a zoom."""
    raw = flight(coast_rows=False)
    spans = gaps.gaps(raw["time_s"])
    keep = np.unique(np.r_[0, np.arange(0, raw["time_s"].size, 7), raw["time_s"].size - 1])
    thin = gaps.insert_breaks({k: v[keep] for k, v in raw.items()}, spans)
    assert np.isnan(thin["alt_m"]).sum() == 1
    assert gaps.insert_breaks(thin, spans)["time_s"].size == thin["time_s"].size  # idempotent
    loads = dict(web_figures(thin, {}, EVENTS))["Load factors"]
    axial = next(tr for tr in loads["data"] if tr["name"] == "Axial")
    assert axial["meta"]["channel"] == "n_axial_g"
    assert not [s for s in _segments(axial) if s[0] <= 400.0 and s[1] >= 3000.0]


def test_opens_on_the_powered_ascent_named_for_the_page_toolbar():
    """The ascent burn ends at 399 s, followed by a 2,600 s coast: the window is lift-off to
    399 s plus 10 %; the circularization burn at 3000 s is not the ascent. The figure names
    it in ``layout.meta.window`` for the page's one range toolbar and has no buttons of its
    own."""
    fig = figures.altitude_velocity_vs_time(flight(), {}, EVENTS)
    assert fig["layout"]["xaxis"]["range"] == pytest.approx([0.0, 399.0 * 1.1])
    assert fig["layout"]["meta"]["window"] == pytest.approx([0.0, 399.0 * 1.1])
    assert "updatemenus" not in fig["layout"]
    short = {k: v[:300] for k, v in flight().items()}  # all burning: the whole run
    layout = figures.altitude_velocity_vs_time(short, {}, EVENTS)["layout"]
    assert "range" not in layout["xaxis"] and "window" not in (layout.get("meta") or {})


def test_report_has_one_range_toolbar_for_the_windowed_figures():
    """report.html switches every windowed figure with one toolbar (an inline script, no
    network), and draws no Plotly buttons; a report without a window has no toolbar."""
    from presentation.report import render_report

    page = render_report("t", flight(), {}, EVENTS, {})
    body = page.split("</head>")[1]  # the head holds plotly.js itself
    assert body.count('id="range-toolbar"') == 1 and "updatemenus" not in body
    assert body.count('"window":') >= 5  # the ascent's time figures carry their window
    assert 'Plotly.relayout(div, whole ? {"xaxis.autorange": true}' in page
    short = render_report("t", {k: v[:300] for k, v in flight().items()}, {}, EVENTS, {})
    assert 'id="range-toolbar"' not in short


def test_aero_angles_hidden_where_q_below_1_pa():
    """alpha is 150 deg in the synthetic coast; it must not be drawn where q < 1 Pa."""
    series = flight()
    fig = figures.attitude_vs_time(series, {}, EVENTS)
    alpha = next(tr for tr in fig["data"] if tr["name"].startswith("Angle of attack"))
    shown = np.array([v is not None for v in alpha["y"]])
    assert shown.any()
    assert np.array_equal(shown, series["q_Pa"] >= 1.0)
    assert alpha["meta"]["mask"] == {"q_min_Pa": 1.0}


def test_orbit_starts_at_insertion():
    """Perigee is -6,000 km while climbing; the orbit plot starts at the end of the ascent."""
    series = flight()
    fig = figures.orbital_elements_vs_time(series, {}, EVENTS)
    perigee = next(tr for tr in fig["data"] if tr["name"] == "Perigee altitude")
    y = np.array([np.nan if v is None else v for v in perigee["y"]])
    assert np.nanmin(y) == pytest.approx(200.0)  # km: no -6,000
    assert fig["layout"]["xaxis"]["range"][0] == pytest.approx(399.0)
    assert phases.insertion_time(series) == pytest.approx(399.0)


def test_legend_below_the_plot_and_right_axis_ticks_its_own():
    """A legend of many entries wraps onto rows: it sits at the figure's bottom, with room
    made for its rows, never over the title; the right axis is not synced to the left."""
    fig = figures.mass_thrust_vs_time(flight(), {}, EVENTS)
    legend = fig["layout"]["legend"]
    assert (legend["yref"], legend["y"], legend["yanchor"]) == ("container", 0.0, "bottom")
    assert fig["layout"]["margin"]["b"] > 55 and fig["layout"]["height"] > 430
    assert fig["layout"]["yaxis2"]["tickmode"] == "auto"


def test_no_ellipse_across_clusters():
    """Two clusters 8 sigma apart: one ellipse over both would be centred in the empty space
    between them. Each cluster gets its own, centred on its own mean; one cluster gets one."""
    from presentation.figures.montecarlo import injection_ellipses

    rng = np.random.default_rng(3)
    per = np.r_[rng.normal(495e3, 1e3, 30), rng.normal(503e3, 1e3, 20)]
    apo = np.r_[rng.normal(520e3, 2e3, 30), rng.normal(536e3, 2e3, 20)]
    table = {"sample": list(range(50)), "status": ["completed"] * 50,
             "injection.perigee_alt_m": per, "injection.apogee_alt_m": apo}
    fig = injection_ellipses(table, {"injection.perigee_alt_m": "m",
                                     "injection.apogee_alt_m": "m"})
    one_sigma = [tr for tr in fig["data"] if tr["name"] == "1\u03c3"]
    centres = sorted(float(np.mean(tr["x"])) for tr in one_sigma)
    assert centres == pytest.approx([per[:30].mean() / 1e3, per[30:].mean() / 1e3], abs=0.3)
    assert "2 clusters" in fig["layout"]["annotations"][0]["text"]
    single = {**table, "injection.perigee_alt_m": per[:30], "injection.apogee_alt_m": apo[:30],
              "sample": list(range(30)), "status": ["completed"] * 30}
    fig = injection_ellipses(single, {})
    assert len([tr for tr in fig["data"] if tr["name"] == "1\u03c3"]) == 1


def test_montecarlo_requirements_are_an_html_table_with_full_expressions():
    from presentation.report_montecarlo import requirements_html

    expression = "abs(injection.inclination_deg - 97.4) < 0.1 and more words to see it whole"
    out = requirements_html([{"name": "inc", "expression": expression, "required": 0.99,
                              "probability": 0.975, "interval_95": [0.87, 0.996],
                              "verdict": "not met", "worst_sample": 7, "worst_margin": -0.02,
                              "unit": "deg"}])
    assert f"<code>{expression.replace('<', '&lt;')}</code>" in out
    for text in ("99.00 %", "97.50 %", "87.00 % \u2013 99.60 %", "not met", "-0.02 deg"):
        assert text in out, text


def test_no_orbit_plot_without_an_orbit():
    """A run that ends climbing (perigee still below ground, thrust on) has no orbit to show:
    the dashboard leaves the osculating-orbit figure out rather than draw -6,000 km."""
    series = {k: v[:300] for k, v in flight().items()}
    titles = [title for title, _ in figures.dashboard_figures(series, {}, EVENTS)]
    assert "Osculating orbit" not in titles and "Altitude and velocity" in titles


def test_histogram_ticks_at_the_digits_of_the_span():
    """Perigee altitudes 495-505 km whose bin edges carry floating-point residue: the axis
    labels print whole km ("495", not "495.000000002"); an inclination spread over 0.02 deg
    gets three decimals."""
    from presentation.figures.montecarlo import histograms

    rng = np.random.default_rng(5)
    table = {"sample": list(range(40)), "status": ["completed"] * 40,
             "injection.perigee_alt_m": 495e3 + 10e3 * rng.random(40) + 2e-6,
             "injection.inclination_deg": 97.39 + 0.02 * rng.random(40)}
    fig = histograms(table, {"injection.perigee_alt_m": "m", "injection.inclination_deg": "deg"},
                     ["injection.perigee_alt_m", "injection.inclination_deg"])
    fmt = fig["layout"]["xaxis"]["tickformat"]
    assert format(495.000000002, fmt[1:]) == "495"
    assert format(97.405, fig["layout"]["xaxis2"]["tickformat"][1:]) == "97.405"


def test_margins_figure_says_stable_and_rings_the_points_below_the_requirement():
    """A loop at 28 deg of phase margin is stable but below the 30 deg line: the figure says
    both, rings that point, and both axes tick on round steps covering data and lines."""
    from presentation.figures.linearization import margins_verdict, margins_vs_time, short_of

    def point(t, pm, gm=(-12.0, 9.0)):
        return {"time_s": t, "stable": True,
                "axes": {"pitch": {"gain_margin_db": list(gm), "phase_margin_deg": pm}}}

    summary = {"points": [point(10.0, 45.0), point(50.0, 28.0), point(90.0, 41.3, (-4.0, 9.0))]}
    assert [short_of(p) for p in summary["points"]] == [[], ["phase margin"], ["gain margin"]]
    assert margins_verdict(summary) == ("stable at all 3 points; below the margin requirement "
                                        "at t = 50, 90 s")
    fig = margins_vs_time(summary)
    assert "stable at all 3 points" in fig["layout"]["title"]["text"]
    ringed = next(tr for tr in fig["data"] if tr["name"].startswith("below"))
    assert list(ringed["x"]) == [50.0] and list(ringed["y"]) == [28.0]
    for name, shown in (("yaxis", [-12.0, 9.0, -6.0, 6.0]), ("yaxis2", [28.0, 45.0, 30.0])):
        axis = fig["layout"][name]
        step = axis["dtick"]
        assert axis["tickmode"] == "linear" and step in (1, 2, 2.5, 5, 10, 20, 25, 50)
        lo, hi = axis["range"]
        assert lo <= min(shown) and hi >= max(shown)
        assert abs(lo / step - round(lo / step)) < 1e-9
