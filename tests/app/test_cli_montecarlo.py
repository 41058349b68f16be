"""``ascent montecarlo``: campaign files, report, and a re-run whose scalars equal row k."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pandas as pd
import pytest

from app.cli import build_parser, main
from engine.audit import CODES
from engine.montecarlo.result import ORBIT_LOST
from engine.requirements.evaluate import flatten_summary
from engine.requirements.probability import wilson_interval
from presentation.figures.montecarlo import montecarlo_figures

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def scenario_file(tmp_path: Path) -> Path:
    d = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())
    d["simulation"] = {"compiled": False}
    d["dispersions"]["envelopes"].update(t_max_s=300.0, step_s=5.0)
    f = tmp_path / "mc.json"
    f.write_text(json.dumps(d))
    return f


def test_montecarlo_writes_table_summary_report_and_reruns_a_sample(tmp_path, capsys):
    out = tmp_path / "campaign"
    assert main(["montecarlo", str(scenario_file(tmp_path)), "--samples", "12", "--seed", "7",
                 "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "max q: P = " in text and "report.html" in text
    df = pd.read_parquet(out / "samples.parquet")
    assert list(df["sample"]) == list(range(12))
    assert {"stage1 thrust", "wind scale", "injection.perigee_alt_m", "max_q.value_Pa",
            "status"} <= set(df.columns)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 7 and summary["samples"] == 12
    for r in summary["requirements"]:
        assert len(r["interval_95"]) == 2 and r["verdict"] in ("met", "not met", "undetermined")
    # each sample's flight audit: counts in samples.parquet, per code in the campaign summary
    audit = summary["audit"]
    assert set(audit["samples_by_code"]) == set(CODES) and audit["samples"] == 12
    assert audit["samples_with_errors"] == int((df["audit.errors"] > 0).sum())
    for code in CODES:
        assert audit["findings_by_code"][code] == int(df[f"audit.{code}"].sum()), code
    assert not any(k.startswith("audit.") for k in summary["outputs"])
    assert f"audit: {audit['samples_with_errors']} of 12 samples" in text
    # the probability of reaching orbit (the example has a target orbit), its Wilson interval
    orbit = summary["orbit"]
    lost = (df[[f"audit.{c}" for c in ORBIT_LOST]] > 0).any(axis=1)
    reached = int(((df["status"] == "completed") & ~lost).sum())
    assert orbit["reached"] == reached and orbit["n"] == 12
    low, high = wilson_interval(reached, 12)
    assert orbit["interval_95"] == pytest.approx([low, high], abs=1e-12)
    assert (f"orbit: P = {reached / 12:.4f} [{low:.4f}, {high:.4f}] (95 % Wilson score"
            f" (Wilson 1927)): {reached} of 12 samples reached orbit") in text
    html = (out / "report.html").read_text()
    assert "Plotly" in html and not re.search(r"<script[^>]*\bsrc\s*=", html, re.IGNORECASE)
    assert 'id="mc-orbit"' in html and f"{reached} of 12" in html
    assert f"{100 * low:.2f} % \u2013 {100 * high:.2f} %" in html
    for title in ("Requirements", "Histograms", "Scatter matrix", "Injection dispersion",
                  "Envelope q_Pa", "Tornado max_q.value_Pa"):
        assert title in html

    rerun = tmp_path / "sample5"
    assert main(["montecarlo", "rerun", str(out), "--sample", "5", "--out", str(rerun)]) == 0
    flat = flatten_summary(json.loads((rerun / "summary.json").read_text()))
    row = df[df["sample"] == 5].iloc[0]
    compared = [c for c in df.columns if c in flat]
    assert len(compared) > 20
    for c in compared:
        assert row[c] == flat[c] or (math.isnan(row[c]) and math.isnan(flat[c])), c
    rerun_audit = json.loads((rerun / "summary.json").read_text())["audit"]
    assert row["audit.errors"] == sum(f["severity"] == "error" for f in rerun_audit)
    assert (rerun / "trajectory.parquet").exists() and (rerun / "report.html").exists()


def test_montecarlo_errors_are_clean(tmp_path, capsys):
    plain = EXAMPLES / "small_launcher_2stage.json"
    assert main(["montecarlo", str(plain), "--out", str(tmp_path / "x")]) == 2
    assert "no 'dispersions' section" in capsys.readouterr().err
    assert main(["montecarlo", "rerun", str(tmp_path), "--sample", "1",
                 "--out", str(tmp_path / "y")]) == 2
    assert "not a campaign directory" in capsys.readouterr().err


def test_existing_commands_are_kept():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert {"validate", "schema", "simulate", "demo", "montecarlo", "serve", "api", "worker",
            "reaper"} <= set(sub.choices)


def test_figures_are_pure_json():
    table = {"sample": [0, 1, 2, 3], "status": ["completed"] * 4,
             "injection.perigee_alt_m": [495e3, 490e3, 500e3, 497e3],
             "injection.apogee_alt_m": [525e3, 515e3, 540e3, 530e3],
             "injection.raan_deg": [4.7, 4.8, 4.6, 4.75],
             "injection.inclination_deg": [97.40, 97.42, 97.38, 97.41],
             "max_q.value_Pa": [41e3, 42e3, 40e3, 41.5e3]}
    units = {"injection.perigee_alt_m": "m", "injection.apogee_alt_m": "m",
             "max_q.value_Pa": "Pa", "q_Pa": "Pa"}
    summary = {"requirements": [{"name": "q", "expression": "max(q) <= 45 kPa", "required": 0.99,
                                 "probability": 1.0, "interval_95": [0.5, 1.0],
                                 "verdict": "undetermined", "worst_sample": 1,
                                 "worst_margin": 3.0, "unit": "kPa"}],
               "tornado": {"max_q.value_Pa": [{"parameter": "density", "spearman": 0.9}]}}
    env = {"time_s": [0, 1, 2], "q_Pa.p1": [0, 1, 2], "q_Pa.p50": [0, 2, 3],
           "q_Pa.p99": [0, 3, None]}
    figs = montecarlo_figures(table, units, summary, env)
    names = [n for n, _ in figs]
    assert names[0] == "Histograms" and "Envelope q_Pa" in names  # requirements: HTML
    json.dumps([f for _, f in figs], allow_nan=False)


def test_montecarlo_prints_and_reports_the_probability_of_reaching_orbit(tmp_path, capsys):
    """One first-stage engine out with probability 1/2 (``mission.failures[].probability``,
    as in ``tests/engine/montecarlo/test_mc_failures.py``): the samples that draw it impact,
    so P(orbit) is the survivors' fraction; the CLI line and the report's section show it
    with its 95 % Wilson interval (Wilson 1927), computed here from the samples' table."""
    d = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    d["simulation"] = {"compiled": False}
    d["requirements"] = []
    d["mission"]["failures"] = [{"name": "engine out", "element": "stage1", "engine": 4,
                                 "at": {"time_s": 1.0}, "probability": 0.5}]
    d["dispersions"] = {"samples": 6, "seed": 11, "parameters": [],
                        "envelopes": {"channels": [], "t_max_s": 10.0}}
    f, out = tmp_path / "fail.json", tmp_path / "campaign"
    f.write_text(json.dumps(d))
    assert main(["montecarlo", str(f), "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    df = pd.read_parquet(out / "samples.parquet")
    failed = int((df["audit.engine_failure"] > 0).sum())
    lost = (df[[f"audit.{c}" for c in ORBIT_LOST]] > 0).any(axis=1)
    reached = int(((df["status"] == "completed") & ~lost).sum())
    assert 0 < failed < 6 and reached == 6 - failed  # an engine out here always misses orbit
    low, high = wilson_interval(reached, 6)
    assert 0 < low < reached / 6 < high < 1
    assert (f"orbit: P = {reached / 6:.4f} [{low:.4f}, {high:.4f}] (95 % Wilson score (Wilson "
            f"1927)): {reached} of 6 samples reached orbit; {failed} with an engine failure"
            ) in text
    html = (out / "report.html").read_text()
    section = html[html.index('id="mc-orbit"'):]
    section = section[:section.index("</section>")]
    for shown in (f"{reached} of 6", f"{100 * reached / 6:.2f} %",
                  f"{100 * low:.2f} % \u2013 {100 * high:.2f} %", "Wilson score"):
        assert shown in section, shown
