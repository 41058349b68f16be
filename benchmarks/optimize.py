"""Optimize each example to its target orbit, from the scenario file to the optimum.

Targets (issue 3): two-stage <= 1 s and three-stage boosted <= 2 s, setup included. Prints the
iterations and splits the time into setup (initial-guess simulation, NLP construction, IPOPT
set-up), IPOPT (of which function evaluation) and the re-simulation with re-targeting, and
the optimum's objective with the replay's largest dynamic pressure once above 100 km (an
optimum that dives back into the air is no optimum).
Each example runs ``--repeat`` times (default 3) in the same process; the best and the median
totals are printed, as a shared machine's timings scatter by tens of percent.
Baseline in the same process: the same problem with multiple shooting (one run).

    python benchmarks/optimize.py [--repeat N] [example.json ...]

Measured with the no-aerodynamics path limit (issue 18), this script and the same script on
the engine before it, run side by side on a loaded 2-core machine (the ratios and iterations
are the figures): two-stage collocation 8 iterations either way (the limit is screened out
and never comes near), best 2.61 s against 2.89 s, final mass 224.69 kg; multiple shooting
12 iterations, 20.3 s against 19.9 s. Three-stage collocation: the first solve dives toward
the air, so it is solved again with the limit imposed, 11 + 27 iterations, best 16.3 s
against 6.2 s (2.6x), payload 2159.95 kg against 2196.27 kg, whose replay dived drag-free to
22 km (max q after 100 km 2.18 MPa; now 2.99 Pa); multiple shooting 21 + 39 iterations, 96 s
against 59 s, payload 2159.69 kg. After a second solve the report's iterations, setup and
IPOPT times are the second solve's; the first is counted in "re-simulation" here.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from engine.optimization.run import optimize
from engine.spec import load_scenario

ROOT = Path(__file__).resolve().parent.parent
TARGETS = {"small_launcher_2stage.json": 1.0, "boosted_3stage.json": 2.0}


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
          f"{resim:.2f} ({rt.simulations if rt else 1} simulations); {_physics(res)}", flush=True)
    return total


def _physics(res) -> str:
    """The optimum's objective and the replay's largest q once above 100 km."""
    tr = res.trajectory
    alt, q = tr.channel("alt_m"), tr.channel("q_Pa")
    above = np.nonzero(alt > 1e5)[0]
    q_high = float(np.max(q[above[0]:])) if above.size else float("nan")
    obj = getattr(res, "objective", None)
    if isinstance(obj, dict) and obj:
        text = f"{obj['quantity']} {obj['value']:.2f} {obj['unit']}"
    else:
        text = f"objective {res.report.objective:.6g} (scaled)"
    return f"{text}, max q after 100 km {q_high:.4g} Pa"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("examples", nargs="*", default=list(TARGETS))
    args = ap.parse_args()
    for ex in args.examples:
        coll = [run(ex, "collocation") for _ in range(max(1, args.repeat))]
        shoot = run(ex, "multiple_shooting")
        best, median = min(coll), statistics.median(coll)
        tgt = TARGETS.get(ex)
        verdict = "" if tgt is None else f" (target <= {tgt:.0f} s: {'met' if best <= tgt else 'NOT met'})"
        print(f"  collocation best {best:.2f} s, median {median:.2f} s{verdict}; ratio multiple "
              f"shooting / collocation {shoot / median:.2f}x")


if __name__ == "__main__":
    main()
