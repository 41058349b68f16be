"""Self-contained, offline HTML report for a 3-DoF ascent simulation.

The page embeds plotly.js from the installed ``plotly`` package once, inline, so
it opens with no network access: there is no CDN link and no external script.
The plots are the shared builders of :mod:`presentation.figures`, so the report shows
exactly what the web dashboards show.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import plotly.io as pio
from plotly.offline import get_plotlyjs

from presentation.figures import dashboard_figures
from presentation.figures.gaps import break_gaps

_MISSING = "\u2014"
_LONG_WORD = 24
_PLOT_CONFIG = {
    "displaylogo": False,
    "responsive": True,
    "toImageButtonOptions": {"format": "png", "scale": 2},
}
# Summary keys rendered explicitly (or in the header); everything else scalar is
# listed under its raw key so new engine outputs still show up.
_KNOWN_TOP = {
    "injection",
    "max_q",
    "max_qalpha",
    "max_axial_load_g",
    "events",
    "scenario",
    "engine_version",
    "version",
    "limits",
    "audit",
    "requirements",
    "propellant_remaining_kg",
}
_KNOWN_INJECTION = {"perigee_alt_m", "apogee_alt_m", "inclination_deg", "time_s"}

_CSS = """
:root { --fg: #1f2933; --muted: #616e7c; --line: #e4e7eb; --accent: #0072B2; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--fg); background: #f7f8fa;
  font: 14px/1.5 Inter, "Segoe UI", Helvetica, Arial, sans-serif; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 28px 48px; }
header { border-bottom: 3px solid var(--accent); margin-bottom: 20px; padding-bottom: 8px; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 17px; margin: 28px 0 10px; }
.meta { color: var(--muted); margin: 0; }
.meta span + span::before { content: "\\00b7"; margin: 0 8px; }
.cards { display: grid; grid-template-columns: repeat(auto-fit, minmax(320px, 1fr)); gap: 20px; }
.card, .figure { background: #fff; border: 1px solid var(--line); border-radius: 6px;
  padding: 12px 16px; }
.figure { margin: 16px 0; padding: 8px; }
.cards > *, .card { min-width: 0; }
.scroll { overflow-x: auto; }
main > section.card { margin-top: 16px; }
table { border-collapse: collapse; width: 100%; }
th, td { text-align: left; padding: 5px 8px; border-bottom: 1px solid var(--line);
  overflow-wrap: break-word; }
td.long { white-space: normal; word-break: break-all; }
#mc-requirements td.num { white-space: normal; }
code { overflow-wrap: break-word; }
th { color: var(--muted); font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
nav a { color: var(--accent); text-decoration: none; margin-right: 14px; white-space: nowrap; }
pre.extra { white-space: pre-wrap; font: 13px/1.45 Menlo, Consolas, monospace; margin: 0; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; font-size: 12px;
  font-weight: 600; }
.sev-error { background: #fdecea; color: #b42318; }
.sev-warning { background: #fff4e5; color: #b54708; }
.range-toolbar { margin: 12px 0 0; }
.range-toolbar button { font: inherit; padding: 4px 12px; border: 1px solid #c8ced6;
  border-radius: 6px; background: #fff; cursor: pointer; }
.range-toolbar button[aria-pressed="true"] { background: var(--accent); color: #fff;
  border-color: var(--accent); }
.sev-info { background: #eef4ff; color: #1849a9; }
.audit-clean { color: #027a48; font-weight: 600; }
@media print { body { background: #fff; } .figure { break-inside: avoid; } nav { display: none; } }
"""


def _esc(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _number(value: Any, scale: float = 1.0, fmt: str = ".2f") -> str:
    """Formatted ``value * scale``, or an em dash when missing or not finite."""
    try:
        number = float(value) * scale
    except (TypeError, ValueError):
        return _MISSING
    return format(number, fmt) if math.isfinite(number) else _MISSING


def _at_step(value: Any, step: float) -> str:
    """``value`` rounded to ``step`` (the precision it is known to: a propellant mass to the
    gram, so the 1e-20 kg an integrator leaves in an empty tank reads 0)."""
    try:
        number = round(float(value) / step) * step
    except (TypeError, ValueError, OverflowError):
        return _MISSING
    return format(number + 0.0, ".6g") if math.isfinite(number) else _MISSING


def _scalar_text(value: Any) -> str | None:
    if isinstance(value, bool) or value is None:
        return None if value is None else str(value)
    if isinstance(value, int | float):
        return _number(value, fmt=".6g")
    if isinstance(value, str):
        return value
    return None


def _peak(entry: Any, value_key: str, unit: str) -> str:
    """``"<value> <unit> at t = <time> s"`` for a max_q-style summary entry (Pa based)."""
    if not isinstance(entry, Mapping):
        return _MISSING
    value = _number(entry.get(value_key), 1e-3)
    if value == _MISSING:
        return _MISSING
    time = _number(entry.get("time_s"), fmt=".1f")
    return f"{value} {unit}" if time == _MISSING else f"{value} {unit} at t = {time} s"


def _summary_rows(summary: Mapping[str, Any]) -> list[tuple[str, str]]:
    injection = summary.get("injection")
    injection = injection if isinstance(injection, Mapping) else {}
    rows = [
        ("Injection perigee altitude", f"{_number(injection.get('perigee_alt_m'), 1e-3)} km"),
        ("Injection apogee altitude", f"{_number(injection.get('apogee_alt_m'), 1e-3)} km"),
        ("Injection inclination", f"{_number(injection.get('inclination_deg'), fmt='.3f')} deg"),
        ("Injection time", f"{_number(injection.get('time_s'), fmt='.1f')} s"),
        ("Max dynamic pressure", _peak(summary.get("max_q"), "value_Pa", "kPa")),
        ("Max Q\u03b1", _peak(summary.get("max_qalpha"), "value_Pa_deg", "kPa\u00b7deg")),
        ("Max axial load", f"{_number(summary.get('max_axial_load_g'))} g"),
    ]
    for element, kg in (summary.get("propellant_remaining_kg") or {}).items():
        rows.append((f"Propellant left: {element}", f"{_at_step(kg, 1e-3)} kg"))
    rows = [(label, _MISSING if text.startswith(_MISSING) else text) for label, text in rows]
    for key, value in injection.items():
        text = _scalar_text(value)
        if key not in _KNOWN_INJECTION and text is not None:
            rows.append((f"Injection {key}", text))
    for key, value in summary.items():
        text = _scalar_text(value)
        if key not in _KNOWN_TOP and text is not None:
            rows.append((str(key), text))
    return rows


def _cell_class(cell: str, numeric: bool) -> str:
    """``num`` (right-aligned, on one line), or ``long`` for a word too long for any card (a
    sha256), which breaks anywhere rather than push the card wider than the page."""
    long = max((len(word) for word in str(cell).split()), default=0) > _LONG_WORD
    return "long" if long else ("num" if numeric else "")


def _td(text: str, cls: str) -> str:
    return f'<td class="{cls}">{text}</td>' if cls else f"<td>{text}</td>"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], numeric: set[int]) -> str:
    head = "".join(f"<th>{_esc(h)}</th>" for h in headers)
    body = "".join(
        "<tr>"
        + "".join(
            _td(_esc(cell), _cell_class(cell, i in numeric))
            for i, cell in enumerate(row)
        )
        + "</tr>"
        for row in rows
    )
    if not rows:
        body = f'<tr><td colspan="{len(headers)}">{_MISSING}</td></tr>'
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _event_rows(events: Sequence[Mapping[str, Any]]) -> list[tuple[str, str]]:
    rows = []
    for event in events:
        if not isinstance(event, Mapping):
            continue
        rows.append((str(event.get("name", "")), _number(event.get("time_s"), fmt=".2f")))
    return sorted(rows, key=lambda row: math.inf if row[1] == _MISSING else float(row[1]))


def _header(title: str, summary: Mapping[str, Any]) -> str:
    meta = []
    if summary.get("scenario") is not None:
        meta.append(f"<span>Scenario: <strong>{_esc(summary['scenario'])}</strong></span>")
    version = summary.get("engine_version", summary.get("version"))
    if version is not None:
        meta.append(f"<span>Engine {_esc(version)}</span>")
    generated = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    meta.append(f"<span>Generated {_esc(generated)}</span>")
    return f'<header><h1>{_esc(title)}</h1><p class="meta">{"".join(meta)}</p></header>'


_SEVERITY_ORDER = {"error": 0, "warning": 1, "info": 2}


def audit_html(findings: Sequence[Mapping[str, Any]] | None) -> str:
    """The flight audit as a table with a severity badge per finding, errors first; a clean
    audit says so (``engine.audit`` writes the findings into ``summary["audit"]``)."""
    if findings is None:
        return ""
    if not findings:
        return ('<section class="card" id="audit"><h2>Flight audit</h2>'
                '<p class="audit-clean">Clean: no findings.</p></section>')
    rows = sorted(findings, key=lambda f: _SEVERITY_ORDER.get(str(f.get("severity")), 3))
    body = "".join(
        f'<tr><td><span class="badge sev-{_esc(f.get("severity"))}">{_esc(f.get("severity"))}'
        f'</span></td><td>{_esc(f.get("code"))}</td><td>{_esc(f.get("message"))}</td>'
        f'<td class="num">{_number(f.get("time_s"), fmt=".1f")}</td>'
        f'<td>{_esc(f.get("channel") or _MISSING)}</td></tr>' for f in rows)
    head = "".join(f"<th>{h}</th>" for h in ("Severity", "Code", "Finding", "Time [s]",
                                               "Channel"))
    return (f'<section class="card" id="audit"><h2>Flight audit</h2><table><thead><tr>{head}'
            f"</tr></thead><tbody>{body}</tbody></table></section>")


def _bound(v: Any, unit: str) -> str:
    if v is None:
        return _MISSING
    text = (f"{_number(v[0])} … {_number(v[1])}" if isinstance(v, (list, tuple))
            else _number(v))
    return f"{text} {_esc(unit)}" if unit and unit != "1" else text


def requirements_html(verdicts: Sequence[Mapping[str, Any]] | None) -> str:
    """The scenario's requirements on this run: expression, value, limit, margin, verdict
    (``SimulationResult.check_requirements`` writes ``summary["requirements"]``)."""
    if not verdicts:
        return ""
    rows = []
    for v in verdicts:
        unit = str(v.get("unit") or "")
        word = v.get("verdict") or ("met" if v.get("passed") else "not met")
        sev = "info" if word == "met" else "error"
        rows.append(
            f'<tr><td>{_esc(v.get("name"))}<br><code>{_esc(v.get("expression"))}</code>'
            f'{"<br>" + _esc(v["message"]) if v.get("message") else ""}</td>'
            f'<td class="num">{_bound(v.get("value"), unit)}</td>'
            f'<td class="num">{_bound(v.get("limit"), unit)}</td>'
            f'<td class="num">{_bound(v.get("margin"), unit)}</td>'
            f'<td><span class="badge sev-{sev}">{_esc(word)}</span></td></tr>')
    head = "".join(f"<th>{h}</th>" for h in ("Requirement", "Value", "Limit", "Margin",
                                               "Verdict"))
    return (f'<section class="card" id="requirements"><h2>Requirement checks</h2><table>'
            f'<thead><tr>{head}</tr></thead><tbody>{"".join(rows)}</tbody></table></section>')


# The dashboard's range toolbar (``rangeToolbar`` of frontend/js/plots.js), inline: every
# figure that opens on a window (``layout.meta.window``, the powered ascent) switches between
# it and the whole flight. One toolbar rather than Plotly buttons in each figure: one click
# switches every plot.
_RANGE_TOOLBAR = (
    '<div class="range-toolbar" id="range-toolbar" role="group" '
    'aria-label="Time range of the plots"><span class="meta">Time range</span> '
    '<button type="button" data-range="ascent" aria-pressed="true">Powered ascent</button> '
    '<button type="button" data-range="whole" aria-pressed="false">Whole flight</button></div>'
)
_RANGE_SCRIPT = """<script>
document.querySelectorAll("#range-toolbar button").forEach(function (button) {
  button.addEventListener("click", function () {
    var whole = button.dataset.range === "whole";
    document.querySelectorAll("#range-toolbar button").forEach(function (other) {
      other.setAttribute("aria-pressed", String(other === button));
    });
    document.querySelectorAll(".plotly-graph-div").forEach(function (div) {
      var w = div.layout && div.layout.meta && div.layout.meta.window;
      if (w) Plotly.relayout(div, whole ? {"xaxis.autorange": true}
        : {"xaxis.range": w.slice(), "xaxis.autorange": false});
    });
  });
});
</script>"""


def _windowed(figures: Sequence[tuple[str, dict[str, Any]]]) -> bool:
    return any((fig.get("layout", {}).get("meta") or {}).get("window") for _, fig in figures)


def _figures_html(figures: Sequence[tuple[str, dict[str, Any]]]) -> str:
    if not figures:
        return "<h2>Plots</h2><p>No plottable channels in this result.</p>"
    nav = " ".join(f'<a href="#fig-{i}">{_esc(name)}</a>' for i, (name, _) in enumerate(figures))
    blocks = [f"<h2>Plots</h2><nav>{nav}</nav>"]
    if _windowed(figures):
        blocks.append(_RANGE_TOOLBAR)
    for i, (name, fig) in enumerate(figures):
        div = pio.to_html(
            fig,
            include_plotlyjs=False,
            full_html=False,
            div_id=f"fig-{i}-plot",
            config=_PLOT_CONFIG,
            validate=False,  # every builder's dict comes from a validated go.Figure
        )
        blocks.append(
            f'<section class="figure" id="fig-{i}" aria-label="{_esc(name)}">{div}</section>'
        )
    if _windowed(figures):
        blocks.append(_RANGE_SCRIPT)
    return "\n".join(blocks)


def _extra_html(extra_sections: Sequence[tuple[str, str]] | None) -> str:
    return "\n".join(
        f'<h2>{_esc(heading)}</h2><div class="card"><pre class="extra">{_esc(body)}</pre></div>'
        for heading, body in extra_sections or ()
    )


def html_page(title: str, body: str) -> str:
    """A whole self-contained page: the head (styles, plotly.js inline once) and ``body``
    (HTML) in its main element; the reports of every result type share it."""
    return "\n".join(
        (
            "<!DOCTYPE html>",
            '<html lang="en"><head><meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            f"<title>{_esc(title)}</title>",
            f"<style>{_CSS}</style>",
            "<script>window.PlotlyConfig = {MathJaxConfig: 'local'};</script>",
            f"<script>{get_plotlyjs()}</script>",
            "</head><body><main>",
            body,
            "</main></body></html>",
        )
    )


def render_report(
    title: str,
    series: Mapping[str, Any],
    units: Mapping[str, str],
    events: Sequence[Mapping[str, Any]] | None,
    summary: Mapping[str, Any],
    extra_sections: list[tuple[str, str]] | None = None,
    extra_figures: Sequence[tuple[str, dict[str, Any]]] | None = None,
) -> str:
    """One self-contained HTML page: header, summary, events, every dashboard figure.

    ``events=None`` falls back to ``summary["events"]``; ``summary["limits"]``
    (``max_q_Pa``, ``max_qalpha_Pa_deg``) is drawn on the dynamic-pressure plot.
    ``extra_sections`` are ``(heading, text)`` pairs; the text is escaped and
    shown preformatted, never interpreted as HTML. ``extra_figures`` (``(title, figure
    dict)`` pairs, such as the loads figures) come before the trajectory figures.
    """
    summary = summary or {}
    events = list((summary.get("events") or []) if events is None else events)
    figures = [*(extra_figures or ()),  # no line across a gap: break rows in the full series
               *dashboard_figures(break_gaps(series), units, events, summary.get("limits"))]
    summary_table = _table(("Quantity", "Value"), _summary_rows(summary), {1})
    events_table = _table(("Event", "Time [s]"), _event_rows(events), {1})
    body = "\n".join(
        (
            _header(title, summary),
            '<div class="cards">',
            f'<section class="card"><h2>Summary</h2><div class="scroll">{summary_table}</div>'
            "</section>",
            f'<section class="card"><h2>Events</h2><div class="scroll">{events_table}</div>'
            "</section>",
            "</div>",
            audit_html(summary.get("audit")),
            requirements_html(summary.get("requirements")),
            _figures_html(figures),
            _extra_html(extra_sections),
        )
    )
    return html_page(title, body)


def write_report(
    path: str | Path,
    title: str,
    series: Mapping[str, Any],
    units: Mapping[str, str],
    events: Sequence[Mapping[str, Any]] | None,
    summary: Mapping[str, Any],
    extra_sections: list[tuple[str, str]] | None = None,
    extra_figures: Sequence[tuple[str, dict[str, Any]]] | None = None,
) -> Path:
    """Render the report and write it to ``path`` as UTF-8; returns the path."""
    target = Path(path)
    target.write_text(
        render_report(title, series, units, events, summary, extra_sections, extra_figures),
        encoding="utf-8",
    )
    return target
