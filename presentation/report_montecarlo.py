"""Self-contained, offline HTML report of a Monte Carlo campaign (plotly.js inline).

It shares the page machinery (styles, header, tables, figure sections) of ``presentation.report``; its
figures are the campaign dashboard's (``presentation.campaign_figures``), built once for both.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from presentation.report import _esc, _figures_html, _header, _number, _table, html_page


def _overview_rows(summary: Mapping[str, Any]) -> list[tuple[str, str]]:
    counts = summary.get("status_counts") or {}
    return [
        ("Samples", str(summary.get("samples"))),
        ("Stopping", str(summary.get("stop_reason"))),
        ("Sampling", str(summary.get("sampling"))),
        ("Seed", str(summary.get("seed"))),
        ("Status", ", ".join(f"{k}: {v}" for k, v in counts.items()) or "\u2014"),
        ("Fast path (one simulator, p per sample)", str(summary.get("fast_path"))),
        ("Compiled", str(summary.get("compiled"))),
        ("Scenario hash", str(summary.get("scenario_hash", ""))[:16]),
    ]


def _stat_rows(summary: Mapping[str, Any], names: Sequence[str]) -> list[tuple[str, ...]]:
    rows = []
    outputs = summary.get("outputs") or {}
    for name in names:
        s = outputs.get(name) or {}
        pct = s.get("percentiles") or {}
        rows.append((name, s.get("unit", ""), _number(s.get("mean"), fmt=".6g"),
                     _number(s.get("std"), fmt=".4g"), _number(pct.get("p1"), fmt=".6g"),
                     _number(pct.get("p50"), fmt=".6g"), _number(pct.get("p99"), fmt=".6g"),
                     _number(s.get("min"), fmt=".6g"), _number(s.get("max"), fmt=".6g")))
    return rows


def _audit_html(audit: Mapping[str, Any] | None) -> str:
    """The samples' flight audits: samples with an error, then samples and findings per code."""
    if not audit:
        return ""
    rows = [(code, str(n), str((audit.get("findings_by_code") or {}).get(code, "")))
            for code, n in (audit.get("samples_by_code") or {}).items() if n]
    head = (f'<p><span class="badge sev-{"error" if audit.get("samples_with_errors") else "info"}">'
            f'{_esc(audit.get("samples_with_errors"))} of {_esc(audit.get("samples"))} samples '
            "with an error finding</span></p>")
    table = _table(("Code", "Samples", "Findings"), rows, {1, 2}) if rows else ""
    return f'<section class="card" id="audit"><h2>Flight audit of the samples</h2>{head}{table}</section>'


_VERDICT_SEVERITY = {"met": "info", "not met": "error"}
_DASH = "\u2014"


def _pct(v: Any) -> str:
    return "\u2014" if v is None else f"{100 * float(v):.2f} %"


def requirements_html(requirements: Sequence[Mapping[str, Any]] | None) -> str:
    """The requirements of the campaign: the full expression, the required and estimated
    probability, its 95 % Wilson interval, the verdict and the worst sample with its margin."""
    if not requirements:
        return ""
    rows = []
    for r in requirements:
        interval = r.get("interval_95") or (None, None)
        margin = r.get("worst_margin")
        worst = "\u2014" if margin is None else f"{_number(margin, fmt='.4g')} {r.get('unit') or ''}"
        verdict = str(r.get("verdict") or "\u2014")
        rows.append(
            f"<tr><td>{_esc(r.get('name'))}</td><td><code>{_esc(r.get('expression'))}</code></td>"
            f'<td class="num">{_pct(r.get("required"))}</td>'
            f'<td class="num">{_pct(r.get("probability"))}</td>'
            f'<td class="num">{_pct(interval[0])} \u2013 {_pct(interval[1])}</td>'
            f'<td><span class="badge sev-{_VERDICT_SEVERITY.get(verdict, "warning")}">'
            f"{_esc(verdict)}</span></td>"
            f'<td class="num">{_esc(_DASH if r.get("worst_sample") is None else r["worst_sample"])}</td>'
            f'<td class="num">{_esc(worst.strip())}</td></tr>')
    head = "".join(f"<th>{h}</th>" for h in (
        "Requirement", "Expression", "Required", "P(success)", "95 % interval", "Verdict",
        "Worst sample", "Worst margin"))
    return (f'<section class="card" id="mc-requirements"><h2>Requirements</h2>'
            f'<div class="scroll"><table><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table></div></section>')


def orbit_html(orbit: Mapping[str, Any] | None) -> str:
    """The probability of reaching orbit (``CampaignResult.orbit_probability``): the samples
    that reached it, the estimate and its 95 % interval, and the samples with an engine
    failure; nothing for a campaign without a target orbit."""
    if not orbit or orbit.get("probability") is None:
        return ""
    low, high = orbit.get("interval_95") or (None, None)
    rows = [("Samples that reached orbit", f"{orbit.get('reached')} of {orbit.get('n')}"),
            ("P(orbit)", _pct(orbit.get("probability"))),
            (f"95 % interval ({orbit.get('interval', '')})", f"{_pct(low)} \u2013 {_pct(high)}"),
            ("Samples with an engine failure", str(orbit.get("failures", 0)))]
    return (f'<section class="card" id="mc-orbit"><h2>Probability of reaching orbit</h2>'
            f'{_table(("", ""), rows, {1})}</section>')


def render_montecarlo_report(title: str, summary: Mapping[str, Any],
                             figures: Sequence[tuple[str, Mapping[str, Any]]]) -> str:
    overview = _table(("Campaign", ""), _overview_rows(summary), set())
    names = list((summary.get("outputs") or {}).keys())
    stats = _table(("Output", "Unit", "Mean", "\u03c3", "P1", "P50", "P99", "Min", "Max"),
                   _stat_rows(summary, names), {2, 3, 4, 5, 6, 7, 8})
    body = "\n".join((
        _header(title, summary),
        f'<section class="card"><h2>Campaign</h2>{overview}</section>',
        orbit_html(summary.get("orbit")),
        requirements_html(summary.get("requirements")),
        _audit_html(summary.get("audit")),
        _figures_html(figures),
        f'<h2>Statistics</h2><section class="card"><div class="scroll">{stats}</div></section>',
    ))
    return html_page(title, body)


def write_montecarlo_report(path: str | Path, title: str, summary: Mapping[str, Any],
                            figures: Sequence[tuple[str, Mapping[str, Any]]]) -> Path:
    target = Path(path)
    target.write_text(render_montecarlo_report(title, summary, figures), encoding="utf-8")
    return target
