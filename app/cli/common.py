"""What every ``ascent`` subcommand shares: reading the scenario file and the output folder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

OUT_HELP = "output directory (default out/<scenario name>)"


def load(path: str):
    """The scenario in ``path``; its problems on stderr and exit status 2 otherwise."""
    from engine.spec import ScenarioError, load_scenario

    try:
        return load_scenario(path)
    except ScenarioError as err:
        print(f"{path}: {err}", file=sys.stderr)
        raise SystemExit(2) from None


def out_dir(args: argparse.Namespace, scn, suffix: str = "") -> Path:
    """``--out``, or ``out/<scenario name><suffix>`` (the name made a safe folder name)."""
    if args.out:
        return Path(args.out)
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in scn.name).strip(".")
    return Path("out") / f"{safe or 'scenario'}{suffix}"
