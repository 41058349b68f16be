"""The ``ascent`` command line: validate, schema, simulate, demo."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from app.progress import TerminalProgress

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _load(path: str):
    from engine.spec import ScenarioError, load_scenario

    try:
        return load_scenario(path)
    except ScenarioError as err:
        print(f"{path}: {err}", file=sys.stderr)
        raise SystemExit(2) from None


def cmd_validate(args: argparse.Namespace) -> int:
    scn = _load(args.file)
    print(f"{args.file}: valid scenario '{scn.name}' ({len(scn.mission.phases)} phases, "
          f"hash {scn.content_hash()[:12]})")
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    from engine.spec import json_schema

    print(json.dumps(json_schema(), indent=2))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    scn = _load(args.file)
    if args.dof != 3:
        print("only --dof 3 is available in this version", file=sys.stderr)
        return 2
    return _simulate_to(scn, Path(args.out), quiet=args.quiet)


def _simulate_to(scn, out: Path, quiet: bool = False) -> int:
    from app.report import write_report
    from engine.simulation.run import simulate

    bar = TerminalProgress(f"simulate {scn.name}", enabled=not quiet)
    try:
        res = simulate(scn, progress=bar)
    except (FloatingPointError, ValueError, InterruptedError) as err:
        bar.close()
        print(f"simulation of '{scn.name}' failed: {err}", file=sys.stderr)
        return 1
    bar.close()
    paths = res.save(out)
    series = {k: v.tolist() for k, v in res.series().items()}
    write_report(out / "report.html", f"{scn.name}: 3-DoF simulation", series, res.units,
                 res.events, res.summary)
    inj = res.summary["injection"]
    print(f"status {res.status}; injection at {inj['time_s']:.1f} s: perigee "
          f"{inj['perigee_alt_m'] / 1e3:.1f} km, apogee {inj['apogee_alt_m'] / 1e3:.1f} km, "
          f"inclination {inj['inclination_deg']:.3f} deg")
    for key in ("parquet", "csv", "summary"):
        print(f"wrote {paths[key]}")
    print(f"wrote {out / 'report.html'}")
    return 0 if res.status == "completed" else 1


def cmd_demo(args: argparse.Namespace) -> int:
    """Simulate the bundled two-stage example and write its report."""
    scn = _load(str(EXAMPLES / "small_launcher_2stage.json"))
    return _simulate_to(scn, Path(args.out), quiet=args.quiet)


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
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--dof", type=int, default=3, choices=(3, 6))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("demo", help="simulate the bundled two-stage example")
    p.add_argument("--out", default="var/demo", help="output directory (default var/demo)")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_demo)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    return int(args.func(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
