"""``ascent linearize FILE --out DIR`` and the linearization figure builders."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import scipy.io

from app.cli import main
from app.figures.linearization import (
    TITLE_BODE,
    TITLE_FROZEN,
    TITLE_MARGINS,
    figures_of,
    margins_vs_time,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_linearize_writes_models_summary_and_report(tmp_path, capsys):
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    data["mission"]["max_duration_s"] = 30.0
    data["simulation"] = {"compiled": False}
    f = tmp_path / "short.json"
    f.write_text(json.dumps(data))
    out = tmp_path / "lin"
    assert main(["linearize", str(f), "--out", str(out), "--step", "10", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "frozen point" in text and "report.html" in text
    mat = scipy.io.loadmat(out / "linear_models.mat")
    assert mat["A"].shape[0] == 3 and mat["A"].shape[1] == mat["A"].shape[2]
    assert np.allclose(mat["time_s"].ravel(), [10.0, 20.0, 30.0])
    per_point = json.loads((out / "linear_models.json").read_text())
    assert np.allclose([p["time_s"] for p in per_point], [10.0, 20.0, 30.0])
    assert np.allclose(per_point[1]["A"], mat["A"][1])  # the JSON holds the same matrices
    assert per_point[0]["states"][0].keys() >= {"name", "group"}
    summary = json.loads((out / "summary.json").read_text())
    for p in summary["points"]:
        assert set(p) >= {"time_s", "poles", "gain_margin_db", "phase_margin_deg"}
        assert p["phase_margin_deg"] > 0  # the default autopilot stabilizes the example
    html = (out / "report.html").read_text()
    assert "plotly" in html.lower() and TITLE_MARGINS in html
    figs = figures_of(summary)
    assert {TITLE_MARGINS, TITLE_BODE, TITLE_FROZEN} <= set(figs)
    bode = figs[TITLE_BODE]
    assert bode["layout"]["xaxis"]["type"] == "log" and len(bode["data"][0]["x"]) > 50


def test_margin_figure_draws_the_requirement_lines():
    summary = {"points": [{"time_s": t, "axes": {"pitch": {"gain_margin_db": [-20.0, 12.0],
                                                            "phase_margin_deg": 40.0}}}
                          for t in (5.0, 10.0)]}
    fig = margins_vs_time(summary, requirements={"gain_margin_db": 6.0, "phase_margin_deg": 30})
    assert [tr["y"] for tr in fig["data"][:2]] == [(-20.0, -20.0), (12.0, 12.0)] or \
        [list(tr["y"]) for tr in fig["data"][:2]] == [[-20.0, -20.0], [12.0, 12.0]]
    ys = sorted(s["y0"] for s in fig["layout"]["shapes"])
    assert ys == [-6.0, 6.0, 30]


def test_linearize_along_a_recorded_6dof_run(tmp_path, capsys):
    """``ascent simulate --dof 6`` writes states6.npz; ``linearize --trajectory`` reads it back
    and gives the models of the same trajectory as flying it again."""
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    data["mission"]["max_duration_s"] = 32.0
    data["simulation"] = {"compiled": False}
    f = tmp_path / "short.json"
    f.write_text(json.dumps(data))
    run = tmp_path / "six"
    assert main(["simulate", str(f), "--dof", "6", "--out", str(run), "--quiet"]) in (0, 1)
    assert (run / "states6.npz").is_file()
    a, b = tmp_path / "flown", tmp_path / "recorded"
    assert main(["linearize", str(f), "--out", str(a), "--step", "10", "--no-verify",
                 "--quiet"]) == 0
    assert main(["linearize", str(f), "--out", str(b), "--step", "10", "--no-verify",
                 "--quiet", "--trajectory", str(run)]) == 0
    ma, mb = scipy.io.loadmat(a / "linear_models.mat"), scipy.io.loadmat(b / "linear_models.mat")
    assert np.allclose(ma["A"], mb["A"], rtol=1e-9, atol=1e-12)
    assert main(["linearize", str(f), "--out", str(b), "--quiet",
                 "--trajectory", str(tmp_path)]) == 1
    assert "states6.npz" in capsys.readouterr().err
