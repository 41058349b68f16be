"""``ascent optimize FILE --out DIR``: optimize the ascent, re-simulate, write the files."""

from __future__ import annotations

import argparse
import html
import json
import sys

from app.cli.common import OUT_HELP, load, out_dir
from app.progress import TerminalProgress


def _tables_text(summary: dict) -> str:
    obj = summary["objective"]
    lines = [f"status {summary['status']} ({summary['ipopt_status']}), "
             f"{summary['iterations']} iterations, {obj['quantity']} {obj['value']:.6g} "
             f"{obj['unit']} ({obj['name']}; NLP objective {summary['objective_scaled']:.6g})",
             f"setup {summary['setup_time_s']:.2f} s, IPOPT {summary['solve_time_s']:.2f} s "
             f"(function evaluations {summary['function_eval_time_s']:.2f} s)",
             f"largest constraint violation {summary['max_constraint_violation_scaled']:.3g} "
             f"scaled ({summary['worst_constraint']}: "
             f"{summary['max_constraint_violation']:.3g} in its own units)"]
    lines += [f"NOT ACCEPTED: {r}" for r in summary.get("rejected", [])]
    lines += ["", "free parameters:"]
    lines += [f"  {k:40s} {v:.6g}" for k, v in summary["parameters"].items()]
    lines += ["", "constraints (value, bounds, active):"]
    for c in summary["constraints"]:
        unit = f" {c['unit']}" if c.get("unit") else ""
        lines.append(f"  {c['name']:40s} {c['value']:.6g}{unit}  [{c['lower']}, {c['upper']}]"
                     f"  {'active' if c['active'] else ''}{' screened' if c.get('screened') else ''}"
                     f"{'' if c['satisfied'] else ' VIOLATED'}")
    lines += [""] + [f"note: {n}" for n in summary.get("notes", [])]
    return "\n".join(lines)


def cmd_optimize(args: argparse.Namespace) -> int:
    from app.cli.audit import audit_lines
    from engine import optimize
    from presentation.report import write_report

    scn = load(args.file)
    out = out_dir(args, scn, "-optimize")
    bar = TerminalProgress(f"optimize {scn.name}", enabled=not args.quiet)
    try:
        res = optimize(scn, method=args.method, progress=bar)
    except (ValueError, FloatingPointError) as err:
        bar.close()
        print(f"optimization of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    res.save(out)
    summary = json.loads((out / "summary.json").read_text())
    tr = res.trajectory
    if tr is not None:
        write_report(out / "report.html", f"{scn.name}: optimized ascent",
                     {k: v.tolist() for k, v in tr.series().items()}, tr.units, tr.events,
                     tr.summary, extra_sections=[("Optimization", _tables_text(summary))])
    print(html.unescape(_tables_text(summary)))
    if "audit" in summary:
        print("\n".join(audit_lines(summary["audit"])))
    print(f"wrote {out / 'optimal_scenario.json'}, {out / 'summary.json'}"
          + (f", {out / 'trajectory.parquet'}, {out / 'report.html'}" if tr is not None else ""))
    return 0 if res.accepted else 1


def add_optimize_command(sub) -> None:

    p = sub.add_parser("optimize", help="optimize the ascent and re-simulate it")
    p.add_argument("file")
    p.add_argument("--out", default=None, help=f"{OUT_HELP[:-1]}-optimize)")
    p.add_argument("--method", choices=("collocation", "multiple_shooting"), default=None,
                   help="default: optimization.transcription.method")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_optimize)
