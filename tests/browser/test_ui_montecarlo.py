"""The Monte Carlo result view: a campaign run over the API, followed and opened in the UI."""

from __future__ import annotations

import time

from support.browser import playwright_api
from support.scenarios import montecarlo_small

_pw = playwright_api()
PlaywrightTimeout = _pw.TimeoutError
expect = _pw.expect

from support.ui_steps import DONE_TEXT, at_widths, login, watch_failures  # noqa: E402


def test_montecarlo_result_view(page, server, http, editor, shots, capsys):
    s = http.post("/api/v1/scenarios", json={"content": montecarlo_small()},
                  headers=editor.headers)
    assert s.status_code == 201, s.text
    job = http.post("/api/v1/jobs", json={
        "type": "montecarlo", "scenario_version": s.json()["version"]["id"],
        "options": {"samples": 12, "seed": 7, "chunk_size": 4}}, headers=editor.headers)
    assert job.status_code == 201, job.text
    job_id = job.json()["id"]
    login(page, server, editor)
    page.goto(f"{server}/ui/#/jobs/{job_id}")
    expect(page.locator("#job-state [data-state]")).to_have_text(DONE_TEXT, timeout=90_000)
    failures = watch_failures(page)  # a visit asked for /figures and logged a 404
    started = time.perf_counter()
    page.click("#open-result")
    expect(page.locator("#mc-stats")).to_contain_text("injection.perigee_alt_m")
    expect(page.locator("#mc-requirements tbody tr")).not_to_have_count(0)
    expect(page.locator("#audit-campaign")).to_contain_text("of 12 samples with an error finding")
    expect(page.locator("#downloads")).to_contain_text("samples.parquet")
    expect(page.locator("#mc-report")).to_be_visible()
    expect(page.locator('#mc-plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    drawn = time.perf_counter() - started
    with capsys.disabled():  # reported, never asserted
        box = page.evaluate("() => ({...document.querySelector('#mc-plots').dataset})")
        print(f"\nMonte Carlo dashboard, click to all plots drawn: {drawn * 1000:.0f} ms; in page "  # noqa: T201
              f"the first screen of plots ({box.get('firstScreenFigures')}) at "
              f"{box.get('firstScreenMs')} ms")
    # the requirements: an HTML table, every requirement with its full expression
    summary = http.get(f"/api/v1/results/{job_id}", headers=editor.headers).json()["summary"]
    rows = page.locator("#mc-requirements tbody tr")
    expect(rows).to_have_count(len(summary["requirements"]))
    for r in summary["requirements"]:
        expect(page.locator("#mc-requirements")).to_contain_text(r["expression"])
    orbit = summary["orbit"]  # the example has a target orbit: P(orbit) and its interval
    expect(page.locator("#mc-orbit")).to_contain_text(f"{orbit['reached']} of {orbit['n']}")
    expect(page.locator("#mc-orbit")).to_contain_text(
        f"{100 * orbit['interval_95'][0]:.2f} % – {100 * orbit['interval_95'][1]:.2f} %")
    titles = page.evaluate("""() => [...document.querySelectorAll('#mc-plots .plot')]
        .map((d) => d.getAttribute('aria-label'))""")
    assert "Histograms" in titles and "Injection dispersion" in titles, titles
    counts = page.evaluate("""() => [...document.querySelectorAll('#mc-plots .js-plotly-plot')]
        .map((d) => d.data.length)""")
    assert counts and all(c > 0 for c in counts), counts
    shots(page, "13-montecarlo-result")
    at_widths(page, shots, "13-montecarlo-result")
    assert not failures, failures
    _report_fits(page, server, job_id, shots)
    _rerun_sample(page, http, editor, job_id, shots)


def _report_fits(page, server, job_id, shots):
    """The campaign's report.html: nothing wider than the page at 1440 and 1024 px (it was
    2,216 px wide)."""
    page.goto(f"{server}/api/v1/results/{job_id}/artifacts/report.html")
    expect(page.locator("#mc-requirements")).to_be_visible()
    expect(page.locator("#mc-orbit")).to_be_visible()
    for width in (1440, 1024):
        page.set_viewport_size({"width": width, "height": 900})
        try:  # plotly redraws its responsive figures a moment after the resize
            page.wait_for_function("(w) => document.documentElement.scrollWidth <= w",
                                   arg=width, timeout=10_000)
        except PlaywrightTimeout:
            wide = page.evaluate("""(w) => [...document.querySelectorAll('body *')].filter(
                (e) => e.getBoundingClientRect().right > w + 1).slice(0, 8).map((e) =>
                `${e.tagName} ${(e.closest("[id]") || {}).id} ${e.getBoundingClientRect().right}`)""",
                                 width)
            raise AssertionError(f"report.html wider than {width} px: {wide}") from None
        shots(page, f"13b-montecarlo-report-{width}")
    page.set_viewport_size({"width": 1400, "height": 900})
    page.go_back()


def _rerun_sample(page, http, editor, job_id, shots):
    """Re-run sample 5 from the result page: a simulate job whose injection equals row 5."""
    page.fill("#rerun-sample", "5")
    page.click("#rerun-button")
    page.wait_for_url("**/#/jobs/*")
    expect(page.locator("#job-state [data-state]")).to_have_text(DONE_TEXT, timeout=90_000)
    rerun_id = int(page.url.rsplit("/", 1)[1].split("?")[0])
    assert rerun_id != job_id
    summary = http.get(f"/api/v1/results/{rerun_id}", headers=editor.headers).json()["summary"]
    assert summary["montecarlo"]["sample"] == 5
    import pyarrow as pa
    import pyarrow.parquet as pq

    raw = http.get(f"/api/v1/results/{job_id}/artifacts/samples.parquet",
                   headers=editor.headers).content
    row = pq.read_table(pa.BufferReader(raw)).to_pandas().set_index("sample").loc[5]
    assert row["injection.perigee_alt_m"] == summary["injection"]["perigee_alt_m"]
    shots(page, "14-montecarlo-rerun-job")
