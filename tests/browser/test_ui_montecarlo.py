"""The Monte Carlo result view: a campaign run over the API, followed and opened in the UI."""

from __future__ import annotations

import os

import pytest

from support.scenarios import montecarlo_small

try:
    from playwright.sync_api import expect
except ImportError:  # a laptop without the test extras; CI has them and must not skip
    if os.environ.get("CI", "").lower() == "true":
        raise
    pytest.skip("playwright is not installed (pip install -e '.[test]')", allow_module_level=True)

from ui_steps import DONE_TEXT, login  # noqa: E402


def test_montecarlo_result_view(page, server, http, editor, shots):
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
    page.click("#open-result")
    expect(page.locator("#mc-stats")).to_contain_text("injection.perigee_alt_m")
    expect(page.locator("#mc-requirements tbody tr")).not_to_have_count(0)
    expect(page.locator("#downloads")).to_contain_text("samples.parquet")
    expect(page.locator("#mc-report")).to_be_visible()
    expect(page.locator('#mc-plots[data-ready="1"]')).to_be_attached(timeout=60_000)
    titles = page.evaluate("""() => [...document.querySelectorAll('#mc-plots .plot')]
        .map((d) => d.getAttribute('aria-label'))""")
    assert "Histograms" in titles and "Injection dispersion" in titles, titles
    counts = page.evaluate("""() => [...document.querySelectorAll('#mc-plots .js-plotly-plot')]
        .map((d) => d.data.length)""")
    assert counts and all(c > 0 for c in counts), counts
    shots(page, "13-montecarlo-result")
    _rerun_sample(page, http, editor, job_id, shots)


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
