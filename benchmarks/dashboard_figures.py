"""Server side of a dashboard's first draw: building its figures vs answering the stored ones.

A finished job now stores the figures of its dashboard's first draw (simulate, optimize, loads,
linearize: ``figures-<n>-v<k>.json.gz``; Monte Carlo: ``montecarlo-figures-v<k>.json.gz``),
and the routes answer those bytes. For each result type this runs the job's files into a
temporary folder once, then times, in this process:
- ``build``: the figures built from the files and JSON-encoded, as a route does on a miss
  (the baseline: what every first visit paid before);
- ``stored``: the stored file read and gunzipped, as a route does on a first visit now;
and prints both, their ratio, and the sizes (JSON and gzipped). Under load the absolute times
move; the ratio is the figure. Asserts nothing.

    .venv/bin/python benchmarks/dashboard_figures.py [--samples 40] [--repeat 3]
        [--types simulate,loads,linearize,montecarlo]
"""

from __future__ import annotations

import argparse
import gzip
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT)]

from presentation import campaign_figures, dashboard  # noqa: E402

EXAMPLE = ROOT / "examples" / "small_launcher_2stage.json"
MC_EXAMPLE = ROOT / "examples" / "small_launcher_montecarlo.json"


def _run(job_type: str, out: Path, options: dict) -> dict:
    from worker.runners import runner_for

    content = json.loads(EXAMPLE.read_text())
    res = runner_for(job_type)(content, options, out, progress=lambda f, m: None,
                               should_cancel=lambda: False)
    return res.summary


def _montecarlo(out: Path, samples: int) -> None:
    from app.cli import main

    rc = main(["montecarlo", str(MC_EXAMPLE), "--samples", str(samples), "--seed", "3",
               "--out", str(out), "--quiet"])
    if rc:
        raise SystemExit(f"montecarlo exited {rc}")
    content = json.loads(MC_EXAMPLE.read_text())
    # what the aggregation of a service campaign stores (the CLI writes its report only)
    figures = campaign_figures.campaign_figures(
        {n: out / n for n in campaign_figures.NEEDED}, campaign_figures.report_outputs(content))
    campaign_figures.write_campaign_figures(out, figures)


def _builder(job_type: str, out: Path, summary: dict, content: dict):
    files = {p.name: p for p in out.iterdir() if p.is_file()}
    if job_type == "montecarlo":
        outputs = campaign_figures.report_outputs(content)
        return (lambda: dashboard.encode(campaign_figures.campaign_figures(files, outputs)),
                out / campaign_figures.CAMPAIGN_FIGURES)
    limits = dashboard.path_limits(content)

    def build() -> bytes:
        return dashboard.encode(dashboard.result_figures(
            job_type, files, summary, limits, None, None, dashboard.FIRST_POINTS, {}))
    return build, out / dashboard.artifact_name(dashboard.FIRST_POINTS)


def _best(fn, repeat: int) -> tuple[float, object]:
    times, value = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - started)
    return min(times), value


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=40, help="Monte Carlo samples")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--types", default="simulate,loads,linearize,montecarlo")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for job_type in args.types.split(","):
            out = Path(tmp) / job_type
            out.mkdir()
            started = time.perf_counter()
            if job_type == "montecarlo":
                _montecarlo(out, args.samples)
                summary, content = {}, json.loads(MC_EXAMPLE.read_text())
            else:
                options = {"step_s": 50.0} if job_type == "linearize" else {}
                summary, content = _run(job_type, out, options), json.loads(EXAMPLE.read_text())
            ran = time.perf_counter() - started
            build, stored_path = _builder(job_type, out, summary, content)
            t_build, body = _best(build, args.repeat)
            t_stored, _ = _best(lambda p=stored_path: gzip.decompress(p.read_bytes()),
                                args.repeat)
            stored = gzip.decompress(stored_path.read_bytes())
            same = "same bytes" if stored == body else "DIFFERENT bytes"
            rows.append((job_type, ran, t_build, t_stored, len(body),
                         stored_path.stat().st_size, same))
    print(f"{'result':<11} {'job s':>7} {'build ms':>9} {'stored ms':>9} {'ratio':>7} "
          f"{'JSON kB':>8} {'gzip kB':>8}")
    for job_type, ran, t_build, t_stored, size, gz, same in rows:
        print(f"{job_type:<11} {ran:7.1f} {t_build * 1e3:9.1f} {t_stored * 1e3:9.1f} "
              f"{t_build / t_stored:6.0f}x {size / 1e3:8.1f} {gz / 1e3:8.1f}  {same}")
    print(f"median build/stored ratio: "
          f"{statistics.median(r[2] / r[3] for r in rows):.0f}x (best of {args.repeat})")


if __name__ == "__main__":
    main()
