"""``ascent loads FILE --out DIR``: the loads files, the trajectory, the report, the exit status."""

from __future__ import annotations

import csv
import json
import math
import re
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from app.cli import main
from engine.loads.run import compute_loads
from engine.simulation.run import simulate
from engine.spec import scenario_from_dict
from presentation.figures.loads import TITLE_GUSTS, TITLE_INDICATOR

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _example(**changes) -> dict:
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    data["simulation"] = {"compiled": False}
    for key, value in changes.items():
        data["loads"][key] = value
    return data


def _file(tmp_path: Path, data: dict) -> Path:
    f = tmp_path / "scenario.json"
    f.write_text(json.dumps(data))
    return f


def test_loads_writes_files_report_and_the_engine_values(tmp_path, capsys):
    data = _example()
    out = tmp_path / "loads"
    assert main(["loads", str(_file(tmp_path, data)), "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    names = ("loads.parquet", "envelopes.parquet", "stations.csv", "summary.json",
             "trajectory.parquet", "trajectory.csv", "report.html")
    for name in names:
        assert (out / name).exists() and f"wrote {out / name}" in text, name

    # the files carry what the engine computes on its own simulation of the scenario
    scn = scenario_from_dict(data)
    direct = compute_loads(scn, simulate(scn)).summary
    summary = json.loads((out / "summary.json").read_text())
    assert math.isclose(summary["max_indicator"], direct["max_indicator"], rel_tol=1e-12)
    crit = direct["critical"]
    assert f"max load indicator {direct['max_indicator']:.4f} at station " \
           f"{crit['station_m']:.2f} m" in text
    assert crit["gust_case"] and repr(crit["gust_case"]) in text
    with (out / "stations.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    peaks = [float(r["peak_indicator"]) for r in rows if r["peak_indicator"]]
    assert math.isclose(max(peaks), summary["max_indicator"], rel_tol=1e-12)
    traj = pq.read_table(out / "trajectory.parquet")
    assert traj.schema.field("q_Pa").metadata[b"unit"] == b"Pa"
    assert max(traj.column("qalpha_Pa_deg").to_pylist()) == pytest.approx(
        summary["max_qalpha"]["value_Pa_deg"], rel=1e-12)

    html = (out / "report.html").read_text()
    assert "Plotly" in html and not re.search(r"<script[^>]*\bsrc\s*=", html, re.IGNORECASE)
    for title in (TITLE_INDICATOR, TITLE_GUSTS, "Bending moment envelope",
                  "Dynamic pressure and Q", "Peak indicator per station"):
        assert title in html, title


def test_an_indicator_above_one_fails_the_command(tmp_path, capsys):
    data = _example()
    allow = data["loads"]["allowables"]
    allow["equivalent_axial_N"] = [0.5 * v for v in allow["equivalent_axial_N"]]
    out = tmp_path / "weak"
    assert main(["loads", str(_file(tmp_path, data)), "--out", str(out), "--quiet"]) == 1
    text = capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["max_indicator"] > 1.0 and summary["passed"] is False
    assert "load indicator: max_indicator <= 1 FAILED" in text
    assert (out / "report.html").exists()


def test_a_scenario_without_loads_is_refused(tmp_path, capsys):
    plain = EXAMPLES / "small_launcher_montecarlo.json"
    assert main(["loads", str(plain), "--out", str(tmp_path / "x"), "--quiet"]) == 2
    assert "no 'loads' section" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_montecarlo_with_loads_reports_the_station_envelope(tmp_path, capsys):
    from engine.requirements.evaluate import flatten_summary
    from presentation.figures.montecarlo import TITLE_LOADS, loads_indicator_envelope

    data = _example()
    disp = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())["dispersions"]
    disp["envelopes"].update(t_max_s=100.0, step_s=5.0)
    data["dispersions"] = disp
    data["requirements"] = [{"name": "loads", "expression": "loads.max_indicator <= 1",
                             "probability": 0.9}]
    out = tmp_path / "campaign"
    assert main(["montecarlo", str(_file(tmp_path, data)), "--samples", "4", "--out", str(out),
                 "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "loads: P = 1.0000" in text and "max load indicator: p50 " in text
    assert f"wrote {out / 'loads_envelope.parquet'}" in text
    summary = json.loads((out / "summary.json").read_text())
    fig = loads_indicator_envelope(summary)
    assert [s["y0"] for s in fig["layout"]["shapes"]] == [1.0]
    names = [t["name"] for t in fig["data"]]
    assert {"p1", "p50", "p99", "worst sample"} <= set(names)
    assert TITLE_LOADS in (out / "report.html").read_text()

    rerun = tmp_path / "sample2"
    assert main(["montecarlo", "rerun", str(out), "--sample", "2", "--out", str(rerun)]) == 0
    flat = flatten_summary(json.loads((rerun / "summary.json").read_text()))
    row = pq.read_table(out / "samples.parquet").to_pandas().set_index("sample").loc[2]
    assert flat["loads.max_indicator"] == row["loads.max_indicator"]
