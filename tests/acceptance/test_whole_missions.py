"""Whole missions through the CLI: every bundled example, every job type, the whole flight.

Issue "Whole missions right": tests of slices (30 s of flight, one phase) passed while the
README's own commands crashed or returned impossible results under a green "optimal". Each
README command runs here on each example, as a user runs it, and its files are read as an
engineer reads them:
- every command exits 0 and its summary carries an audit with no error (the whole-flight
  linearization of every example is ``tests/app/test_cli_linearize.py``'s);
- an optimum never re-enters the atmosphere after first passing 100 km (q < 1 kPa), and its
  program flown in 6-DoF closed loop (PEG into the replay's cutoff state in every burn that
  can be cut off) reaches the 3-DoF replay's orbit (perigee within 5 km, apogee within 1 %)
  with a guidance margin of at least 2 s and an audit with no error;
- a PEG-guided 6-DoF flight keeps at least 2 s of propellant at cut-off (reference 001 §14
  designs for about 3 s).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from app.cli import main

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.json"))
MC_SAMPLES = 50


def _errors(summary: dict) -> list[dict]:
    return [f for f in summary.get("audit") or [] if f.get("severity") == "error"]


@pytest.fixture(scope="module", params=EXAMPLES, ids=lambda p: p.stem)
def mission(request, tmp_path_factory):
    """The example's file, its content and a folder for the runs of this module."""
    path: Path = request.param
    return path, json.loads(path.read_text()), tmp_path_factory.mktemp(path.stem)


def _run(args: list[str]) -> int:
    try:
        return main([*args, "--quiet"])
    except SystemExit as err:  # argparse or a validation failure
        return int(err.code or 0)


def _guided(content: dict) -> bool:
    return any(g.get("mode") == "peg"
               for g in (content.get("gnc") or {}).get("guidance", {}).get("phases", []))


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


@pytest.mark.parametrize("dof", [3, 6])
def test_simulate(mission, dof):
    path, content, tmp = mission
    out = tmp / f"sim{dof}"
    assert _run(["simulate", str(path), "--dof", str(dof), "--out", str(out)]) == 0
    s = _summary(out)
    assert "audit" in s and _errors(s) == [], _errors(s)
    inj = s["injection"]
    assert inj["perigee_alt_m"] is not None and inj["perigee_alt_m"] > 100e3, inj
    if _guided(content) and dof == 6:
        assert s["guidance_margin_s"] is not None and s["guidance_margin_s"] >= 2.0


def test_optimize_then_fly_in_6dof(mission):
    path, content, tmp = mission
    if "optimization" not in content:
        pytest.skip(f"{path.name} states no optimization problem")
    out = tmp / "opt"
    assert _run(["optimize", str(path), "--out", str(out)]) == 0
    s = _summary(out)
    assert s["converged"] and _errors(s) == [], _errors(s)
    traj = pd.read_parquet(out / "trajectory.parquet")
    above = traj.index[traj["alt_m"] > 100e3]
    assert len(above), "the optimum never reaches 100 km"
    assert traj.loc[above[0]:, "q_Pa"].max() < 1e3, "the optimum re-enters the atmosphere"
    six = tmp / "opt6"
    assert _run(["simulate", str(out / "optimal_scenario.json"), "--dof", "6",
                 "--out", str(six)]) == 0
    flown = _summary(six)
    a, b = s["injection"], flown["injection"]
    assert abs(a["perigee_alt_m"] - b["perigee_alt_m"]) <= 5e3, (a, b)
    assert abs(a["apogee_alt_m"] - b["apogee_alt_m"]) <= 0.01 * a["apogee_alt_m"], (a, b)
    # every cut-off burn flies PEG (the optimizer's closed-loop targets), each cut by guidance
    # with its reserve: the audit's guidance findings would say otherwise; and the vehicle
    # flies the optimum's attitude program within its control authority (the kick's stepped
    # pitch rate held the boosted example's TVC at its stop for 5 % of the kick)
    assert flown["guidance_margin_s"] is not None and flown["guidance_margin_s"] >= 2.0
    assert _errors(flown) == [], _errors(flown)


def test_loads(mission):
    path, content, tmp = mission
    if "loads" not in content:
        pytest.skip(f"{path.name} has no loads section")
    out = tmp / "loads"
    assert _run(["loads", str(path), "--out", str(out)]) == 0
    s = _summary(out)
    assert all(v["passed"] for v in s.get("verdicts", []))


def test_montecarlo(mission):
    path, content, tmp = mission
    if "dispersions" not in content:
        pytest.skip(f"{path.name} has no dispersions section")
    out = tmp / "mc"
    assert _run(["montecarlo", str(path), "--samples", str(MC_SAMPLES), "--seed", "3",
                 "--out", str(out)]) == 0
    s = _summary(out)
    assert s["samples"] == MC_SAMPLES
    assert [r["name"] for r in s["requirements"] if r["verdict"] == "not met"] == []
