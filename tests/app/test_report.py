"""Tests for the self-contained HTML report in presentation.report."""

from __future__ import annotations

import re

import pytest
from plotly.offline import get_plotlyjs
from test_figures import make_series  # sibling module; tests/app is on sys.path

from presentation.figures import dashboard_figures
from presentation.report import render_report, write_report

EVIL = "<script>alert('x')</script>"


@pytest.fixture(scope="module")
def inputs():
    series, units, events = make_series()
    summary = {
        "scenario": "Kourou SSO demo",
        "engine_version": "0.1.0",
        "injection": {
            "perigee_alt_m": 198_500.0,
            "apogee_alt_m": 251_250.0,
            "inclination_deg": 6.04,
            "time_s": 490.0,
            "speed_I_m_s": 7790.5,
        },
        "max_q": {"value_Pa": 38_123.0, "time_s": 72.4},
        "max_qalpha": {"value_Pa_deg": 91_500.0, "time_s": 60.3},
        "max_axial_load_g": 4.567,
        "events": events,
        "limits": {"max_q_Pa": 45e3, "max_qalpha_Pa_deg": 150e3},
        "status": "nominal",
    }
    return series, units, events, summary


@pytest.fixture(scope="module")
def page(inputs):
    series, units, events, summary = inputs
    return render_report("Ascent report", series, units, events, summary)


def test_report_is_self_contained(page):
    assert not re.search(r"<script[^>]*\bsrc\s*=", page, re.IGNORECASE)
    assert not re.search(r"<link[^>]*\bhref\s*=\s*[\"']?https?:", page, re.IGNORECASE)
    assert "Plotly" in page and len(page) > 1_000_000
    plotlyjs = get_plotlyjs()
    assert page.count(plotlyjs) == 1  # plotly.js embedded inline exactly once
    # plotly.js itself only holds unused defaults such as the geo topojson URL;
    # everything we generate around it must reference nothing external.
    ours = page.replace(plotlyjs, "")
    assert "http://" not in ours and "https://" not in ours


def test_report_contains_every_dashboard_figure(inputs, page):
    series, units, events, summary = inputs
    figures = dashboard_figures(series, units, events, summary["limits"])
    assert len(figures) == 9
    for i in range(len(figures)):
        assert f'id="fig-{i}-plot"' in page
        assert f'href="#fig-{i}"' in page
    assert page.count("Plotly.newPlot(") == len(figures)


def test_summary_and_events_tables(page, inputs):
    events = inputs[2]
    for text in (
        "198.50 km",
        "251.25 km",
        "6.040 deg",
        "490.0 s",
        "38.12 kPa at t = 72.4 s",
        "91.50 kPa\u00b7deg at t = 60.3 s",
        "4.57 g",
        "Injection speed_I_m_s",
        "nominal",
        "Kourou SSO demo",
        "Engine 0.1.0",
        "Generated ",
    ):
        assert text in page, text
    for event in events:
        assert f'<td>{event["name"]}</td><td class="num">{event["time_s"]:.2f}</td>' in page


def test_user_text_is_escaped(inputs):
    series, units, _, summary = inputs
    events = [{"name": EVIL, "time_s": 12.0}]
    hostile = dict(summary, scenario=EVIL, engine_version=EVIL, events=events)
    page = render_report(EVIL, series, units, events, hostile, [(EVIL, EVIL)])
    assert EVIL not in page
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt;" in page
    assert "</script>alert" not in page


def test_missing_summary_fields_and_channels(inputs):
    series = {k: inputs[0][k] for k in ("time_s", "alt_m")}
    page = render_report("Bare", series, {}, [], {})
    assert '<td>Max dynamic pressure</td><td class="num">\u2014</td>' in page
    assert page.count("Plotly.newPlot(") == 1
    assert "Engine" not in page.split("<main>", 1)[1]
    empty = render_report("Nothing", {"time_s": [0.0, 1.0]}, {}, None, {})
    assert "No plottable channels" in empty


def test_events_default_to_summary_events(inputs):
    series, units, events, summary = inputs
    page = render_report("r", series, units, None, summary)
    assert "<td>Stage separation</td>" in page


def test_extra_sections_and_write_report(tmp_path, inputs):
    series, units, events, summary = inputs
    target = write_report(
        tmp_path / "r.html", "R", series, units, events, summary, [("Notes", "a < b\nline 2")]
    )
    text = target.read_text(encoding="utf-8")
    assert target.name == "r.html"
    assert "<h2>Notes</h2>" in text and "a &lt; b\nline 2" in text


def test_audit_table_errors_first_with_badges_and_escaped(inputs):
    """The flight audit (summary["audit"], engine.audit) is a table with a severity badge per
    finding, errors first; its messages are escaped; a clean audit says so; a summary without
    an audit shows none."""
    series, units, events, summary = inputs
    findings = [
        {"severity": "warning", "code": "target_missed", "message": "apogee 525 km",
         "time_s": 3047.7, "channel": "apogee_alt_m"},
        {"severity": "error", "code": "guidance_margin_low", "message": EVIL, "time_s": 411.8,
         "channel": "guidance_margin_s"},
        {"severity": "info", "code": "orbit_undefined", "message": "final: apogee undefined",
         "time_s": None, "channel": None},
    ]
    page = render_report("r", series, units, events, dict(summary, audit=findings))
    table = page.split('id="audit"', 1)[1].split("</table>", 1)[0]
    order = [table.index(f'class="badge sev-{s}"') for s in ("error", "warning", "info")]
    assert order == sorted(order)
    assert "guidance_margin_low" in table and "3047.7" in table and EVIL not in page
    clean = render_report("r", series, units, events, dict(summary, audit=[]))
    assert "Clean: no findings." in clean
    assert 'id="audit"' not in render_report("r", series, units, events, summary)


def test_values_at_their_precision_and_long_words_wrap(inputs):
    """An empty tank reads 0 kg (the integrator leaves 1e-20 kg); a sha256 breaks anywhere
    rather than widen its card past the page (the summary table was 832 px in a 710 px card)."""
    series, units, events, summary = inputs
    summary = {**summary, "propellant_remaining_kg": {"stage1": 1.355e-20, "stage2": 25.57222},
               "scenario_hash": "3b02b4e6b97b11e8e7c9a409fa9c79b875e62ebe7e079b9eab040505cfc55543"}
    page = render_report("t", series, units, events, summary)
    assert "<td>Propellant left: stage1</td><td class=\"num\">0 kg</td>" in page
    assert "25.572 kg" in page and "e-20" not in page
    assert '<td class="long">3b02b4e6' in page
