"""``ascent linearize FILE --out DIR``: linear models along the 6-DoF trajectory, margins,
verification; writes linear_models.mat/.npz, jacobian_models.mat/.npz, summary.json and
report.html."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from app.cli.common import OUT_HELP, load, out_dir
from app.progress import TerminalProgress


def _text(summary: dict) -> str:
    lines = [f"{'t (s)':>7} {'GM low':>8} {'GM high':>8} {'PM (deg)':>9} {'stable':>7}"]
    for p in summary["points"]:
        gm = p.get("gain_margin_db") or [None, None]
        cells = [f"{v:8.2f}" if isinstance(v, (int, float)) else f"{'-':>8}" for v in gm]
        pm = p.get("phase_margin_deg")
        lines.append(f"{p['time_s']:7.1f} {cells[0]} {cells[1]} "
                     f"{pm if pm is None else round(pm, 2)!s:>9} {p['stable']!s:>7}"
                     + "".join(f"  [{n}]" for n in p.get("notes", [])))
    for f in summary["frozen_point"]:
        row = {r["dt_s"]: r["error"] for r in f["table"]}
        lines.append(f"frozen point t={f['time_s']:.1f} s ({f['model']}): "
                     + ", ".join(f"dt {k:g} s: {v:.2%}" for k, v in row.items() if v is not None)
                     + (f" ({f['note']})" if f.get("note") else ""))
    if summary.get("ltv"):
        m = summary["ltv"]["metrics"].get("theta", {})
        lines.append(f"LTV closed loop {summary['ltv']['t_start_s']:.1f}-"
                     f"{summary['ltv']['t_end_s']:.1f} s: theta max error "
                     f"{m.get('max_abs', float('nan')):.3g} rad ({m.get('relative')} relative)")
    lines += [f"note: {n}" for n in summary.get("notes", [])]
    return "\n".join(lines)


def cmd_linearize(args: argparse.Namespace) -> int:
    from engine import linearize

    scn = load(args.file)
    out = out_dir(args, scn, "-linearize")
    times = [float(v) for v in args.times.split(",")] if args.times else None
    bar = TerminalProgress(f"linearize {scn.name}", enabled=not args.quiet)
    try:
        traj = None
        if args.trajectory:
            from engine import load_trajectory

            traj = load_trajectory(scn, args.trajectory)
        res = linearize(scn, times=times, step_s=args.step, events=args.events,
                        verify=not args.no_verify, progress=bar, trajectory=traj)
    except (ValueError, FloatingPointError, InterruptedError) as err:
        bar.close()
        print(f"linearization of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    paths = res.save(out)
    summary = json.loads(paths["summary"].read_text())
    _report(out / "report.html", scn.name, res)
    print(_text(summary))
    for p in paths.values():
        print(f"wrote {p}")
    print(f"wrote {out / 'report.html'}")
    return 0


def _report(path: Path, name: str, res) -> None:
    import plotly.io as pio

    from presentation.figures.linearization import figures_of

    parts = [f"<h1>{name}: linearization</h1>"]
    for title, fig in figures_of(res.summary()).items():
        parts.append(f"<h2>{title}</h2>" + pio.to_html(fig, full_html=False,
                                                       include_plotlyjs=len(parts) == 1))
    path.write_text("<!doctype html><html><head><meta charset='utf-8'></head><body>"
                    + "\n".join(parts) + "</body></html>")


def add_linearize_command(sub) -> None:

    p = sub.add_parser("linearize", help="linear models, margins and their verification along "
                       "the 6-DoF trajectory")
    p.add_argument("file")
    p.add_argument("--out", default=None, help=f"{OUT_HELP[:-1]}-linearize)")
    p.add_argument("--step", type=float, default=5.0, help="points every STEP s from lift-off "
                   "to the end of the last gimballed burn (default 5)")
    p.add_argument("--times", default=None, help="comma-separated times instead (s)")
    p.add_argument("--events", action="store_true", default=True,
                   help="add the event times (the default)")
    p.add_argument("--no-events", dest="events", action="store_false",
                   help="only the time grid, no event points")
    p.add_argument("--no-verify", action="store_true", help="skip the verification")
    p.add_argument("--trajectory", default=None,
                   help="the output directory of an 'ascent simulate FILE --dof 6' run to "
                   "linearize along (default: fly the 6-DoF first)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_linearize)
