"""Robust analysis speed: 60 points x 200 samples of the small two-stage example, with the
worst-case searches, against the same sampled margins computed one sample at a time.

The uncertain fields are fast ones (C_N_alpha scale, first-stage thrust, the actuator's
bandwidth and the pitch gain kp): the analysis evaluates the nominal plant functions mapped
over every (point, sample) of a phase, assembles the models, discretizes each point's plants
in one expm and computes the margins vectorized over samples (``engine.robust``). The
baseline is what a user had before: per sample and point, the scenario with the values
written in, its own plant functions and the analysis of ``linearize`` at the point
(``engine.robust.reproduce``), timed on a subset and scaled to 60 x 200.

    python benchmarks/robust.py [--points 60] [--samples 200] [--baseline 12] [--delay-s 0.025]

(``--delay-s``: the latency as a fifth fast field, uniform from 0; its whole samples are a
factor z^-d of the loop's frequency response, not states, so every loop keeps a modal form;
its margins are not monotone over the box, so about 100 worst cases take the gradient
search.)

Prints the load (``os.getloadavg``) with the figures. BLAS threads: set
OPENBLAS_NUM_THREADS=1 on a shared machine (small matrices; idle threads cost more than they
give).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

from engine.linearization.from_trajectory import poi_requests
from engine.linearization.trajectory import fly
from engine.robust.family import Family
from engine.robust.margins import loop_of, margins
from engine.robust.parameters import uncertain_parameters
from engine.robust.reproduce import reproduce
from engine.robust.run import robust
from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "small_launcher_2stage.json"
UNCERTAIN = [
    {"path": "vehicle.cn_scale", "mode": "absolute",
     "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
    {"path": "vehicle.elements[0].engines[0].thrust_vac_N",
     "distribution": {"kind": "normal", "three_sigma": 0.03}},
    {"path": "gnc.actuator.natural_frequency_rad_s",
     "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
    {"path": "gnc.autopilot.pitch.kp[0]",
     "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=60)
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--baseline", type=int, default=12, help="(point, sample) pairs timed")
    ap.add_argument("--delay-s", type=float, default=None,
                    help="also the latency gnc.autopilot.delay_s, uniform in [0, DELAY_S]")
    args = ap.parse_args()
    data = json.loads(EXAMPLE.read_text())
    data["robust"] = {"parameters": UNCERTAIN + ([] if args.delay_s is None else [
        {"path": "gnc.autopilot.delay_s", "mode": "absolute",
         "distribution": {"kind": "uniform", "low": 0.0, "high": args.delay_s}}])}
    scn = scenario_from_dict(data)
    traj = fly(scn)
    requests, _ = poi_requests(traj, None, 5.0, True)
    powered = [r for r in requests if scn.mission.phases[int(r[1])].burning]
    times = list(np.linspace(powered[0][0], powered[-1][0], args.points))
    print(f"load before: {os.getloadavg()}")
    t0 = time.perf_counter()
    res = robust(scn, samples=args.samples, times=times, trajectory=traj, verify=False,
                 rerun=False)
    fast = time.perf_counter() - t0
    n_pts = res.summary["points"]
    searched = sum(1 for w in res.worst_cases if w["source"] == "gradient")
    print(f"robust: {n_pts} points x {args.samples} samples + worst cases "
          f"({len(res.worst_cases)}, {searched} from the gradient search): {fast:.1f} s")
    df = res.margins[res.margins["sample"] >= 0]
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    worst_diff = 0.0
    for _ in range(args.baseline):
        n, s = int(rng.integers(n_pts)), int(rng.integers(args.samples))
        row = df[(df.time_s == res.summary["times_s"][n]) & (df["sample"] == s)].iloc[0]
        values = {p["path"]: float(row[p["path"]]) for p in res.summary["parameters"]}
        again = reproduce(scn, traj, res.summary["times_s"][n], values)
        worst_diff = max(worst_diff, abs(again["pm_deg"] - row["pm_deg"]))
    per = (time.perf_counter() - t0) / args.baseline
    base = per * n_pts * args.samples
    print(f"baseline: one sample at a time through the linearize steps: {per * 1e3:.0f} ms "
          f"per (point, sample), {base:.0f} s for {n_pts} x {args.samples} (sampling only)")
    print(f"ratio: {base / fast:.1f}x (the batched analysis includes the worst cases); "
          f"largest phase-margin difference {worst_diff:.1e} deg")
    fam = Family.of(scn, uncertain_parameters(scn), res.summary["times_s"], traj)
    thetas = df[[p["path"] for p in res.summary["parameters"]]].to_numpy()
    t0 = time.perf_counter()
    for _ in range(args.baseline * 5):
        n, s = int(rng.integers(n_pts)), int(rng.integers(len(thetas)))
        m, a = fam.models(thetas[s][None, :], [n])[0][0]
        margins(loop_of(m, a))
    per2 = (time.perf_counter() - t0) / (args.baseline * 5)
    base2 = per2 * n_pts * args.samples
    print(f"baseline 2: the nominal plant functions, one model and loop_margins at a time: "
          f"{per2 * 1e3:.1f} ms per (point, sample), {base2:.0f} s for {n_pts} x "
          f"{args.samples}; ratio {base2 / fast:.2f}x")
    print(f"load after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
