"""6-DoF closed-loop figures: one compiled run, against the coarse-rate rule and the interpreted
path in the same process, the time per trajectory-step, and a batch of dispersed runs on 1 and 2
processes.

Targets (issue 6), control loop at 100 Hz over a full ascent:
- one compiled run <= 0.5 s, that is >= 1,000x real time (issue 18: still, with every burning
  phase at the dynamics rate);
- a batch of 1,000 dispersed runs <= 60 s on this 2-core machine.
The coarse-rate baseline flies the rule before issue 18 (a burning phase without a gimbal, the
small launcher's kick-stage burn, at the coast rate), built in this process by handing the
builder the old rates; its runs alternate with the compiled runs so both see the same load.
Usage: python benchmarks/simulate_6dof.py [example.json] [batch size, 0: no batch]
"""

from __future__ import annotations

import multiprocessing
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from engine.simulation.sixdof import functions as sixdof_functions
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


@contextmanager
def coarse_rates():
    """The builder's rates as before issue 18: only phases with a gimballed engine at the
    dynamics rate, any other one (a burn without a gimbal too) at the coast rate."""
    from engine.dynamics.tvc import phase_tvc

    rates_cls = sixdof_functions.Rates
    of = rates_cls.of

    def old(scn):
        r, model = of(scn), VehicleModel(scn)
        gimballed = tuple(phase_tvc(model, model.phase(i)) is not None
                          for i in range(len(scn.mission.phases)))
        return rates_cls(r.dt_ctrl, r.n_sub, r.per_guidance, gimballed)

    rates_cls.of = staticmethod(old)
    try:
        yield
    finally:
        rates_cls.of = staticmethod(of)


def _periods(prep, res) -> int:
    return sum(round((e["time_s"] - s["time_s"]) / prep.rates.phase_step(prep.scenario, i)[0])
               for i, (s, e) in enumerate(zip(res.events, res.events[1:], strict=False)))


def against_coarse(scn, repeats: int = 7) -> tuple[float, int]:
    """Best and median of compiled runs, alternating with the coarse-rate baseline's."""
    sim = Simulator6(scn, compiled=True)
    prep = sim.prepare()
    with coarse_rates():
        base = Simulator6(scn, compiled=True)
        base_prep = base.prepare()
    res, res_b = sim.run(), base.run()  # warm-up
    wall: dict[str, list[float]] = {"now": [], "coarse": []}
    cpu: dict[str, list[float]] = {"now": [], "coarse": []}
    for _ in range(repeats):
        for key, s in (("now", sim), ("coarse", base)):
            t0, c0 = time.perf_counter(), time.process_time()
            s.run()
            wall[key].append(time.perf_counter() - t0)
            cpu[key].append(time.process_time() - c0)
    n, n_b = _periods(prep, res), _periods(base_prep, res_b)
    for key, label, periods in (("now", "compiled run", n), ("coarse", "coarse rates", n_b)):
        print(f"{label}  wall best {min(wall[key]):.3f} s  median "
              f"{statistics.median(wall[key]):.3f} s  CPU best {min(cpu[key]):.3f} s  "
              f"({periods} control periods)")
    best, best_c = min(wall["now"]), min(cpu["now"])
    print(f"ratio dynamics-rate / coarse-rate: wall best {best / min(wall['coarse']):.2f}x, "
          f"median {statistics.median(wall['now']) / statistics.median(wall['coarse']):.2f}x, "
          f"CPU best {best_c / min(cpu['coarse']):.2f}x (periods {n / n_b:.2f}x)")
    print(f"target one compiled run <= 0.5 s: wall best {best:.3f} s, CPU best {best_c:.3f} s "
          f"({float(res.time_s[-1]) / best_c:,.0f}x real time; "
          f"{'met' if min(best, best_c) <= 0.5 else 'NOT met'}; wall time counts on an idle "
          f"machine, CPU time where other processes share the cores)  compiled={prep.compiled}")
    return best, n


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
    best, periods = against_coarse(scn)
    sim = Simulator6(scn, compiled=False)
    t0 = time.perf_counter()
    sim.prepare()
    setup = time.perf_counter() - t0
    med, _ = _timed_runs(sim, 1)
    print(f"interpreted   run {med:.3f} s  setup {setup:.1f} s  "
          f"{1e6 * med / max(periods, 1):.2f} us per trajectory-step; "
          f"ratio interpreted/compiled {med / best:.1f}x")
    if n_batch:
        batch(path, scn, n_batch, periods)


if __name__ == "__main__":
    main(*(sys.argv[1:2] or []), *(int(a) for a in sys.argv[2:3]))
