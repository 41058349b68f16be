"""The ``ascent`` command line: validate, schema, simulate, demo, montecarlo, serve, api, worker,
reaper; optimize, linearize, loads, admin and remote live in their own modules."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from app.cli.common import OUT_HELP, load, out_dir
from app.progress import TerminalProgress

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def cmd_validate(args: argparse.Namespace) -> int:
    scn = load(args.file)
    print(f"{args.file}: valid scenario '{scn.name}' ({len(scn.mission.phases)} phases, "
          f"hash {scn.content_hash()[:12]})")
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    from engine.spec import json_schema

    print(json.dumps(json_schema(), indent=2))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    scn = load(args.file)
    return _simulate_to(scn, out_dir(args, scn, "" if args.dof == 3 else "-6dof"),
                        quiet=args.quiet, dof=args.dof)


def _simulate_to(scn, out: Path, quiet: bool = False, dof: int = 3) -> int:
    from app.cli.audit import audit_lines, km, requirement_lines
    from engine import simulate, simulate6
    from presentation.report import write_report

    bar = TerminalProgress(f"simulate {scn.name} ({dof}-DoF)", enabled=not quiet)
    try:
        res = (simulate6 if dof == 6 else simulate)(scn, progress=bar)
    except (FloatingPointError, ValueError, InterruptedError) as err:
        bar.close()
        print(f"simulation of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    paths = res.save(out)
    series = {k: v.tolist() for k, v in res.series().items()}
    write_report(out / "report.html", f"{scn.name}: {dof}-DoF simulation", series, res.units,
                 res.events, res.summary)
    inj = res.summary["injection"]
    inc = inj["inclination_deg"]
    print(f"status {res.status}; injection at {inj['time_s']:.1f} s: perigee "
          f"{km(inj['perigee_alt_m'])}, apogee {km(inj['apogee_alt_m'])}, inclination "
          f"{'undefined' if inc is None else f'{inc:.3f} deg'}")
    if dof == 6:
        margin = res.summary["guidance_margin_s"]
        print(f"max TVC deflection {res.summary['max_tvc_deflection_deg']:.2f} deg, rate "
              f"{res.summary['max_tvc_rate_deg_s']:.1f} deg/s; guidance margin "
              f"{'none (nothing guides)' if margin is None else f'{margin:.1f} s'}")
    print("\n".join(audit_lines(res.summary.get("audit"))
                    + requirement_lines(res.summary.get("requirements"))))
    for key in ("parquet", "csv", "mat", "summary"):
        print(f"wrote {paths[key]}")
    print(f"wrote {out / 'report.html'}")
    return 0 if res.status == "completed" else 1


def cmd_demo(args: argparse.Namespace) -> int:
    """Simulate the bundled two-stage example and write its report."""
    scn = load(str(EXAMPLES / "small_launcher_2stage.json"))
    return _simulate_to(scn, Path(args.out), quiet=args.quiet)


def cmd_serve(args: argparse.Namespace) -> int:
    """Embedded mode: migrate, bootstrap, uvicorn (``--workers`` processes) plus one Celery
    worker subprocess. SIGTERM stops it as Ctrl-C does (uvicorn re-raises the signal once it
    has shut down): the worker is stopped before the command returns, so no process outlives
    it."""
    import signal

    from app.serve import prepare, run_api, start_worker, stop_worker
    from app.services.bootstrap import ensure_admin
    from contract.settings import get_settings

    settings = get_settings()
    prepare(settings)
    from storage.db import make_engine

    engine = make_engine(settings.database_url)
    token = ensure_admin(engine, settings.secret)
    engine.dispose()
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    worker = start_worker(settings)
    try:
        if token:
            print("Created the local admin and loaded the example scenarios. Sign in (once) at:")
            print(f"    http://{args.host}:{args.port}/api/v1/auth/token-login?token={token}")
        # flushed at once: a pipe (a service manager, a log collector) buffers until exit
        print(f"Ascent API on http://{args.host}:{args.port}/api/v1 (docs at /docs); Ctrl-C "
              "or SIGTERM stops.", flush=True)
        run_api(settings, args.host, args.port, args.workers)
    except KeyboardInterrupt:
        pass
    finally:
        stop_worker(worker, settings.shutdown_grace_s)
    return 0


def cmd_api(args: argparse.Namespace) -> int:
    """The API alone (distributed mode); migrates first."""
    from app.serve import prepare, run_api
    from contract.settings import get_settings

    settings = get_settings()
    prepare(settings)
    run_api(settings, args.host, args.port, args.workers)
    return 0


def cmd_worker(args: argparse.Namespace) -> int:
    """A Celery worker alone (runs the reaper in a thread as well)."""
    import os

    from app.serve import worker_command
    from contract.settings import get_settings

    cmd = worker_command(get_settings(), args.concurrency, args.pool)
    os.execv(cmd[0], cmd)
    return 0


def cmd_reaper(args: argparse.Namespace) -> int:
    """Re-queue or fail the jobs whose heartbeat stopped (once, or every interval): the
    worker's reaper, run as its own process (``python -m worker.reaper``), so that the CLI
    imports nothing of the worker."""
    import os

    cmd = [sys.executable, "-m", "worker.reaper", *(["--once"] if args.once else [])]
    os.execv(cmd[0], cmd)
    return 0


def cmd_montecarlo(args: argparse.Namespace) -> int:
    """``montecarlo FILE --samples N --out DIR`` or ``montecarlo rerun DIR --sample k --out D2``."""
    if args.file == "rerun" and args.dir is not None:
        out = Path(args.out) if args.out else Path(args.dir) / f"sample-{args.sample}"
        return _montecarlo_rerun(Path(args.dir), args.sample, out)
    if args.dir is not None:
        print("usage: ascent montecarlo FILE --out DIR | ascent montecarlo rerun DIR --sample k "
              "--out D2", file=sys.stderr)
        return 2
    scn = load(args.file)
    if scn.dispersions is None:
        print(f"{args.file}: no 'dispersions' section; nothing to disperse", file=sys.stderr)
        return 2
    from app.cli.audit import campaign_lines, orbit_line
    from engine import run_campaign

    bar = TerminalProgress(f"montecarlo {scn.name}", enabled=not args.quiet)
    try:
        res = run_campaign(scn, samples=args.samples, seed=args.seed, progress=bar,
                           workers=args.workers, dof=args.dof,
                           loads=False if args.no_loads else None)
    except (ValueError, InterruptedError) as err:
        bar.close()
        print(f"campaign of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    out = out_dir(args, scn, "-montecarlo")
    paths = res.save(out)
    _montecarlo_report(out, scn)
    summary = res.summary()
    print(f"{summary['samples']} samples ({summary['stop_reason']}): {summary['status_counts']}")
    for line in orbit_line(summary.get("orbit")):
        print(line)
    for r in summary["requirements"]:
        low, high = r["interval_95"]
        print(f"  {r['name']}: P = {r['probability']:.4f} [{low:.4f}, {high:.4f}] "
              f"(required {r['required']}) {r['verdict']}")
    _print_loads(summary)
    print("\n".join(campaign_lines(summary.get("audit"))))
    for key in ("samples", "envelopes", "summary", "campaign", "scenario", "loads_envelope"):
        if key in paths:
            print(f"wrote {paths[key]}")
    print(f"wrote {out / 'report.html'}")
    return 0


def _print_loads(summary: dict) -> None:
    """The campaign's peak load indicator: its percentiles and the critical station."""
    s = (summary.get("outputs") or {}).get("loads.max_indicator")
    if not s or s.get("max") is None:
        return
    pct = s.get("percentiles") or {}
    crit = (summary.get("loads") or {}).get("critical_p99") or {}
    where = f"; p99 peaks at {crit['station_m']:.2f} m" if crit else ""
    print(f"  max load indicator: p50 {pct.get('p50') or 0:.4f}, p99 {pct.get('p99') or 0:.4f},"
          f" max {s['max']:.4f} (sample {s.get('max_sample')}){where}")


def _montecarlo_report(out: Path, scn) -> None:
    from presentation.campaign_figures import write_report

    write_report(out, f"{scn.name}: Monte Carlo campaign", scn.dispersions.report_outputs)


def _montecarlo_rerun(campaign_dir: Path, k: int | None, out: Path) -> int:
    from engine import rerun_sample

    if k is None:
        print("montecarlo rerun: --sample k is required", file=sys.stderr)
        return 2
    try:
        meta = json.loads((campaign_dir / "campaign.json").read_text())
    except (OSError, json.JSONDecodeError) as err:
        print(f"{campaign_dir}: not a campaign directory ({err})", file=sys.stderr)
        return 2
    scn = load(str(campaign_dir / "scenario.json"))
    try:
        res = rerun_sample(scn, k, meta["seed"], samples=meta["n_strata"],
                           compiled=meta["compiled"], dof=int(meta.get("dof", 3)),
                           loads=meta.get("with_loads"))
    except (ValueError, FloatingPointError) as err:
        print(f"re-run of sample {k} failed: {err}", file=sys.stderr)
        return 1
    from app.cli.audit import audit_lines
    from presentation.report import write_report

    paths = res.save(out)
    series = {name: v.tolist() for name, v in res.series().items()}
    write_report(out / "report.html", f"{scn.name}: Monte Carlo sample {k}", series, res.units,
                 res.events, res.summary)
    print(f"sample {k}: status {res.status}; wrote {paths['summary']} and {out / 'report.html'}")
    print("\n".join(audit_lines(res.summary.get("audit"))))
    return 0


def _add_montecarlo_command(sub) -> None:
    p = sub.add_parser("montecarlo", help="run a Monte Carlo campaign, or re-run one sample",
                       description="ascent montecarlo FILE --samples N [--seed S] --out DIR\n"
                       "ascent montecarlo rerun DIR --sample k --out D2",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="scenario file with a 'dispersions' section, or 'rerun'")
    p.add_argument("dir", nargs="?", help="rerun: the campaign's output directory")
    p.add_argument("--samples", type=int, default=None, help="default: dispersions.samples")
    p.add_argument("--seed", type=int, default=None, help="default: dispersions.seed")
    p.add_argument("--sample", type=int, default=None, help="rerun: the sample to re-run")
    p.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    p.add_argument("--dof", type=int, default=3, choices=(3, 6),
                   help="3-DoF, or 6-DoF closed loop (batched)")
    p.add_argument("--no-loads", action="store_true",
                   help="skip the samples' loads (default: computed with a loads section)")
    p.add_argument("--out", default=None,
                   help=f"{OUT_HELP[:-1]}-montecarlo; rerun: DIR/sample-k)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_montecarlo)


def _add_service_commands(sub) -> None:
    for name, func, text in (("serve", cmd_serve, "API and one worker (embedded mode)"),
                             ("api", cmd_api, "the API alone")):
        p = sub.add_parser(name, help=text)
        p.add_argument("--host", default="127.0.0.1")
        p.add_argument("--port", type=int, default=8000)
        p.add_argument("--workers", type=int, default=1,
                       help="API processes (uvicorn's workers; default 1)")
        p.set_defaults(func=func)
    p = sub.add_parser("worker", help="a Celery worker alone")
    p.add_argument("--concurrency", type=int, default=None, help="default: number of cores")
    p.add_argument("--pool", default="prefork", choices=("prefork", "solo", "threads"))
    p.set_defaults(func=cmd_worker)
    p = sub.add_parser("reaper", help="re-queue jobs whose worker was lost")
    p.add_argument("--once", action="store_true")
    p.set_defaults(func=cmd_reaper)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="ascent", description="Launcher trajectory and GNC workbench")
    ap.add_argument("-v", "--verbose", action="store_true", help="log progress details")
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("validate", help="check a scenario file and list every problem")
    p.add_argument("file")
    p.set_defaults(func=cmd_validate)
    p = sub.add_parser("schema", help="print the scenario JSON Schema")
    p.set_defaults(func=cmd_schema)
    p = sub.add_parser("simulate", help="simulate a scenario and write its files")
    p.add_argument("file")
    p.add_argument("--out", default=None, help=f"{OUT_HELP[:-1]}, -6dof for --dof 6)")
    p.add_argument("--dof", type=int, default=3, choices=(3, 6))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("demo", help="simulate the bundled two-stage example")
    p.add_argument("--out", default="var/demo", help="output directory (default var/demo)")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_demo)
    _add_montecarlo_command(sub)
    _add_service_commands(sub)
    from app.cli.optimize import add_optimize_command

    add_optimize_command(sub)
    from app.cli.linearize import add_linearize_command

    add_linearize_command(sub)
    from app.cli.loads import add_loads_command

    add_loads_command(sub)
    from app.cli.robust import add_robust_command

    add_robust_command(sub)
    from app.cli.admin import add_admin_command

    add_admin_command(sub)
    from app.cli.remote import add_remote_command

    add_remote_command(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    return int(args.func(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
