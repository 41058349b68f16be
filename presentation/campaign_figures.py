"""The figures of a finished Monte Carlo campaign (its dashboard and its report.html), from its
files.

The aggregation builds them once, for both, and stores them gzipped as the artifact
``CAMPAIGN_FIGURES``; the route answers those bytes, and builds (then keeps in memory) only the
figures of a campaign stored without them. Building them (Plotly's graph objects) takes
seconds for a campaign of a hundred samples, too long for every visit.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from presentation.dashboard import FIGURES_VERSION, Figures, compress, encode

CAMPAIGN_FIGURES = f"montecarlo-figures-v{FIGURES_VERSION}.json.gz"
NEEDED = ("samples.parquet", "envelopes.parquet", "summary.json")


def campaign_inputs(files: Mapping[str, Path]) -> tuple[dict, dict[str, str], dict, dict]:
    """(samples, units, summary, envelopes) of a campaign whose files are ``files`` (artifact
    name -> path): column lists, the unit of each column and envelope channel, summary.json."""
    import pyarrow.parquet as pq

    samples, envelopes = (pq.read_table(files[n]) for n in ("samples.parquet",
                                                            "envelopes.parquet"))
    units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in samples.schema}
    for f in envelopes.schema:
        units[f.name.rsplit(".p", 1)[0]] = (f.metadata or {}).get(b"unit", b"").decode()
    summary = json.loads(files["summary.json"].read_text())
    return samples.to_pydict(), units, summary, envelopes.to_pydict()


def campaign_figures(files: Mapping[str, Path], outputs: Sequence[str] | None) -> Figures:
    """``[(title, figure)]`` of the campaign (``presentation.figures.montecarlo.montecarlo_figures``
    of the scenario's ``dispersions.report_outputs``, or the default outputs)."""
    from presentation.figures.montecarlo import montecarlo_figures

    table, units, summary, envelopes = campaign_inputs(files)
    return montecarlo_figures(table, units, summary, envelopes, outputs or None)


def report_outputs(content: Mapping[str, Any] | None) -> list[str] | None:
    """The outputs a scenario's campaign reports (``dispersions.report_outputs``)."""
    return ((content or {}).get("dispersions") or {}).get("report_outputs") or None


def write_campaign_figures(out_dir: Path, figures: Figures) -> Path:
    path = Path(out_dir) / CAMPAIGN_FIGURES
    path.write_bytes(compress(encode(figures)))
    return path


def write_report(out_dir: Path, title: str, outputs: Sequence[str] | None
                 ) -> tuple[Path, Figures]:
    """The campaign's report.html in ``out_dir``, from its files; returns its path and the
    figures it holds (the dashboard's)."""
    from presentation.report_montecarlo import write_montecarlo_report

    files = {name: Path(out_dir) / name for name in NEEDED}
    figures = campaign_figures(files, outputs)
    summary = json.loads(files["summary.json"].read_text())
    return write_montecarlo_report(Path(out_dir) / "report.html", title, summary, figures), figures
