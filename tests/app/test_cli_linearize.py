"""``ascent linearize FILE --out DIR`` and the linearization figure builders."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from app.cli import main
from engine.linearization.from_trajectory import gimballed
from engine.spec import scenario_from_dict
from presentation.figures.linearization import (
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
    assert main(["linearize", str(f), "--out", str(out), "--step", "10", "--no-events",
                 "--quiet"]) == 0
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


# -- whole flights: the README command on every bundled example, one run per example --------

@pytest.fixture(scope="module", params=sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.stem)
def whole(request, tmp_path_factory):
    """``ascent linearize EXAMPLE --out DIR`` on the default grid (a point every 5 s and at
    the events, verification on): (scenario, exit code, output directory)."""
    out = tmp_path_factory.mktemp(request.param.stem)
    code = main(["linearize", str(request.param), "--out", str(out), "--quiet"])
    return scenario_from_dict(json.loads(request.param.read_text())), code, out


def test_whole_flight_is_linearized_from_lift_off_to_the_last_gimballed_burn(whole):
    """Points no more than 10 s apart (reference 000 §3.4: every 5 s), at least 10, each
    with its rigid margins, from the first grid point after lift-off to the end of the last
    phase in which a gimballed engine burns. A coast between two gimballed burns is
    linearized on its reaction control (margins of the Jacobian model, which has the RCS
    torque); without reaction control it has no loop and no points."""
    scn, code, out = whole
    assert code == 0
    pts = json.loads((out / "summary.json").read_text())["points"]
    t = np.array([p["time_s"] for p in pts])
    assert len(t) >= 10 and t[0] <= 5.0 and np.all(np.diff(t) > 0)
    order = {ph.name: i for i, ph in enumerate(scn.mission.phases)}
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        between = range(order[a["phase"]] + 1, order[b["phase"]])
        if scn.gnc.rcs.torque_max_Nm > 0 or not any(not gimballed(scn, i) for i in between):
            assert b["time_s"] - a["time_s"] <= 10.0, (a["time_s"], b["time_s"])
    assert all(p["gain_margin_db"] is not None or p["phase_margin_deg"] is not None
               for p in pts)
    last = max(i for i in range(len(scn.mission.phases)) if gimballed(scn, i))
    assert pts[-1]["phase"] == scn.mission.phases[last].name
    for p in pts:
        coast = not scn.mission.phases[order[p["phase"]]].burning
        assert (p["margins_model"] == "jacobian") is coast
        assert not coast or any("reaction control" in n for n in p["notes"])


def test_each_point_is_saved_with_its_own_signals(whole):
    """Stages differ in states (tanks emptied, stages gone): every point's matrices carry its
    own names in the npz, the .mat cell array and the JSON, and an effect that drops out says
    so in the point's notes. The python-control recipe of the README gives the poles of the
    summary."""
    import control as ct

    _, _, out = whole
    summary = json.loads((out / "summary.json").read_text())
    d = np.load(out / "linear_models.npz")
    mat = scipy.io.loadmat(out / "linear_models.mat", simplify_cells=True)
    js = json.loads((out / "linear_models.json").read_text())
    assert int(d["n_points"]) == len(summary["points"]) == len(mat["points"]) == len(js)
    for k, p in enumerate(summary["points"]):
        names = [str(s) for s in d[f"state_names_{k:03d}"]]
        assert names == p["states"] == [s["name"] for s in js[k]["states"]]
        assert [str(n).rstrip() for n in mat["points"][k]["state_names"]] == names
        assert d[f"A_{k:03d}"].shape == (len(names), len(names))
        if "slosh" not in p["effects"]:
            assert not any(n.startswith("slosh") for n in names)
            assert any("slosh off" in n or "reaction control" in n for n in p["notes"])
    k = len(summary["points"]) // 2
    sys = ct.ss(d[f"A_{k:03d}"], d[f"B_{k:03d}"], d[f"C_{k:03d}"], d[f"D_{k:03d}"],
                states=list(d[f"state_names_{k:03d}"]), inputs=list(d[f"input_names_{k:03d}"]),
                outputs=list(d[f"output_names_{k:03d}"]))
    poles = np.sort_complex(ct.poles(sys))
    want = np.sort_complex(np.array([complex(*z) for z in summary["points"][k]["poles"]]))
    assert np.allclose(poles, want, rtol=1e-6, atol=1e-9)


def test_frozen_point_errors_are_those_of_a_valid_linearization(whole):
    """Reference 000 §4.2 (frozen-point verification): from a 1 mrad attitude offset and a
    1 mrad command step, the linear models follow the nonlinear 6-DoF over 0.5 s within 3 %
    (Jacobian model) and 20 % (analytic model). Checks stop at a phase end or where the
    reference TVC saturates, and say so; most checks run their whole horizon."""
    _, _, out = whole
    frozen = json.loads((out / "summary.json").read_text())["frozen_point"]
    full = 0
    for f in frozen:
        row = {r["dt_s"]: r["error"] for r in f["table"]}
        if row[0.5] is None:
            assert f["note"]
            continue
        full += 1
        assert row[0.5] < (0.03 if f["model"] == "jacobian" else 0.20), (f["time_s"], row)
    assert full >= 0.6 * len(frozen)
