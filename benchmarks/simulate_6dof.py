"""6-DoF closed-loop figures: one compiled run, the compiled/interpreted ratio, the time per
trajectory-step, and a batch of dispersed runs on 1 and 2 processes.

Targets (issue 6), control loop at 100 Hz over a full ascent:
- one compiled run <= 0.5 s, that is >= 1,000x real time;
- a batch of 1,000 dispersed runs <= 60 s on this 2-core machine.
Usage: python benchmarks/simulate_6dof.py [example.json] [batch size]
"""

from __future__ import annotations

import multiprocessing
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from engine.simulation.sixdof.run import Simulator6
from engine.spec import load_scenario
from engine.vehicle.model import VehicleModel

ROOT = Path(__file__).resolve().parent.parent


def _timed_runs(sim: Simulator6, repeats: int) -> tuple[float, object]:
    res = sim.run()  # warm-up (and the reference tables' 3-DoF run, once)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = sim.run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), res


def _dispersed(scn, n: int, seed: int = 1) -> np.ndarray:
    """Thrust and Isp of every element, dry masses, density and C_A scale: 1 % (1 sigma)."""
    model = VehicleModel(scn)
    L, p0 = model.layout, model.nominal_params()
    rng = np.random.default_rng(seed)
    ps = np.tile(p0[:, None], (1, n))
    for k in range(model.n_elements):
        for name in ("thrust_mult", "isp_vac_s", "dry_mass_kg"):
            ps[L.e(k, name)] *= 1 + 0.01 * rng.standard_normal(n)
    for name in ("density_scale", "ca_scale"):
        ps[L.g(name)] *= 1 + 0.01 * rng.standard_normal(n)
    return ps


def _chunk(path: str, ps: np.ndarray, lanes: bool = True) -> float:
    """Seconds to fly a batch (after the phase functions are built, as a worker holds them)."""
    sim = Simulator6(load_scenario(path), lanes=lanes)
    sim.prepare()
    sim.run_batch(ps[:, :3])  # loads (or compiles, once per machine) the lane blocks
    t0 = time.perf_counter()
    sim.run_batch(ps)
    return time.perf_counter() - t0


def batch(path: str, scn, n: int, periods: int, n_base: int = 24) -> None:
    """n dispersed runs on 2 processes (wall clock, start-up included), and per-trajectory
    figures on one process: SIMD lane blocks against the mapped CasADi functions."""
    ps = _dispersed(scn, n)
    t_base = _chunk(path, ps[:, :n_base], lanes=False) / n_base
    t_lane = _chunk(path, ps[:, :n_base]) / n_base
    print(f"batch, 1 process: {1e3 * t_lane:.1f} ms per trajectory on SIMD lanes "
          f"({1e6 * t_lane / periods:.2f} us per trajectory-step), {1e3 * t_base:.1f} ms on "
          f"mapped CasADi functions: {t_base / t_lane:.2f}x")
    halves = [ps[:, : n // 2], ps[:, n // 2:]]
    ctx = multiprocessing.get_context("fork")
    t0 = time.perf_counter()
    with ctx.Pool(2) as pool:
        pool.starmap(_chunk, [(path, h) for h in halves])
    t2 = time.perf_counter() - t0
    print(f"batch of {n}: 2 processes {t2:.1f} s wall clock (each builds its phase functions), "
          f"{2 * t_lane * n / 2 / t2:.2f}x the 1-process rate; per 1,000 runs "
          f"{1000 * t2 / n:.1f} s (target <= 60 s: {'met' if 1000 * t2 / n <= 60 else 'NOT met'})")


def main(example: str = "small_launcher_2stage.json", n_batch: int = 1000) -> None:
    path = str(ROOT / "examples" / example)
    scn = load_scenario(path)
    rows = {}
    for label, compiled, repeats in (("compiled", True, 7), ("interpreted", False, 1)):
        sim = Simulator6(scn, compiled=compiled)
        t0 = time.perf_counter()
        prep = sim.prepare()
        setup = time.perf_counter() - t0
        med, res = _timed_runs(sim, repeats)
        rows[label] = med
        flight = float(res.time_s[-1])
        periods = sum(round((e["time_s"] - s["time_s"]) / (prep.rates.phase_step(
            prep.scenario, i)[0])) for i, (s, e) in enumerate(zip(res.events, res.events[1:], strict=False)))
        print(f"{label:12s} run {med:7.3f} s  setup {setup:5.1f} s  flight {flight:.0f} s "
              f"= {flight / med:,.0f}x real time  {periods} control periods, "
              f"{1e6 * med / max(periods, 1):.2f} us per trajectory-step  compiled={prep.compiled}")
        rows.setdefault("periods", periods)
    print(f"target one compiled run <= 0.5 s: {rows['compiled']:.3f} s "
          f"({'met' if rows['compiled'] <= 0.5 else 'NOT met'})")
    print(f"ratio interpreted/compiled: {rows['interpreted'] / rows['compiled']:.1f}x")
    batch(path, scn, n_batch, int(rows["periods"]))


if __name__ == "__main__":
    main(*(sys.argv[1:2] or []), *(int(a) for a in sys.argv[2:3]))
