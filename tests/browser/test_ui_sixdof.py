"""The dashboard of a 6-DoF result: its extra figures hold data, and it opens quickly.

The open times are printed, never asserted (they depend on the machine): click on "Open the
result" to every plot drawn, the first time (once the job page has shown, and so loaded
plotly.js) and warm, and the result's link opened in a new browser context (plotly.js fetched
and evaluated on the way: about a second here).
"""

from __future__ import annotations

import re

from support.browser import playwright_api
from support.scenarios import small

expect = playwright_api().expect

from support.ui_steps import (  # noqa: E402
    DONE_TEXT,
    assert_no_line_across_gaps,
    at_widths,
    login,
    open_dashboard,
    raw_series,
    submitted_job,
)

SIXDOF_FIGURES = ("TVC", "Body rates and attitude errors", "Slosh", "Bending")


def _sixdof_job(http, member) -> tuple[int, int]:
    content = small()
    content["mission"]["max_duration_s"] = 180  # stage 1 and its separation: a coast
    return submitted_job(http, member, content, "six dof",
                         {"type": "simulate", "options": {"dof": 6}}, timeout_s=120)


def _points(page, title: str) -> list[int]:
    return page.evaluate("""(title) => {
        const d = document.querySelector(`#plots .plot[aria-label="${title}"]`);
        return d && d.data ? d.data.map((t) => (t.x || []).filter((v) => v !== null).length) : [];
    }""", title)


def test_sixdof_dashboard(page, server, http, editor, shots, capsys, chromium):
    scenario_id, job_id = _sixdof_job(http, editor)
    login(page, server, editor)
    page.goto(f"{server}/ui/#/jobs/{job_id}")
    expect(page.locator("#job-state [data-state]")).to_have_text(DONE_TEXT)
    expect(page.locator("#job-options")).to_contain_text("6-DoF")
    link = page.locator("#job-scenario")
    expect(link).to_have_attribute("href", f"#/scenarios/{scenario_id}?v=1")
    shots(page, "29-job-6dof")
    expect(page.locator("html[data-plotly=ready]")).to_be_attached(timeout=30_000)  # idle preload
    first = open_dashboard(page)
    page.goto(f"{server}/ui/#/jobs/{job_id}")
    expect(page.locator("#open-result")).to_be_visible()
    warm = open_dashboard(page)
    expect(page.locator(".editor-head")).to_contain_text("6-DoF")
    # the flight audit: its findings with severity badges, or a clean note
    expect(page.locator("#audit, #audit-clean")).to_be_visible()
    summary = http.get(f"/api/v1/results/{job_id}", headers=editor.headers).json()["summary"]
    errors = [f for f in summary["audit"] if f["severity"] == "error"]
    if errors:
        expect(page.locator("#audit-badge")).to_contain_text(f"audit: {len(errors)} error")
        expect(page.locator('#audit [data-severity="error"]')).to_have_count(len(errors))
    for title in SIXDOF_FIGURES:
        points = _points(page, title)
        assert points and all(p > 10 for p in points), (title, points)
    count = page.locator("#plots .js-plotly-plot").count()
    assert count >= 14, count
    # no line across missing data (a 6-DoF coast once had no row: a straight line over it)
    t = raw_series(http, editor, job_id, ["time_s"])["time_s"]
    mission = small()["mission"]
    assert_no_line_across_gaps(page, t, max(mission.get("output_step_s", 1.0),
                                            mission.get("coast_output_step_s", 10.0)))
    shots(page, "30-dashboard-6dof")
    at_widths(page, shots, "30-dashboard-6dof")
    page.click("#result-job")  # the dashboard links to the job, the job to its scenario
    page.click("#job-scenario")
    expect(page).to_have_url(re.compile(rf"#/scenarios/{scenario_id}\?v=1"))
    expect(page.locator("#version-badge")).to_have_text("version 1")
    fresh = chromium.new_context(viewport={"width": 1400, "height": 900})
    fresh.add_cookies(page.context.cookies())
    try:
        link = open_dashboard(fresh.new_page(), f"{server}/ui/#/results/{job_id}")
    finally:
        fresh.close()
    with capsys.disabled():  # reported, never asserted
        print(f"\n6-DoF dashboard open, click to all plots drawn: first {first}; "  # noqa: T201
              f"warm {warm}; the result's link in a new browser context: {link}")
