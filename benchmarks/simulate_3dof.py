"""Median run time of the two-stage example, compiled vs interpreted, from lift-off to orbit.

Target (issue 2): <= 50 ms median at the default tolerance. Prints the figure, the number of
right-hand-side evaluations and the ratio against the interpreted CasADi path, run in the same
process. Setup (building and compiling the functions) is measured and printed separately.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from engine.simulation.run import Simulator
from engine.spec import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def measure(sim: Simulator, repeats: int) -> tuple[float, dict]:
    sim.run()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = sim.run()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), res.stats


def main(example: str = "small_launcher_2stage.json", repeats: int = 21) -> None:
    scn = load_scenario(ROOT / "examples" / example)
    rows = {}
    for label, compiled in (("compiled", True), ("interpreted", False)):
        sim = Simulator(scn, compiled=compiled)
        t0 = time.perf_counter()
        prep = sim.prepare()
        setup = time.perf_counter() - t0
        med, stats = measure(sim, repeats)
        rows[label] = med
        print(f"{label:12s} median {1e3 * med:7.2f} ms  setup {setup:6.2f} s  "
              f"steps {stats['steps']} (+{stats['rejected']} rejected)  "
              f"rhs evaluations {stats['rhs_evaluations']}  compiled={prep.compiled}")
    print(f"target <= 50 ms: compiled median {1e3 * rows['compiled']:.2f} ms "
          f"({'met' if rows['compiled'] <= 0.050 else 'NOT met'})")
    print(f"ratio interpreted/compiled: {rows['interpreted'] / rows['compiled']:.2f}x")


if __name__ == "__main__":
    main(*(sys.argv[1:2] or []))
