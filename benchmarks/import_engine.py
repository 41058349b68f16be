"""Cost of ``import engine``: the facade's own import time (``-X importtime``, cumulative, in a
fresh interpreter each run) and the modules it loads, against the facade of a base revision
(``git show BASE:engine/__init__.py``) run alternately in the same process. Prints figures and
the ratio; asserts nothing.

    .venv/bin/python benchmarks/import_engine.py [--base main] [--runs 15]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBE = ("import sys, engine; "
         "print(len([m for m in sys.modules if m.split('.')[0] == 'engine']), "
         "'numpy' in sys.modules, 'casadi' in sys.modules)")


def once(path: Path) -> tuple[float, str]:
    """(cumulative import time of ``engine`` [ms], the probe's line) with ``path`` first on
    the import path."""
    env = dict(os.environ, PYTHONPATH=str(path))
    proc = subprocess.run([sys.executable, "-X", "importtime", "-c", PROBE], env=env,
                          capture_output=True, text=True, check=True, cwd=path)
    line = next(ln for ln in proc.stderr.splitlines() if ln.rstrip().endswith("| engine"))
    return int(line.split("|")[1]) / 1e3, proc.stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="main", help="git revision of the baseline facade")
    ap.add_argument("--runs", type=int, default=15)
    args = ap.parse_args()
    text = subprocess.run(["git", "show", f"{args.base}:engine/__init__.py"], cwd=ROOT,
                          capture_output=True, text=True, check=True).stdout
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        (base / "engine").mkdir()
        (base / "engine" / "__init__.py").write_text(text)
        times: dict[str, list[float]] = {"this tree": [], f"{args.base}": []}
        probes: dict[str, str] = {}
        for _ in range(args.runs):  # alternate, so a load change on the machine hits both
            for label, path in (("this tree", ROOT), (args.base, base)):
                ms, probes[label] = once(path)
                times[label].append(ms)
    for label, ts in times.items():
        n, numpy, casadi = probes[label].split()
        print(f"{label:>12}: import engine {statistics.median(ts):6.2f} ms median of "
              f"{len(ts)} (min {min(ts):.2f}); engine modules loaded {n}, numpy {numpy}, "
              f"casadi {casadi}")
    ratio = statistics.median(times["this tree"]) / statistics.median(times[args.base])
    print(f"ratio this tree / {args.base}: {ratio:.2f}")


if __name__ == "__main__":
    main()
