"""Make the documentation's figures with the tool itself.

Runs the CLI on the bundled examples (as the tutorials do), then takes a screenshot of one
figure of each ``report.html`` with Playwright and the system Chromium, and writes them as
small PNGs into ``docs/img/``. Plotly's static export (kaleido) would do as well where it
installs; a screenshot needs nothing beyond the test extra.

    python docs/make_figures.py [--runs DIR] [--skip-runs]

``--runs`` keeps the CLI's outputs (default ``var/docfigs``); ``--skip-runs`` reuses them.
"""

from __future__ import annotations

import argparse
import io
import logging
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMG = ROOT / "docs" / "img"
CHROMIUM = "/usr/bin/chromium"
EX = "examples/small_launcher_2stage.json"

# (run directory, CLI arguments after the command's file)
RUNS = {
    "sim3": ["simulate", EX],
    "sim6": ["simulate", EX, "--dof", "6"],
    "opt": ["optimize", EX],
    "loads": ["loads", EX],
    "mc": ["montecarlo", "examples/small_launcher_montecarlo.json", "--samples", "40",
           "--seed", "1"],
    "lin": ["linearize", EX, "--trajectory", "{runs}/sim6"],
}

# (image name, run, the figure's index in the report's order)
SHOTS = [
    ("simulate-altitude-velocity", "sim3", 0),
    ("simulate-q-qalpha", "sim3", 3),
    ("sixdof-tvc", "sim6", 11),
    ("optimize-attitude", "opt", 5),
    ("linearize-margins", "lin", 0),
    ("montecarlo-injection", "mc", 2),
    ("loads-indicator", "loads", 6),
    ("loads-bending-envelope", "loads", 2),
]

log = logging.getLogger("make_figures")


def run_cli(runs: Path) -> None:
    for name, args in RUNS.items():
        args = [a.format(runs=runs) for a in args]
        cmd = [sys.executable, "-m", "app.cli", *args, "--out", str(runs / name)]
        log.info("%s", " ".join(cmd))
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def shoot(runs: Path) -> None:
    from PIL import Image
    from playwright.sync_api import sync_playwright

    IMG.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True,
                                     args=["--no-sandbox", "--disable-background-networking"])
        page = browser.new_page(viewport={"width": 900, "height": 700})
        page.set_default_timeout(180_000)  # a report inlines plotly.js: 5 MB to parse
        shown = None
        for image, run, index in SHOTS:
            if shown != run:
                page.goto((runs / run / "report.html").resolve().as_uri())
                shown = run
            plot = page.locator(".plotly-graph-div").nth(index)
            plot.scroll_into_view_if_needed()
            plot.locator(".main-svg").first.wait_for()
            page.wait_for_timeout(500)
            png = plot.screenshot()
            small = Image.open(io.BytesIO(png)).convert("RGB").quantize(colors=64)
            target = IMG / f"{image}.png"
            small.save(target, optimize=True)
            log.info("wrote %s (%d kB)", target.relative_to(ROOT), target.stat().st_size // 1024)
        browser.close()


def main() -> int:
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, default=ROOT / "var" / "docfigs")
    ap.add_argument("--skip-runs", action="store_true")
    args = ap.parse_args()
    if not args.skip_runs:
        run_cli(args.runs)
    shoot(args.runs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
