"""Steps shared by the browser tests."""

from __future__ import annotations

import re
import time

from playwright.sync_api import Page, expect

from support.accounts import Member

DONE = ("succeeded", "succeeded_with_findings")  # the states of a job with a stored result
DONE_TEXT = re.compile(r"^succeeded( with findings)?$")  # their badges


def submitted_job(http, member: Member, content: dict, name: str, job: dict,
                  timeout_s: float = 180) -> tuple[int, int]:
    """Store ``content`` as a scenario, submit ``job`` (type and options) on its first version
    over the API, and wait for the job to succeed: (scenario id, job id)."""
    s = http.post("/api/v1/scenarios", json={"content": content, "name": name},
                  headers=member.headers)
    assert s.status_code == 201, s.text
    r = http.post("/api/v1/jobs", json={**job, "scenario_version": s.json()["version"]["id"]},
                  headers=member.headers)
    assert r.status_code == 201, r.text
    job_id = r.json()["id"]
    deadline = time.monotonic() + timeout_s
    while True:
        state = http.get(f"/api/v1/jobs/{job_id}", headers=member.headers).json()["state"]
        if state not in ("queued", "running") or time.monotonic() > deadline:
            break
        time.sleep(0.2)
    # a result with an error finding of the flight audit ends succeeded_with_findings
    assert state in DONE, state
    return s.json()["id"], job_id


def login(page: Page, base: str, member: Member) -> None:
    page.goto(f"{base}/ui/")
    page.fill("input[name=username]", member.username)
    page.fill("input[name=password]", member.password)
    page.click("#login-form button[type=submit]")
    expect(page.locator("#team-switcher")).to_be_visible()


def field(page: Page, path: str):
    """The input, select or textarea of the form field at ``path``."""
    return page.locator(f'[data-path="{path}"] > .field-line').locator("input, select, textarea")


def open_groups(page: Page, *paths: str) -> None:
    for path in paths:
        group = page.locator(f'details[data-path="{path}"]')
        if group.get_attribute("open") is None:
            group.locator("> summary").click()


def set_field(page: Page, path: str, value: str) -> None:
    box = field(page, path)
    box.fill(value)
    box.press("Tab")


def run_simulation(page: Page) -> int:
    """From a scenario page: Run > simulate, Run in the run dialog (its defaults), then wait
    on the job page for 100 %."""
    page.click("#run-menu > summary")
    page.click('#run-menu .menu-item[data-type="simulate"]')
    page.click("#run-dialog #run-submit")
    page.wait_for_url("**/#/jobs/*")
    expect(page.locator("#job-percent")).to_have_text("100 %", timeout=120_000)
    expect(page.locator("#job-state [data-state]")).to_have_text(DONE_TEXT)
    return int(page.url.rsplit("/", 1)[1].split("?")[0])


def plot_points(page: Page) -> list[list[int]]:
    """Points per trace of every Plotly plot on the page."""
    return page.evaluate("""() => [...document.querySelectorAll('.js-plotly-plot')].map(
        (d) => d.data.map((t) => (t.x || []).filter((v) => v !== null).length))""")


def open_dashboard(page: Page, url: str | None = None) -> str:
    """Click "Open the result" on a job page (or go to ``url``); the time until every plot is
    drawn."""
    started = time.perf_counter()
    if url is None:
        page.click("#open-result")
    else:
        page.goto(url)
    expect(page.locator('#plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    elapsed = time.perf_counter() - started
    plots = page.locator("#plots")
    in_page, fetch = plots.get_attribute("data-render-ms"), plots.get_attribute("data-fetch-ms")
    server = plots.get_attribute("data-server-timing") or "?"
    wire, body = plots.get_attribute("data-wire-bytes"), plots.get_attribute("data-json-bytes")
    return (f"{elapsed * 1000:.0f} ms (in page: {in_page} ms, of which {fetch} ms fetching "
            f"figures and plotly.js; figures server ms: {server}; {wire} B on the wire, "
            f"{body} B of JSON)")
