"""``ascent robust FILE --samples N --out DIR``: stability margins under the scenario's
uncertain fields at the points of interest; writes robust.parquet, nichols.parquet,
worst_cases.json, summary.json, worst_case_models.npz/.mat, the worst case's
trajectory.parquet and, with the presentation layer's robust report, report.html."""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from app.cli.common import OUT_HELP, load, out_dir
from app.progress import TerminalProgress


def _fmt(v) -> str:
    return f"{v:9.3f}" if isinstance(v, int | float) and math.isfinite(v) else f"{'-':>9}"


def _text(res) -> str:
    s = res.summary
    lines = [f"{s['points']} points x {s['samples']} samples, parameters: "
             + ", ".join(p["path"] for p in s["parameters"]),
             f"{'margin':<16}{'nominal':>9}{'p1':>9}{'p50':>9}{'worst':>9}  at t (s)"]
    for k, m in s["margins"].items():
        pc, wc = m.get("percentiles", {}), m.get("worst_case") or {}
        lines.append(f"{k:<16}{_fmt(m.get('nominal_worst'))}{_fmt(pc.get('p1'))}"
                     f"{_fmt(pc.get('p50'))}{_fmt(wc.get('value'))}  "
                     + (f"{wc['time_s']:.1f}" if wc else "-"))
    lines += [_verdict_line(v) for v in res.verdicts]
    lines += [f"note: {n}" for n in res.notes]
    return "\n".join(lines)


def _verdict_line(v: dict) -> str:
    """The requirement's verdict first (the worst case bounds the box: passing there is met),
    then the worst case's margin and the samples' probability with its own verdict."""
    head = f"requirement {v['name']}: {v['expression']}: "
    if v.get("verdict") == "error":
        return head + f"error: {v.get('message')}"
    wc = v.get("worst_case") or {}
    parts = [f"worst case {'met' if wc.get('passed') else 'not met'}"
             + (f", margin {wc['margin']:.4g} {wc.get('unit') or ''}".rstrip()
                if isinstance(wc.get("margin"), float) else "")]
    prob, ci = v.get("probability"), v.get("interval_95")
    if isinstance(prob, float):
        parts.append(f"samples P = {prob:.3f}"
                     + (f" [{ci[0]:.3f}, {ci[1]:.3f}] (95 %)" if ci else "")
                     + f", {v['verdict']} at P >= {v.get('required')}")
    return head + ("met" if v.get("passed") else "not met") + " (" + "; ".join(parts) + ")"


def write_report(path: Path, res) -> Path | None:
    """report.html from the presentation layer's robust report
    (``presentation.report_robust.robust_report(result) -> str``), once it is there."""
    try:
        from presentation.report_robust import robust_report
    except ImportError:
        return None
    path.write_text(robust_report(res))
    return path


def cmd_robust(args: argparse.Namespace) -> int:
    # one BLAS thread unless the user chose: the analysis's matrices are small (tens of
    # states), OpenBLAS's threads cost more than they give there, and the worst-case searches
    # already use the second core as a process (``engine.robust.split``); read when numpy
    # loads, which is below
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from engine import robust_analysis

    scn = load(args.file)
    out = out_dir(args, scn, "-robust")
    times = [float(v) for v in args.times.split(",")] if args.times else None
    rob = scn.robust
    samples = args.samples or (rob.samples if rob else 200)
    method = args.method or (rob.method if rob else "lhs")
    seed = args.seed if args.seed is not None else (rob.seed if rob else 0)
    bar = TerminalProgress(f"robust {scn.name}", enabled=not args.quiet)
    try:
        res = robust_analysis(scn, samples=samples, times=times, seed=seed, method=method,
                     worst_case=not args.no_worst_case, verify=not args.no_verify,
                     rerun=not args.no_rerun, progress=bar)
    except (ValueError, FloatingPointError, InterruptedError) as err:
        bar.close()
        print(f"robust analysis of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    paths = res.write(out)
    report = write_report(out / "report.html", res)
    print(_text(res))
    for p in paths + ([report] if report else []):
        print(f"wrote {p}")
    return 0


def add_robust_command(sub) -> None:
    p = sub.add_parser("robust", help="stability margins under uncertainty: sampled, worst "
                       "cases, requirement verdicts")
    p.add_argument("file")
    p.add_argument("--out", default=None, help=f"{OUT_HELP[:-1]}-robust)")
    p.add_argument("--samples", type=int, default=None,
                   help="samples per point (default robust.samples, else 200)")
    p.add_argument("--times", default=None, help="comma-separated times (s); default the "
                   "linearization grid (every 5 s and the events over the gimballed burns)")
    p.add_argument("--seed", type=int, default=None, help="seed (default robust.seed, else 0)")
    p.add_argument("--method", choices=("lhs", "random"), default=None,
                   help="sampling (default robust.method, else lhs)")
    p.add_argument("--no-worst-case", action="store_true", help="skip the worst-case search")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the frozen-point check of the worst-case models")
    p.add_argument("--no-rerun", action="store_true",
                   help="skip the 6-DoF flight of the worst case")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_robust)
