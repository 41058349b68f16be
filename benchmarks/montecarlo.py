"""1,000-sample 3-DoF Monte Carlo campaign of examples/small_launcher_montecarlo.json.

Target (issue 8): <= 20 s on a 2-core machine with the compiled Simulator. Prints the wall time
with 1 process and with 2 (each running one chunk on its own compiled Simulator), the time per
sample, the ratio, and checks that both give the same table. Setup (building and compiling the
functions) is done once before timing and printed separately.

    python benchmarks/montecarlo.py [samples] [workers]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from engine.montecarlo import SampleRunner, run_campaign
from engine.spec import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def main(samples: int = 1000, workers: int = 2) -> None:
    scn = load_scenario(ROOT / "examples" / "small_launcher_montecarlo.json")
    t0 = time.perf_counter()
    runner = SampleRunner(scn, samples=samples)
    runner.simulator  # noqa: B018 -- builds and compiles (or loads the cache)
    setup = time.perf_counter() - t0
    print(f"setup {setup:.2f} s (compiled={runner.uses_compiled}, fast path={runner.fast}, "
          f"{len(runner.targets)} dispersed fields, {len(scn.requirements)} requirements)")
    rows = {}
    results = {}
    for n_proc in (1, workers):
        t0 = time.perf_counter()
        res = run_campaign(scn, samples=samples, workers=n_proc)
        wall = time.perf_counter() - t0
        rows[n_proc], results[n_proc] = wall, res
        print(f"{n_proc} process(es): {wall:7.2f} s for {samples} samples, "
              f"{1e3 * wall / samples:6.2f} ms per sample  {res.summary()['status_counts']}")
    a, b = results[1], results[workers]
    same = np.array_equal(a.outputs, b.outputs, equal_nan=True)
    print(f"target <= 20 s: {workers} processes {rows[workers]:.2f} s "
          f"({'met' if rows[workers] <= 20.0 else 'NOT met'})")
    print(f"ratio 1-process / {workers}-process: {rows[1] / rows[workers]:.2f}x; "
          f"identical tables: {same}")


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
