"""The editor over the whole schema (loads, gnc, dispersions, requirements; tables as grids
with add, remove and spreadsheet paste), unique scenario names at the name field, and the run
dialog generated from each job type's options schema (defaults from the scenario, the
server's errors at the option's field)."""

from __future__ import annotations

import json
from pathlib import Path

from support.browser import playwright_api

expect = playwright_api().expect

from support.ui_steps import login, open_groups  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "small_launcher_2stage.json"
GRID = '[data-grid="mission.phases[4].attitude"]'
SHEET = "0\t30\n100\t20\n200\t10\n300\t0\n400\t-5\n500\t-10\n600\t-15\n"  # 7 rows of 2


def _cell(page, column: str, row: int):
    return page.locator(f'{GRID} input[data-cell="mission.phases[4].attitude.{column}[{row}]"]')


def _paste(page, locator, text: str) -> None:
    """A paste event carrying ``text`` as a spreadsheet puts it on the clipboard."""
    locator.evaluate("""(el, text) => { const dt = new DataTransfer();
        dt.setData('text/plain', text);
        el.dispatchEvent(new ClipboardEvent('paste', {clipboardData: dt, bubbles: true,
                                                      cancelable: true})); }""", text)


def _model(page) -> dict:
    page.click("#tab-json")
    content = json.loads(page.locator("#raw-json").input_value())
    page.click("#tab-form")
    return content


def _from_example_twice(page, http, editor, shots) -> int:
    """The example's name is taken: the editor offers the next free one, and saving under a
    taken name is refused at the name field."""
    content = json.loads(EXAMPLE.read_text())
    r = http.post("/api/v1/scenarios", json={"content": content}, headers=editor.headers)
    assert r.status_code == 201, r.text
    page.click("#new-scenario")
    page.click('button.template[data-file="small_launcher_2stage.json"]')
    expect(page.locator("#scenario-name")).to_have_value("small-launcher-2stage (2)")
    page.click("#save")
    page.wait_for_url("**/#/scenarios/*")
    expect(page.locator("#version-badge")).to_have_text("version 1")
    scenario_id = int(page.url.rsplit("/", 1)[1].split("?")[0])
    page.fill("#scenario-name", "small-launcher-2stage")
    page.click("#save")
    expect(page.locator("#name-error")).to_contain_text("small-launcher-2stage")
    expect(page.locator("#save-status")).to_contain_text("Not saved")
    shots(page, "20-editor-name-taken")
    page.fill("#scenario-name", "small-launcher-2stage (2)")
    expect(page.locator("#name-error")).to_be_hidden()
    return scenario_id


def _whole_schema(page, shots) -> None:
    """Every top-level section has its tab, and the example's loads, gnc and requirements
    show as fields."""
    for section, path in (("loads", "loads.length_m"), ("gnc", "gnc"),
                          ("requirements", "requirements")):
        page.click(f"#tab-section-{section}")
        expect(page.locator(f'.section.active [data-path="{path}"]').first).to_be_visible()
    page.click("#tab-section-requirements")
    expect(page.locator('.section.active details[data-path^="requirements["]')).to_have_count(
        len(json.loads(EXAMPLE.read_text())["requirements"]))
    shots(page, "21-editor-requirements")
    page.click("#tab-section-dispersions")
    expect(page.locator('.section.active [data-path="dispersions"]').first).to_be_attached()


def _grid(page, shots) -> None:
    """The attitude table is a grid: paste 7 rows from a spreadsheet, remove one, add one."""
    page.click("#tab-section-mission")
    open_groups(page, "mission.phases[4]")
    expect(page.locator(f"{GRID} tbody tr")).to_have_count(5)
    _paste(page, _cell(page, "x", 0), SHEET)
    expect(page.locator(f"{GRID} tbody tr")).to_have_count(7)
    expect(_cell(page, "pitch_deg", 6)).to_have_value("-15")
    shots(page, "22-editor-grid-pasted")
    att = _model(page)["mission"]["phases"][4]["attitude"]
    assert att["x"] == [0, 100, 200, 300, 400, 500, 600], att
    assert att["pitch_deg"] == [30, 20, 10, 0, -5, -10, -15], att
    page.click("#tab-section-mission")
    page.locator(f'{GRID} button[aria-label="remove row 0"]').click()
    expect(page.locator(f"{GRID} tbody tr")).to_have_count(6)
    page.locator(f'{GRID} button[aria-label="add row after 5"]').click()
    expect(page.locator(f"{GRID} tbody tr")).to_have_count(7)
    _cell(page, "x", 6).fill("700")
    _cell(page, "x", 6).press("Tab")
    att = _model(page)["mission"]["phases"][4]["attitude"]
    assert att["x"] == [100, 200, 300, 400, 500, 600, 700], att
    assert att["pitch_deg"] == [20, 10, 0, -5, -10, -15, -15], att


def _open_dialog(page, key: str) -> None:
    page.click("#run-menu > summary")
    page.click(f'#run-menu .menu-item[data-type="{key}"]')
    expect(page.locator("#run-dialog")).to_be_visible()


def _submitted(page, http, editor) -> dict:
    page.wait_for_url("**/#/jobs/*")
    job_id = int(page.url.rsplit("/", 1)[1].split("?")[0])
    http.post(f"/api/v1/jobs/{job_id}/cancel", headers=editor.headers)  # options are the point
    return http.get(f"/api/v1/jobs/{job_id}", headers=editor.headers).json()


def _run_dialogs(page, http, editor, scenario_id, shots) -> None:
    page.goto(page.url.split("#")[0] + f"#/scenarios/{scenario_id}")
    _open_dialog(page, "montecarlo")
    samples = page.locator("#run-opt-samples")
    expect(samples).to_have_attribute("placeholder", "scenario's: 100")  # dispersions.samples
    samples.fill("0")
    page.click("#run-submit")
    error = page.locator('#run-dialog [data-path="options.samples"] .field-error')
    expect(error).to_contain_text("greater than or equal to 1")
    shots(page, "23-run-dialog-error")
    samples.fill("3")
    page.fill("#run-opt-seed", "5")
    page.locator("#run-opt-dof").select_option("6")
    page.click("#run-submit")
    job = _submitted(page, http, editor)
    assert job["type"] == "montecarlo"
    assert {k: job["options"][k] for k in ("samples", "seed", "dof")} == {
        "samples": 3, "seed": 5, "dof": 6}, job["options"]
    expect(page.locator("#job-options")).to_contain_text("samples = 3")

    page.goto(page.url.split("#")[0] + f"#/scenarios/{scenario_id}")
    _open_dialog(page, "linearize")
    expect(page.locator("#run-opt-dof")).to_be_disabled()  # the type fixes it: 6-DoF
    page.fill("#run-opt-times_s", "10, 20, 30")
    page.locator("#run-opt-verify").uncheck()
    shots(page, "24-run-dialog-linearize")
    page.click("#run-submit")
    job = _submitted(page, http, editor)
    assert job["options"]["times_s"] == [10, 20, 30] and job["options"]["verify"] is False, job

    page.goto(page.url.split("#")[0] + f"#/scenarios/{scenario_id}")
    _open_dialog(page, "loads")  # the example flies the default gust cases
    cases = page.locator("#run-opt-cases input[type=checkbox]")
    expect(cases).to_have_count(3)
    page.locator('#run-opt-cases input[value="tuned 1-cos gust"]').uncheck()
    page.click("#run-submit")
    job = _submitted(page, http, editor)
    assert job["options"]["cases"] == ["NASA discrete gust", "von Karman turbulence"], job

    page.goto(page.url.split("#")[0] + f"#/scenarios/{scenario_id}")
    _open_dialog(page, "simulate-6dof")
    expect(page.locator("#run-opt-dof")).to_have_value("6")
    page.click("#run-cancel")
    expect(page.locator("#run-dialog")).to_have_count(0)
    _open_dialog(page, "optimize")
    expect(page.locator("#run-opt-method")).to_be_visible()
    page.click("#run-cancel")


def _mach_table_and_matrix(page, http, editor, server, shots) -> None:
    """A Mach table (sibling lists mach, ca, ...) is one grid; a matrix (the correlation
    matrix of the dispersions) is a grid too, and a paste into it fills it."""
    page.click("#tab-section-vehicle")
    open_groups(page, "vehicle.aerodynamics[0]")
    slope = page.locator('[data-grid="vehicle.aerodynamics[0].slope"]')
    expect(slope).to_have_attribute("data-columns", "mach,ca,cn_alpha_per_rad,x_cp_m")
    expect(slope.locator("tbody tr")).to_have_count(9)
    content = json.loads((EXAMPLE.parent / "small_launcher_montecarlo.json").read_text())
    r = http.post("/api/v1/scenarios", json={"content": content}, headers=editor.headers)
    assert r.status_code == 201, r.text
    page.goto(f"{server}/ui/#/scenarios/{r.json()['id']}")
    page.click("#tab-section-dispersions")
    open_groups(page, "dispersions.correlations", "dispersions.correlations[0]")
    matrix = page.locator('[data-matrix="dispersions.correlations[0].matrix"]')
    expect(matrix.locator("tbody tr")).to_have_count(2)
    _paste(page, matrix.locator("input").first, "1\t0.25\n0.25\t1\n")
    expect(matrix.locator("tbody tr")).to_have_count(2)
    shots(page, "25-editor-matrix")
    assert _model(page)["dispersions"]["correlations"][0]["matrix"] == [[1, 0.25], [0.25, 1]]


def test_editor_whole_schema_grids_names_and_run_dialog(page, server, http, editor, shots):
    login(page, server, editor)
    scenario_id = _from_example_twice(page, http, editor, shots)
    _whole_schema(page, shots)
    _grid(page, shots)
    _run_dialogs(page, http, editor, scenario_id, shots)
    page.goto(f"{server}/ui/#/scenarios/{scenario_id}")
    _mach_table_and_matrix(page, http, editor, server, shots)
