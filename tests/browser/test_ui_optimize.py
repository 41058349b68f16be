"""The dashboard of an optimize job: how the solve went, its notes, the free parameters and the
constraint table, beside the re-simulated trajectory's figures."""

from __future__ import annotations

import json
from pathlib import Path

from support.browser import playwright_api

expect = playwright_api().expect

from support.ui_steps import at_widths, login, open_dashboard, submitted_job  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "small_launcher_2stage.json"


def test_optimization_dashboard(page, server, http, editor, shots, capsys):
    _, job_id = submitted_job(http, editor, json.loads(EXAMPLE.read_text()),
                              "optimized two-stage", {"type": "optimize"})
    login(page, server, editor)
    opened = open_dashboard(page, f"{server}/ui/#/results/{job_id}")
    with capsys.disabled():  # reported, never asserted
        print(f"\noptimize dashboard, link to all plots drawn: {opened}")  # noqa: T201
    card = page.locator("#optimization")
    expect(card.locator("#optimization-solve")).to_contain_text("optimal (Solve_Succeeded)")
    expect(card.locator("#optimization-parameters")).to_contain_text("launch_azimuth_deg")
    expect(card.locator("#optimization-parameters")).to_contain_text("coast to apogee.duration_s")
    constraints = card.locator("#optimization-constraints")
    expect(constraints).to_contain_text("target.inclination")
    expect(constraints).to_contain_text("gravity turn.max_q")
    expect(constraints).not_to_contain_text("violated")
    expect(card.locator("#optimization-notes")).to_contain_text("re-targeted the open-loop replay")
    expect(page.locator(".editor-head .badge.state-succeeded")).to_have_text("optimal")
    assert page.locator("#plots .js-plotly-plot").count() > 3  # the re-simulated trajectory
    expect(page.locator("text=Scenario hash")).not_to_contain_text("Scenario hash –")
    shots(page, "31-dashboard-optimize")
    at_widths(page, shots, "31-dashboard-optimize")
