"""Median run time of the two-stage example, compiled vs interpreted, from lift-off to orbit.

Target (issue 2): <= 50 ms median at the default tolerance. Prints the figure, the number of
right-hand-side evaluations and the ratio against the interpreted CasADi path, run in the same
process. Setup (building and compiling the functions) is measured and printed separately.
The runs fly the scenario as written, PEG phases guided; the open-loop run of the same
scenario (``Simulator(guidance=False)``, the laws as written) is the baseline of the guided
ratio (issue 18: PEG in 3-DoF).

Measured (compiled; the machine shared with other jobs, load 2 to 5 times its cores, so the
ratios are the figures): two-stage open loop 35-71 ms, guided 200-425 ms (6x; 119 updates at
0.5 Hz, one PEG pass each, about 1.3 ms unloaded in PEG's numpy code, 85 % of the guided run);
three-stage open loop 39-79 ms, guided 0.42-1.47 s (11-18x; 182 updates, of which the 30 of
'stage 2 burn' never converge and iterate 5 passes each, as in 6-DoF).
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
    for label, compiled, guided in (("compiled", True, True), ("interpreted", False, True),
                                    ("open loop", True, False)):
        sim = Simulator(scn, compiled=compiled, guidance=guided)
        t0 = time.perf_counter()
        prep = sim.prepare()
        setup = time.perf_counter() - t0
        med, stats = measure(sim, repeats)
        rows[label] = med
        print(f"{label:12s} median {1e3 * med:7.2f} ms  setup {setup:6.2f} s  "
              f"steps {stats['steps']} (+{stats['rejected']} rejected)  "
              f"rhs evaluations {stats['rhs_evaluations']}  compiled={prep.compiled}  "
              f"guidance updates {stats.get('guidance_updates', 0)}")
    print(f"target <= 50 ms: compiled median {1e3 * rows['compiled']:.2f} ms "
          f"({'met' if rows['compiled'] <= 0.050 else 'NOT met'})")
    print(f"ratio interpreted/compiled: {rows['interpreted'] / rows['compiled']:.2f}x")
    print(f"ratio guided/open loop (compiled): {rows['compiled'] / rows['open loop']:.2f}x")


if __name__ == "__main__":
    main(*(sys.argv[1:2] or []))
