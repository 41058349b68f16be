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
    # after 100 %: the files, the stored figures and the result row (seconds under load)
    expect(page.locator("#job-state [data-state]")).to_have_text(DONE_TEXT, timeout=60_000)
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
    first = (f"the first screen of plots ({plots.get_attribute('data-first-screen-figures')}) "
             f"at {plots.get_attribute('data-first-screen-ms')} ms")
    server = plots.get_attribute("data-server-timing") or "?"
    wire, body = plots.get_attribute("data-wire-bytes"), plots.get_attribute("data-json-bytes")
    return (f"{elapsed * 1000:.0f} ms (in page: {in_page} ms, {first}, "
            f"{fetch} ms fetching "
            f"figures and plotly.js; figures server ms: {server}; {wire} B on the wire, "
            f"{body} B of JSON)")


def raw_series(http, member: Member, job_id: int, columns: list[str]) -> dict:
    """Columns of the job's trajectory.parquet as stored (full rate), as numpy arrays."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    raw = http.get(f"/api/v1/results/{job_id}/artifacts/trajectory.parquet",
                   headers=member.headers)
    assert raw.status_code == 200, raw.status_code
    table = pq.read_table(pa.BufferReader(raw.content), columns=columns)
    return {c: np.asarray(table.column(c).to_numpy(), dtype=float) for c in columns}


def assert_no_line_across_gaps(page: Page, t, max_step_s: float) -> int:
    """No time trace of a figure on the page draws a line across a stretch of the stored
    series longer than ``2 * max_step_s`` (the scenario's longest output step) without a row;
    returns the number of such gaps the series has."""
    import numpy as np

    gaps = [(float(a), float(b)) for a, b in zip(t[:-1], t[1:], strict=True)
            if b - a > 2.0 * max_step_s]
    # drawn segments: consecutive points with x and y both set, longer than the step
    segments = page.evaluate("""(step) => [...document.querySelectorAll('.js-plotly-plot')]
        .flatMap((d) => d.data.filter((tr) => tr.meta && tr.meta.channel).flatMap((tr) => {
          const out = [];
          for (let i = 0; i + 1 < tr.x.length; i += 1) {
            const ok = [tr.x[i], tr.y[i], tr.x[i + 1], tr.y[i + 1]].every((v) => v !== null);
            if (ok && tr.x[i + 1] - tr.x[i] > step) {
              out.push([d.getAttribute('aria-label') || tr.meta.channel, tr.name, tr.x[i], tr.x[i + 1]]);
            }
          }
          return out; }))""", 2.0 * max_step_s)
    bridged = [s for s in segments for a, b in gaps if s[2] <= a + 1e-9 and s[3] >= b - 1e-9]
    assert not bridged, f"lines across gaps of the data {gaps}: {bridged[:5]}"
    assert np.all(np.diff(t) >= 0)
    return len(gaps)


def ascent_cutoff(t, thrust) -> float:
    """End of the powered ascent from the stored thrust: the last sample with thrust before
    the first stretch of 600 s or more without."""
    import numpy as np

    on = np.nonzero(thrust > 0)[0]
    idle = np.diff(t[on]) >= 600.0
    return float(t[on[np.argmax(idle)]] if idle.any() else t[on[-1]])


def initial_x_ranges(page: Page) -> dict[str, list[float] | None]:
    """The x range each time figure of the dashboard opened on (``None``: the whole run), by
    figure title."""
    return page.evaluate("""() => Object.fromEntries(
        [...document.querySelectorAll('#plots .js-plotly-plot')]
        .filter((d) => d.data.some((tr) => tr.meta && tr.meta.channel))
        .map((d) => [d.getAttribute('aria-label'),
                     d.layout.xaxis.autorange === false ? d.layout.xaxis.range : null]))""")


def watch_failures(page: Page) -> list[str]:
    """Console errors and failed requests (status >= 400 or no answer) of ``page`` from now."""
    seen: list[str] = []
    page.on("console", lambda m: seen.append(f"console {m.type}: {m.text}")
            if m.type == "error" else None)
    page.on("requestfailed", lambda r: seen.append(f"failed {r.method} {r.url}: {r.failure}"))
    page.on("response", lambda r: seen.append(f"{r.status} {r.request.method} {r.url}")
            if r.status >= 400 else None)
    return seen


def at_widths(page: Page, shots, name: str, widths: tuple[int, ...] = (1440, 1024)) -> None:
    """Screenshots of the page at each width (``<name>-<width>``), after the plots have resized;
    nothing may stick out past the page's right edge."""
    size = page.viewport_size
    for width in widths:
        page.set_viewport_size({"width": width, "height": 900})
        page.wait_for_timeout(400)  # plotly's responsive resize runs on the window's resize
        wide = page.evaluate("""() => [...document.querySelectorAll('main *, #app *, body > *')]
            .filter((e) => e.getBoundingClientRect().right > document.documentElement.clientWidth + 1
                    && !(e.parentElement && e.parentElement.closest(".js-plotly-plot, .scroll, .card")))
            .slice(0, 5).map((e) => `${e.tagName}.${e.className} ${Math.round(e.getBoundingClientRect().right)}`)""")
        assert not wide, f"{name} at {width} px: {wide}"
        shots(page, f"{name}-{width}")
    page.set_viewport_size(size)
