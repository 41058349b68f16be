"""The browser UI end to end in headless Chromium, against a real server and Celery worker."""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import pytest

from support.browser import playwright_api
from support.scenarios import long_running, small, weak_launcher

expect = playwright_api().expect

from support.ui_steps import (  # noqa: E402
    ascent_cutoff,
    assert_no_line_across_gaps,
    at_widths,
    field,
    initial_x_ranges,
    login,
    open_dashboard,
    open_groups,
    plot_points,
    raw_series,
    run_simulation,
    set_field,
    submitted_job,
)

ISP = "vehicle.elements[1].engines[0].isp_vac_s"
EXAMPLES_DIR = Path(__file__).resolve().parents[2] / "examples"


def _create_from_example(page, shots):
    page.click("#new-scenario")
    page.click('button.template[data-file="small_launcher_2stage.json"]')
    page.click("#tab-section-simulation")
    field(page, "simulation.compiled").select_option("false")  # interpreted: quicker here
    set_field(page, "simulation.output_step_s", "0.25")  # dense enough that zooming adds points
    page.click("#tab-section-vehicle")
    open_groups(page, "vehicle.elements[1]", "vehicle.elements[1].engines",
                "vehicle.elements[1].engines[0]")
    set_field(page, ISP, "-5")
    page.click("#save")
    error = page.locator(f'[data-path="{ISP}"] > .field-error')
    expect(error).to_contain_text("must be >= 1")
    expect(page.locator("#error-summary")).to_contain_text(ISP)
    shots(page, "03-editor-error-at-field")
    set_field(page, ISP, "343")
    page.click("#save")
    page.wait_for_url("**/#/scenarios/*")
    expect(page.locator("#version-badge")).to_have_text("version 1")
    return int(page.url.rsplit("/", 1)[1].split("?")[0])


def _fill_raw(raw, text: str) -> None:
    """Put ``text`` in the raw-JSON box as one input event (Playwright's fill of 20 kB of
    text took 14 s to over 20 s on a loaded two-core machine; the page's handling is not
    what is slow)."""
    raw.evaluate("(el, v) => { el.value = v; el.dispatchEvent(new Event('input')); }", text)


def _edit_as_json(page):
    page.click("#tab-json")
    raw = page.locator("#raw-json")
    content = json.loads(raw.input_value())
    _fill_raw(raw, raw.input_value() + "}")
    expect(page.locator("#raw-status")).to_contain_text("JSON syntax error")
    expect(page.locator(".notice-ok")).to_have_text("Saved version 1.")
    content["vehicle"]["elements"][4]["dry_mass_kg"] = -1
    _fill_raw(raw, json.dumps(content, indent=2))
    page.click("#save")  # refused: the last save's message goes, the refusal stays
    expect(page.locator("#raw-errors")).to_contain_text("vehicle.elements[4].dry_mass_kg")
    expect(page.locator(".notice-ok")).to_have_count(0)
    expect(page.locator("#save-status")).to_contain_text("Not saved")
    page.click("#tab-json")  # the refusal opened the form at the field
    content["vehicle"]["elements"][4]["dry_mass_kg"] = 170
    _fill_raw(raw, json.dumps(content, indent=2))
    expect(page.locator("#raw-status")).to_have_text("JSON syntax OK")
    page.click("#tab-form")
    expect(field(page, "vehicle.elements[4].dry_mass_kg")).to_have_value("170")
    page.click("#save")
    expect(page.locator("#version-badge")).to_have_text("version 2")


def _mission_section(page, shots):
    """Unions render as a variant picker: the attitude law and an any-of end condition."""
    page.click("#tab-section-mission")
    open_groups(page, "mission.phases[4]")
    law = field(page, "mission.phases[4].attitude")
    expect(law).to_have_value(law.locator("option", has_text="table").get_attribute("value"))
    grid = page.locator('[data-grid="mission.phases[4].attitude"]')  # the table as a grid
    expect(grid).to_have_attribute("data-columns", "x,pitch_deg")
    pitch = [grid.locator(f'input[data-cell="mission.phases[4].attitude.pitch_deg[{i}]"]')
             .input_value() for i in range(5)]
    assert pitch == ["23.84", "1.49", "0.09", "-8.42", "-15.92"], pitch
    open_groups(page, "mission.phases[4].end.condition.any")
    expect(field(page, "mission.phases[4].end.condition.any[1].kind")).to_have_value(
        "apogee_altitude")
    shots(page, "04-editor-mission")


def _history_and_diff(page, shots):
    page.click("#tab-history")
    expect(page.locator("#versions tbody tr")).to_have_count(2)
    shots(page, "05-editor-history")
    page.click("#diff-versions")
    expect(page.locator("#diff-table")).to_contain_text("vehicle.elements[4].dry_mass_kg")
    shots(page, "06-diff")


def _reads_like_an_engineer(page, http, member, job_id):
    """The dashboard opens on the powered ascent (lift-off to the ascent's cutoff, from the
    stored thrust, plus a margin), the orbit plot at insertion, and no line crosses a gap."""
    raw = raw_series(http, member, job_id, ["time_s", "thrust_N"])
    cut = ascent_cutoff(raw["time_s"], raw["thrust_N"])
    ranges = initial_x_ranges(page)
    ascent = ranges["Altitude and velocity"]
    assert ascent and ascent[0] <= 1.0 and cut <= ascent[1] <= 1.25 * cut + 10.0, (cut, ascent)
    assert ranges["Osculating orbit"][0] == pytest.approx(cut, abs=0.01 * cut), ranges
    mission = json.loads((EXAMPLES_DIR / "small_launcher_2stage.json").read_text())["mission"]
    step = max(mission.get("output_step_s", 1.0), mission.get("coast_output_step_s", 10.0))
    assert_no_line_across_gaps(page, raw["time_s"], step)
    _range_toolbar(page, ranges)


def _range_toolbar(page, opened):
    """One toolbar switches every time plot that opened on the ascent: "Whole flight" shows
    the whole run from the samples drawn (no query), "Powered ascent" the window again."""
    windowed = sorted(title for title, r in opened.items() if r and title != "Osculating orbit")
    assert len(windowed) >= 5, opened
    page.click('#range-toolbar button[data-range="whole"]')
    expect(page.locator('#range-toolbar button[data-range="whole"]')).to_have_attribute(
        "aria-pressed", "true")
    page.wait_for_function("""(titles) => titles.every((t) => document.querySelector(
        `#plots .plot[aria-label="${t}"]`).layout.xaxis.autorange !== false)""", arg=windowed)
    queries = page.evaluate("""() => [...document.querySelectorAll('#plots .js-plotly-plot')]
        .map((d) => d.dataset.zoomQueries || '0')""")
    assert set(queries) == {"0"}, queries
    page.click('#range-toolbar button[data-range="ascent"]')
    page.wait_for_function("""([titles, want]) => titles.every((t) => {
        const x = document.querySelector(`#plots .plot[aria-label="${t}"]`).layout.xaxis;
        return x.autorange === false && Math.abs(x.range[1] - want) < 1e-6; })""",
                           arg=[windowed, opened[windowed[0]][1]])


def _dashboard(page, base, shots, job_id, capsys, http=None, member=None):
    first = open_dashboard(page)
    if http is not None:
        _reads_like_an_engineer(page, http, member, job_id)
    page.goto(f"{base}/ui/#/jobs/{job_id}")
    second = open_dashboard(page)
    with capsys.disabled():  # reported, never asserted
        print(f"\ndashboard open, click to all plots drawn: first {first}; "  # noqa: T201
              f"again {second}")
    points = plot_points(page)
    assert len(points) >= 6, points
    assert all(max(p) > 10 for p in points), points
    expect(page.locator("#orbit-table")).to_contain_text("Perigee altitude")
    n_req = len(json.loads((EXAMPLES_DIR / "small_launcher_2stage.json").read_text())
                           ["requirements"])
    expect(page.locator("#requirements tbody tr")).to_have_count(n_req)  # checked on this run
    expect(page.locator("#requirements")).to_contain_text("max(q) <= ")
    expect(page.locator("#events")).to_contain_text("stage 1 separation")
    for name in ("trajectory.csv", "trajectory.parquet", "trajectory.mat"):
        expect(page.locator("#downloads")).to_contain_text(name)
    csv = page.request.get(f"{base}/api/v1/results/{job_id}/artifacts/trajectory.csv")
    assert csv.ok and csv.text().startswith("time_s")
    shots(page, "08-dashboard")
    at_widths(page, shots, "08-dashboard")


def _zoom(page):
    """Zooming the first time plot re-queries /series for the window: denser, in range."""
    before = page.evaluate("""() => { const d = document.querySelector('.js-plotly-plot');
        return d.data[0].x.filter((t) => t >= 100 && t <= 200).length; }""")
    page.evaluate("""() => Plotly.relayout(document.querySelector('.js-plotly-plot'),
        {'xaxis.range': [100, 200]})""")
    expect(page.locator(".js-plotly-plot").first).to_have_attribute("data-zoom-queries", "1")
    xs = page.evaluate("() => document.querySelector('.js-plotly-plot').data[0].x")
    assert min(xs) >= 100 and max(xs) <= 200 and len(xs) > before, (before, len(xs))


def _choose_channels(page, shots):
    """The channel chooser: the defaults are checked; a choice goes in the URL and redraws."""
    chooser = page.locator("#compare-channels")
    expect(chooser.locator('input[value="alt_m"]')).to_be_checked()
    expect(chooser.locator('input[value="mach"]')).not_to_be_checked()
    assert page.locator("#plots .js-plotly-plot").count() == 8
    for channel in ("speed_I_m_s", "mass_kg", "pitch_deg", "n_axial_g", "downrange_m",
                    "flight_path_angle_deg"):  # down to altitude and q
        chooser.locator(f'input[value="{channel}"]').uncheck()
        expect(page.locator(f'#plots .plot[aria-label="{channel}"]')).to_have_count(0)
    chooser.locator('input[value="mach"]').check()
    expect(page).to_have_url(re.compile(r"channels=alt_m(,|%2C)q_Pa(,|%2C)mach"))
    expect(page.locator('#plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    expect(page.locator("#plots .js-plotly-plot")).to_have_count(3)
    assert all(len(p) == 2 and min(p) > 10 for p in plot_points(page))
    shots(page, "09b-compare-channels")
    url = page.url
    page.goto("about:blank")
    page.goto(url)  # the link is shareable: the same three channels
    expect(page.locator('#plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    labels = page.evaluate("""() => [...document.querySelectorAll('#plots .plot')].map(
        (d) => d.getAttribute('aria-label'))""")
    assert labels == ["alt_m", "q_Pa", "mach"], labels


def test_end_to_end(page, server, editor, shots, capsys, http):
    page.goto(f"{server}/ui/")
    expect(page.locator("#login-form")).to_be_visible()
    shots(page, "01-login")
    login(page, server, editor)
    shots(page, "02-scenarios-empty")
    scenario_id = _create_from_example(page, shots)
    _edit_as_json(page)
    _mission_section(page, shots)
    _history_and_diff(page, shots)
    page.goto(f"{server}/ui/#/scenarios/{scenario_id}")
    v2_job = run_simulation(page)
    shots(page, "07-job-done")
    _dashboard(page, server, shots, v2_job, capsys, http, editor)
    _zoom(page)
    page.goto(f"{server}/ui/#/scenarios/{scenario_id}?v=1")
    expect(page.locator("#version-badge")).to_have_text("version 1")
    v1_job = run_simulation(page)
    started = time.perf_counter()
    page.goto(f"{server}/ui/#/compare?jobs={v1_job},{v2_job}")
    expect(page.locator('#plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    with capsys.disabled():  # reported, never asserted
        print(f"\ncompare, link to all plots drawn: "  # noqa: T201
              f"{(time.perf_counter() - started) * 1000:.0f} ms")
    assert all(len(p) == 2 and min(p) > 10 for p in plot_points(page))
    mass_row = page.locator("#summary-diff tr", has_text="Mass at injection")
    expect(mass_row.locator(".changed")).to_have_count(1)
    runs = page.locator("#compare-runs li")  # each run by job id, type, DoF and version
    expect(runs.nth(0)).to_have_text(f"#{v1_job} simulate, 3-DoF — small-launcher-2stage, version 1")
    expect(runs.nth(1)).to_have_text(f"#{v2_job} simulate, 3-DoF — small-launcher-2stage, version 2")
    apogee = page.locator('#compare-channels [data-channel="apogee_alt_m"]')
    expect(apogee).to_contain_text("Osculating apogee altitude above the equatorial radius [m]")
    # the overlays open on the powered ascent too, and draw no line across a gap
    raw = raw_series(http, editor, v2_job, ["time_s", "thrust_N"])
    cut = ascent_cutoff(raw["time_s"], raw["thrust_N"])
    altitude = initial_x_ranges(page)["alt_m"]
    assert altitude and cut <= altitude[1] <= 1.3 * cut + 10.0, (cut, altitude)
    assert_no_line_across_gaps(page, raw["time_s"], 10.0)
    shots(page, "09-compare")
    at_widths(page, shots, "09-compare")
    _choose_channels(page, shots)
    page.goto(f"{server}/ui/#/scenarios")
    expect(page.locator("#scenario-table")).to_contain_text(editor.username)
    shots(page, "10-scenarios")


def _api_job(http, member, content) -> int:
    """A simulate job of ``content``, saved under a name of its own (names are unique per
    team)."""
    import secrets

    name = f"{content['name']} {secrets.token_hex(3)}"
    s = http.post("/api/v1/scenarios", json={"name": name, "content": content},
                  headers=member.headers)
    assert s.status_code == 201, s.text
    job = http.post("/api/v1/jobs", json={"type": "simulate", "options": {},
                                          "scenario_version": s.json()["version"]["id"]},
                    headers=member.headers)
    assert job.status_code == 201, job.text
    return job.json()["id"]


def test_cancel_job(page, server, http, editor, shots):
    job_id = _api_job(http, editor, long_running(15000))
    login(page, server, editor)
    page.goto(f"{server}/ui/#/jobs/{job_id}")
    expect(page.locator("#job-state [data-state]")).to_have_text("running", timeout=60_000)
    page.click("#cancel-job")
    expect(page.locator("#job-state [data-state]")).to_have_text("cancelled", timeout=60_000)
    expect(page.locator("#open-result")).to_have_count(0)
    shots(page, "11-job-cancelled")


def test_a_job_with_findings_says_what_the_audit_found(page, server, http, editor):
    """A 1 N launcher's job read "succeeded"; its badge is followed by the outcome."""
    _, job_id = submitted_job(http, editor, weak_launcher(), "weak launcher",
                              {"type": "simulate", "options": {}})
    login(page, server, editor)
    page.goto(f"{server}/ui/#/jobs/{job_id}")
    state = page.locator("#job-state")
    expect(state.locator("[data-state]")).to_have_text("succeeded with findings")
    expect(state.locator(".findings")).to_contain_text("no_liftoff at 0.0 s, impact at 5.1 s")
    page.goto(f"{server}/ui/#/jobs")
    row = page.locator("table.jobs tr", has=page.locator(f'a[href="#/jobs/{job_id}"]'))
    expect(row.locator(".findings")).to_contain_text("impact at 5.1 s")


def test_viewer_sees_no_edit_controls(page, server, http, editor, viewer, shots):
    content = small()
    s = http.post("/api/v1/scenarios", json={"content": content, "name": "viewer check"},
                  headers=editor.headers).json()
    login(page, server, viewer)
    expect(page.locator("#scenario-table")).to_contain_text("viewer check")
    expect(page.locator("#new-scenario")).to_have_count(0)
    page.goto(f"{server}/ui/#/scenarios/{s['id']}")
    expect(page.locator("#validate")).to_be_visible()
    for control in ("#save", "#run-menu", "button.icon", "button.small"):
        expect(page.locator(control)).to_have_count(0)
    enabled = page.locator(".schema-form input:enabled, .schema-form select:enabled, "
                           ".schema-form textarea:enabled")
    expect(enabled).to_have_count(0)
    expect(page.locator("#scenario-name")).to_be_disabled()
    shots(page, "12-viewer-editor")
    page.goto(f"{server}/ui/#/scenarios/new")
    expect(page.locator(".notice-error")).to_contain_text("Viewers cannot")


def test_shared_link_opens_in_its_team(page, server, db_engine_ui, editor, http):
    """A link carries its team: a member of two teams opens a link to a scenario of the team
    that is not their current one, and the page switches to that team and shows it."""
    from sqlmodel import Session

    from app.services import accounts
    from support.accounts import make_member

    other = make_member(db_engine_ui, "editor")  # a second team
    both = make_member(db_engine_ui, "viewer", other.team_id)
    with Session(db_engine_ui) as db:
        accounts.set_membership(db, both.user_id, editor.team_id, "viewer")
        db.commit()
    ids = {}
    for m in (editor, other):
        r = http.post("/api/v1/scenarios", headers=m.headers,
                      json={"name": f"scenario of team {m.team_id}", "content": small()})
        assert r.status_code == 201, r.text
        ids[m.team_id] = r.json()["id"]
    login(page, server, both)
    current = int(page.locator("#team-switcher").input_value())
    target = editor.team_id if current == other.team_id else other.team_id
    page.goto(f"{server}/ui/#/scenarios/{ids[target]}?team={target}")
    expect(page.locator("#team-switcher")).to_have_value(str(target))
    expect(page.locator("#version-badge")).to_have_text("version 1")
    expect(page.locator("#page")).not_to_contain_text("not found")
    assert f"team={target}" in page.url


@pytest.mark.parametrize("path,ready", [("/docs", ".swagger-ui .info .title"),
                                        ("/redoc", "redoc h1")])
def test_api_docs_render_offline(page, server, shots, path, ready):
    """/docs and /redoc draw the API from the vendored assets: a request to any other host is
    aborted and recorded, and none may be made (issue: /docs was blank offline)."""
    foreign: list[str] = []
    local = server.rsplit(":", 1)[0]

    def route(r):
        if r.request.url.startswith(local):
            r.continue_()
        else:
            foreign.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.goto(f"{server}{path}")
    expect(page.locator(ready).first).to_contain_text("Ascent", timeout=30_000)
    shots(page, f"40-api{path.replace('/', '-')}")
    assert foreign == [], f"{path} requested other hosts: {foreign}"
