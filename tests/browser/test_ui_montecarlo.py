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

from ui_steps import login  # noqa: E402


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
    expect(page.locator("#job-state [data-state]")).to_have_text("succeeded", timeout=90_000)
    page.click("#open-result")
    expect(page.locator("#mc-stats")).to_contain_text("injection.perigee_alt_m")
    expect(page.locator("#mc-requirements tbody tr")).not_to_have_count(0)
    expect(page.locator("#downloads")).to_contain_text("samples.parquet")
    expect(page.locator("#mc-report")).to_be_visible()
    shots(page, "13-montecarlo-result")
