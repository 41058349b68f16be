"""``ascent loads FILE --out DIR [--dof 3]``: simulate, then the station loads, gust cases,
combined loads and load indicators; writes loads.parquet, envelopes.parquet, stations.csv,
summary.json (the loads summary), trajectory.parquet, trajectory.csv and report.html.

Exit status 1 when a load indicator (or the Q-alpha indicator) exceeds 1.0, a failed
requirement, or when the run fails; 0 otherwise.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from app.cli.common import OUT_HELP, load, out_dir
from app.progress import TerminalProgress


def _fmt(v, spec: str = ".4f") -> str:
    return "-" if v is None else format(v, spec)


def _critical_text(summary: dict) -> str:
    crit = summary.get("critical")
    if crit is None:
        return "no allowables: no load indicator"
    when = f"t = {crit['time_s']:.1f} s" + (f" ({crit['label']})" if crit.get("label") else "")
    case = f"gust case {crit['gust_case']!r}" if crit.get("gust_case") else "no gust case"
    return (f"max load indicator {summary['max_indicator']:.4f} at station "
            f"{crit['station_m']:.2f} m, {when}, {case}, {crit.get('kind') or '-'}; margin of "
            f"safety {_fmt(crit.get('margin_of_safety'), '+.3f')}")


def _text(summary: dict) -> str:
    """The console and report text: critical point, Q-alpha, verdicts."""
    lines = [_critical_text(summary)]
    qa = summary.get("max_qalpha") or {}
    lines.append(f"Q-alpha indicator {_fmt(summary.get('qalpha_indicator'))} (max Q-alpha "
                 f"{qa.get('value_Pa_deg', 0.0):.0f} Pa*deg at {qa.get('time_s', 0.0):.1f} s)")
    for v in summary.get("verdicts", []):
        lines.append(f"  {v['name']}: {v['expression']} "
                     f"{'met' if v['passed'] else 'FAILED'} (margin {_fmt(v['margin'])})")
    return "\n".join(lines)


def _stations_text(summary: dict) -> str:
    head = (f"{'station (m)':>11} {'indicator':>9} {'MS':>8} {'t (s)':>7}  {'kind':<17} "
            "gust case / analysis time")
    rows = [head]
    for r in summary.get("stations", []):
        if r["peak_indicator"] is None:
            continue
        rows.append(f"{r['station_m']:11.3f} {r['peak_indicator']:9.4f} "
                    f"{_fmt(r['margin_of_safety'], '+8.3f')} {r['time_s']:7.1f}  "
                    f"{r['kind']:<17} {r['gust_case'] or '-'} / {r['label'] or '-'}")
    return "\n".join(rows)


def _simulate(scn, dof: int, bar):
    from engine import simulate, simulate6

    return (simulate6 if dof == 6 else simulate)(scn, progress=lambda f, m: bar(0.8 * f, m))


def cmd_loads(args: argparse.Namespace) -> int:
    from app.cli.audit import audit_lines
    from engine import compute_loads

    scn = load(args.file)
    if scn.loads is None:
        print(f"{args.file}: no 'loads' section; nothing to compute", file=sys.stderr)
        return 2
    out = out_dir(args, scn, "-loads")
    bar = TerminalProgress(f"loads {scn.name} ({args.dof}-DoF)", enabled=not args.quiet)
    try:
        traj = _simulate(scn, args.dof, bar)
        res = compute_loads(scn, traj, progress=lambda f, m: bar(0.8 + 0.2 * f, m))
    except (FloatingPointError, ValueError, InterruptedError) as err:
        bar.close()
        print(f"loads of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    written = _write(out, scn, traj, res, args.dof)
    print(f"trajectory status {traj.status}, {res.summary['n_times']} analysis times x "
          f"{res.summary['n_stations']} stations")
    print(_text(res.summary))
    print("\n".join(audit_lines(res.summary.get("audit"))))
    for p in written:
        print(f"wrote {p}")
    failed = [v for v in res.summary.get("verdicts", []) if not v["passed"]]
    return 1 if failed else 0


def _write(out: Path, scn, traj, res, dof: int) -> list[Path]:
    """The loads files, the trajectory (Parquet with units, CSV) and report.html."""
    import pyarrow.parquet as pq

    from engine import write_parquet
    from presentation.figures.loads import loads_figures
    from presentation.report import write_report

    paths = res.save(out)
    series = write_parquet(traj.series(), traj.units, out / "trajectory.parquet",
                           traj.descriptions)
    csv = out / "trajectory.csv"
    traj.to_pandas().to_csv(csv, index=False)
    figures = loads_figures(pq.read_table(paths["parquet"]).to_pydict(),
                            pq.read_table(paths["envelopes"]).to_pydict(), res.summary)
    s = res.summary
    card = {**traj.summary, "max load indicator": s["max_indicator"],
            "min margin of safety": s["min_margin_of_safety"],
            "Q-alpha indicator": s["qalpha_indicator"],
            "combination rule": s["combination_rule"]}
    report = write_report(out / "report.html", f"{scn.name}: ascent loads ({dof}-DoF trajectory)",
                          {k: v.tolist() for k, v in traj.series().items()}, traj.units,
                          traj.events, card,
                          extra_sections=[("Load indicators", _text(s)),
                                          ("Peak indicator per station", _stations_text(s))],
                          extra_figures=figures)
    return [paths["parquet"], paths["envelopes"], paths["stations"], paths["summary"], series,
            csv, report]


def add_loads_command(sub) -> None:

    p = sub.add_parser("loads", help="station loads, gust cases, combined loads and load "
                       "indicators along the simulated ascent")
    p.add_argument("file", help="scenario file with a 'loads' section")
    p.add_argument("--out", default=None, help=f"{OUT_HELP[:-1]}-loads)")
    p.add_argument("--dof", type=int, default=3, choices=(3, 6),
                   help="trajectory: 3-DoF (default) or 6-DoF closed loop (the side force "
                   "still follows loads.trim, not the 6-DoF TVC history)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_loads)
