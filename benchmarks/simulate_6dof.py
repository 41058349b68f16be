"""6-DoF closed-loop figures: one compiled run, against two baselines in the same process, the
interpreted path, the time per trajectory-step, and a batch of dispersed runs on 1 and 2
processes.

Targets (issue 6), control loop at 100 Hz over a full ascent:
- one compiled run <= 0.5 s, that is >= 1,000x real time (issue 18: still, with every burning
  phase at the dynamics rate);
- a batch of 1,000 dispersed runs <= 60 s on this 2-core machine.

The baselines, built in this process, alternate run by run with the compiled run so that all
see the same load (on a shared machine read the ratios; the seconds are what the load left):
- "before speed-up": the code path before the speed-up of issue 18 (``before_speedup``): the
  generated C compiled as it was (every helper exported, so none inlined, and min/max as calls
  of the C library), open-loop coasts in blocks of 10 s, the end conditions evaluated by a
  second call over each block's states. It flies the same trajectory to the bit;
- "coarse rates": the rule before issue 18 (a burning phase without a gimbal, the small
  launcher's kick-stage burn, at the coast rate), built by handing the builder the old rates.

Against a commit: ``--against REV`` flies one compiled run per process, this tree's engine and
REV's (extracted by ``git archive``), alternating run by run, and prints both and the ratio,
and whether the two fly the same trajectory (a digest of every recorded state). Issue 18's
Python-side speed-up (PEG updates, the block loop, the result) is measured so:
    python benchmarks/simulate_6dof.py --against 531e4a4
(measured, small example, 11 runs each: CPU best 0.536 s against 0.590 s, 0.91x; median 0.92x;
every recorded state and output identical).

Instructions, repeatable under load: ``--callgrind`` counts one compiled run (after a warm-up)
alone, under
    valgrind --tool=callgrind --instr-atstart=no python benchmarks/simulate_6dof.py --callgrind
("I refs" at the end; valgrind's headers needed); run it on two commits to compare.
Usage: python benchmarks/simulate_6dof.py [example.json] [batch size, 0: no batch]
       python benchmarks/simulate_6dof.py --against REV [example.json] [runs]
       python benchmarks/simulate_6dof.py --callgrind [example.json]
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import statistics
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from engine.simulation import compiled
from engine.simulation.sixdof import functions as sixdof_functions
from engine.simulation.sixdof import phase_loop, prepare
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


def _old_block(self, n, a0, g, p):
    """``PhaseRunner._block`` before the speed-up: the leaves by a second call."""
    K = self.K
    a_res, y_res = self.mapped(n, a0, g, p)
    a_all = phase_loop.columns(a_res, a0.shape[0]).reshape(a0.shape[0], n, K)
    gv = self._g(a_all.reshape(a0.shape[0], n * K), np.repeat(p, K, axis=1))
    y_all = phase_loop.columns(y_res, phase_loop.N_PERIOD_OUT)
    return a_all, y_all.reshape(phase_loop.N_PERIOD_OUT, n, K), gv.reshape(-1, n, K)


@contextmanager
def _patched(*changes):
    """Set (object, attribute, value) for the duration; restore after."""
    saved = [(obj, name, getattr(obj, name)) for obj, name, _ in changes]
    for obj, name, value in changes:
        setattr(obj, name, value)
    try:
        yield
    finally:
        for obj, name, value in saved:
            setattr(obj, name, value)


def before_speedup():
    """The code path before the speed-up of issue 18 (module docstring), while active."""
    return _patched(
        (compiled, "CFLAGS", ("-O1", "-fPIC", "-shared", "-fno-math-errno")),
        (compiled, "fast_min_max", lambda source: source),
        (sixdof_functions, "COAST_BLOCK_S", 10.0),
        (prepare, "period_with_conditions", lambda period, cond, n3: period),
        (phase_loop.PhaseRunner, "_block", _old_block))


def _periods(prep, res) -> int:
    return sum(round((e["time_s"] - s["time_s"]) / prep.rates.phase_step(prep.scenario, i)[0])
               for i, (s, e) in enumerate(zip(res.events, res.events[1:], strict=False)))


def _same(a, b) -> str:
    """Whether two runs flew the same trajectory: the largest state difference."""
    if a.full_states["x"].shape != b.full_states["x"].shape:
        return "different record counts"
    return f"max |state difference| {np.max(np.abs(a.full_states['x'] - b.full_states['x'])):.1e}"


def against_baselines(scn, repeats: int = 7) -> tuple[float, int]:
    """Best and median of compiled runs, alternating with the two baselines' runs."""
    sims = {"now": Simulator6(scn, compiled=True)}
    with before_speedup():
        sims["before"] = Simulator6(scn, compiled=True)
        sims["before"].prepare()
    with coarse_rates():
        sims["coarse"] = Simulator6(scn, compiled=True)
        sims["coarse"].prepare()
    runs = {"now": lambda: sims["now"].run(), "coarse": lambda: sims["coarse"].run()}

    def before_run():
        with before_speedup():
            return sims["before"].run()

    runs["before"] = before_run
    res = {k: f() for k, f in runs.items()}  # warm-up
    wall: dict[str, list[float]] = {k: [] for k in runs}
    cpu: dict[str, list[float]] = {k: [] for k in runs}
    for _ in range(repeats):
        for key, f in runs.items():
            t0, c0 = time.perf_counter(), time.process_time()
            f()
            wall[key].append(time.perf_counter() - t0)
            cpu[key].append(time.process_time() - c0)
    n = {k: _periods(sims[k].prepare(), res[k]) for k in runs}
    for key, label in (("now", "compiled run   "), ("before", "before speed-up"),
                       ("coarse", "coarse rates   ")):
        print(f"{label}  wall best {min(wall[key]):.3f} s  median "
              f"{statistics.median(wall[key]):.3f} s  CPU best {min(cpu[key]):.3f} s  "
              f"({n[key]} control periods)")
    best, best_c = min(wall["now"]), min(cpu["now"])
    for key, label in (("before", "now / before speed-up"), ("coarse", "dynamics-rate / coarse-rate")):
        print(f"ratio {label}: wall best {best / min(wall[key]):.2f}x, median "
              f"{statistics.median(wall['now']) / statistics.median(wall[key]):.2f}x, "
              f"CPU best {best_c / min(cpu[key]):.2f}x (periods {n['now'] / n[key]:.2f}x)")
    print(f"now against before speed-up: {_same(res['now'], res['before'])}")
    print(f"target one compiled run <= 0.5 s: wall best {best:.3f} s, CPU best {best_c:.3f} s "
          f"({float(res['now'].time_s[-1]) / best_c:,.0f}x real time; "
          f"{'met' if min(best, best_c) <= 0.5 else 'NOT met'}; wall time counts on an idle "
          f"machine, CPU time where other processes share the cores)  "
          f"compiled={sims['now'].prepare().compiled}")
    return best, n["now"]


_CALLGRIND_C = """#include <valgrind/callgrind.h>
void start(void) { CALLGRIND_START_INSTRUMENTATION; }
void stop(void) { CALLGRIND_STOP_INSTRUMENTATION; }
"""


def callgrind_run(path: str) -> None:
    """One compiled run (after a warm-up), callgrind's instrumentation on for it alone (run
    under ``valgrind --tool=callgrind --instr-atstart=no``: the build runs uninstrumented,
    much faster); the client requests come from a two-line C helper built here."""
    import tempfile

    sim = Simulator6(load_scenario(path), compiled=True)
    sim.prepare()
    sim.run()
    with tempfile.TemporaryDirectory() as tmp:
        src, lib = Path(tmp) / "cg.c", Path(tmp) / "cg.so"
        src.write_text(_CALLGRIND_C)
        subprocess.run([compiled.compiler() or "cc", "-shared", "-fPIC", str(src), "-o",
                        str(lib)], check=True)
        helper = ctypes.CDLL(str(lib))
    helper.start()
    sim.run()
    helper.stop()


_RUNNER = """
import hashlib, sys, time
from engine.simulation.sixdof.run import Simulator6
from engine.spec import load_scenario
sim = Simulator6(load_scenario(sys.argv[1]), compiled=True)
res = sim.run()
digest = hashlib.sha256(res.full_states["x"].tobytes() + res.outputs.tobytes()).hexdigest()
print(digest[:16], res.summary["injection"]["perigee_alt_m"],
      res.summary["injection"]["apogee_alt_m"], flush=True)
for _ in sys.stdin:
    t0, c0 = time.perf_counter(), time.process_time()
    sim.run()
    print(time.perf_counter() - t0, time.process_time() - c0, flush=True)
"""


def _runner(path: str, engine_root: Path) -> subprocess.Popen:
    """A process that builds the example with the engine under engine_root, then flies one
    compiled run per line read, printing its wall and CPU seconds."""
    return subprocess.Popen([sys.executable, "-c", _RUNNER, path], cwd=engine_root,
                            env={**os.environ, "PYTHONPATH": str(engine_root)},
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)


def against(rev: str, path: str, repeats: int = 9) -> None:
    """One compiled run with this tree's engine against REV's, alternating (module docstring)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "engine"],
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        procs = {"now": _runner(path, ROOT), rev: _runner(path, Path(tmp))}
        first = {k: p.stdout.readline().split() for k, p in procs.items()}
        times: dict[str, list[tuple[float, float]]] = {k: [] for k in procs}
        for _ in range(repeats):
            for key, proc in procs.items():
                proc.stdin.write("run\n")
                proc.stdin.flush()
                wall, cpu = map(float, proc.stdout.readline().split())
                times[key].append((wall, cpu))
        for proc in procs.values():
            proc.stdin.close()
            proc.wait()
    best = {k: (min(w for w, _ in v), min(c for _, c in v)) for k, v in times.items()}
    med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v))
           for k, v in times.items()}
    for key in procs:
        print(f"{key:>10}: wall best {best[key][0]:.3f} s  median {med[key][0]:.3f} s  "
              f"CPU best {best[key][1]:.3f} s  median {med[key][1]:.3f} s  "
              f"(perigee {float(first[key][1]) / 1e3:.3f} km, apogee "
              f"{float(first[key][2]) / 1e3:.3f} km)")
    print(f"ratio now / {rev}: wall best {best['now'][0] / best[rev][0]:.2f}x, CPU best "
          f"{best['now'][1] / best[rev][1]:.2f}x, CPU median {med['now'][1] / med[rev][1]:.2f}x")
    same = first["now"][0] == first[rev][0]
    print(f"states and outputs of every record {'identical' if same else 'DIFFER'} "
          f"(digest {first['now'][0]} / {first[rev][0]})")
    print(f"target one compiled run <= 0.5 s: CPU best {best['now'][1]:.3f} s "
          f"({'met' if best['now'][1] <= 0.5 else 'NOT met'})")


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
    best, periods = against_baselines(scn)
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
    if sys.argv[1:2] == ["--against"]:
        against(sys.argv[2], str(ROOT / "examples" / (sys.argv[3] if len(sys.argv) > 3
                                                      else "small_launcher_2stage.json")),
                *(int(a) for a in sys.argv[4:5]))
    elif sys.argv[1:2] == ["--callgrind"]:
        callgrind_run(str(ROOT / "examples" / (sys.argv[2] if len(sys.argv) > 2
                                              else "small_launcher_2stage.json")))
    else:
        main(*(sys.argv[1:2] or []), *(int(a) for a in sys.argv[2:3]))
