"""Optimize each example to its target orbit, from the scenario file to the optimum.

Targets (issue 3): two-stage <= 1 s and three-stage boosted <= 2 s, setup included. Prints the
iterations and splits the time into setup (initial-guess simulation, NLP construction,
IPOPT set-up), IPOPT (of which function evaluation) and the re-simulation with re-targeting.
Baseline in the same process: the same problem with multiple shooting.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from engine.optimization.run import optimize
from engine.spec import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def run(example: str, method: str) -> float:
    t0 = time.perf_counter()
    scn = load_scenario(ROOT / "examples" / example)
    t_load = time.perf_counter() - t0
    res = optimize(scn, method=method)
    total = time.perf_counter() - t0
    r = res.report
    resim = total - t_load - r.setup_s - r.solve_s
    rt = res.retarget
    print(f"{example:28s} {method:17s} {r.status:10s} iterations {r.iterations:3d}  "
          f"total {total:6.2f} s = load {t_load:.2f} + setup {r.setup_s:.2f} + IPOPT "
          f"{r.solve_s:.2f} (function evaluation {r.function_eval_s:.2f}) + re-simulation "
          f"{resim:.2f} ({rt.simulations if rt else 1} simulations)")
    return total


def main() -> None:
    examples = sys.argv[1:] or ["small_launcher_2stage.json", "boosted_3stage.json"]
    targets = {"small_launcher_2stage.json": 1.0, "boosted_3stage.json": 2.0}
    for ex in examples:
        coll = run(ex, "collocation")
        shoot = run(ex, "multiple_shooting")
        tgt = targets.get(ex)
        verdict = "" if tgt is None else f" (target <= {tgt:.0f} s: {'met' if coll <= tgt else 'NOT met'})"
        print(f"  collocation {coll:.2f} s{verdict}; ratio multiple shooting / collocation "
              f"{shoot / coll:.2f}x")


if __name__ == "__main__":
    main()
