"""Why a heartbeat written from the engine's callbacks stopped: the gaps between the engine's
progress/cancel callbacks during one job, what the job was doing in each, and the longest GIL
hold, all measured in one process.

A sampler thread wakes every 10 ms and records the job thread's stack. How late it wakes is a
GIL hold (a native call that keeps the GIL delays it); the stacks it saw inside a callback gap
say where the gap's time went. The ratio printed at the end, longest GIL hold / longest
callback gap, is what a heartbeat *thread* would have lost of that gap: a small ratio means the
gaps are missing callbacks, not a held GIL.

Measured on the small example (2 cores, under load; absolute times vary with the load, the
ratios less): simulate 6-DoF, cold code cache: no callback for the first 70 s (57-59 s in the C
compiler, ``compile_functions -> build_library``), then 20-30 s writing CSV, .mat and figures;
warm cache: 25 s building the functions and generating their C (the cache key), then the
writing. linearize: 27 s before the first callback, 9-15 s in the frozen-point verification.
Longest GIL hold 1.9 s (plotly's validator JSON, pandas ``to_csv``): ratio under 0.1.

Usage: python benchmarks/heartbeat_gaps.py simulate|linearize [example.json] [dof]
Set ASCENT_CACHE_DIR to an empty folder for a cold code cache.
"""

from __future__ import annotations

import collections
import json
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path

from worker.runners import runner_for

ROOT = Path(__file__).resolve().parent.parent
TICK_S = 0.01
OURS = ("engine", "worker", "app", "casadi", "pandas", "plotly", "subprocess", "scipy")


def _where(stack) -> str:
    """The innermost frames of our code or of the libraries it calls, innermost first."""
    names = []
    for frame in stack:
        path = frame.filename.replace("\\", "/")
        short = path.split("site-packages/")[-1].split(str(ROOT).replace("\\", "/") + "/")[-1]
        if short.split("/")[0] in OURS or short.startswith(OURS):
            names.append(f"{short}:{frame.name}")
    return " <- ".join(reversed(names[-3:])) if names else "(other)"


class Sampler:
    def __init__(self, thread_id: int):
        self.thread_id, self.stop = thread_id, False
        self.samples: list[tuple[float, str]] = []
        self.longest_hold = (0.0, "")

    def run(self) -> None:
        while not self.stop:
            t0 = time.monotonic()
            frame = sys._current_frames().get(self.thread_id)
            where = _where(traceback.extract_stack(frame)) if frame else "(none)"
            self.samples.append((t0, where))
            time.sleep(TICK_S)
            late = time.monotonic() - t0 - TICK_S
            if late > self.longest_hold[0]:
                self.longest_hold = (late, where)


def main() -> None:
    kind = sys.argv[1] if len(sys.argv) > 1 else "simulate"
    example = sys.argv[2] if len(sys.argv) > 2 else "small_launcher_2stage.json"
    dof = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    content = json.loads((ROOT / "examples" / example).read_text())
    calls = [time.monotonic()]

    def callback(*_args, **_kw):
        calls.append(time.monotonic())
        return False

    sampler = Sampler(threading.get_ident())
    threading.Thread(target=sampler.run, daemon=True).start()
    options = {"dof": dof} if kind == "simulate" else {}
    with tempfile.TemporaryDirectory() as out:
        runner_for(kind)(content, options, Path(out), progress=callback, should_cancel=callback)
    calls.append(time.monotonic())
    sampler.stop = True
    t0 = calls[0]
    gaps = sorted(((b - a, a) for a, b in zip(calls, calls[1:], strict=False)), reverse=True)
    print(f"{kind} {example} dof {dof}: {calls[-1] - t0:.1f} s, {len(calls) - 2} callbacks")
    for gap, start in gaps[:3]:
        seen = collections.Counter(w for t, w in sampler.samples if start <= t <= start + gap)
        total = sum(seen.values()) or 1
        print(f"  no callback for {gap:.1f} s from t = {start - t0:.1f} s:")
        for where, n in seen.most_common(4):
            print(f"    {n / total * gap:6.1f} s  {where}")
    hold, where = sampler.longest_hold
    print(f"  longest GIL hold {hold:.2f} s in {where}")
    print(f"  ratio longest GIL hold / longest callback gap: {hold / gaps[0][0]:.3f}")


if __name__ == "__main__":
    main()
