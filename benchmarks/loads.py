"""Median run time of a loads computation on the 3-DoF trajectory of each example.

Target (issue 9): loads at 200 times x 100 stations <= 0.5 s. Prints, per example, the median
time of ``compute_loads`` (trajectory given), the analysis times x stations it covered, and the
ratio against the median 3-DoF simulation (compiled when a C compiler is there) it runs on,
and the first call, which also builds the cached gust-response tables. Asserts nothing.

    python benchmarks/loads.py [repeats]
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from engine.loads.run import compute_loads
from engine.simulation.run import Simulator
from engine.spec import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def median_time(fn, repeats: int):
    out = fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main(repeats: int = 11) -> None:
    from engine.loads import gust

    for example in ("small_launcher_2stage.json", "boosted_3stage.json"):
        scn = load_scenario(ROOT / "examples" / example)
        sim = Simulator(scn)
        prep = sim.prepare()
        t_sim, traj = median_time(sim.run, repeats)
        gust.cosine_dlf_table.cache_clear()
        gust.nasa_dlf_table.cache_clear()
        t0 = time.perf_counter()
        compute_loads(scn, traj)
        t_cold = time.perf_counter() - t0  # includes the gust response tables (then cached)
        t_loads, res = median_time(lambda: compute_loads(scn, traj), repeats)  # noqa: B023
        n_t, n_s = res.axial_N.shape
        print(f"{example:28s} simulation ({'compiled' if prep.compiled else 'interpreted'}) "
              f"{t_sim * 1e3:7.1f} ms   loads {t_loads * 1e3:7.1f} ms for {n_t} times x "
              f"{n_s} stations x {len(res.gust_names)} gust cases   loads/simulation "
              f"{t_loads / t_sim:5.2f}   first call {t_cold * 1e3:6.1f} ms   max indicator {res.summary['max_indicator']:.3f}",
              flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 11)
