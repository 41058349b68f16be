"""The flight audit's findings and the requirement verdicts as terminal lines."""

from __future__ import annotations

from typing import Any

_ORDER = {"error": 0, "warning": 1, "info": 2}


def finding_line(f: dict[str, Any]) -> str:
    at = f" at {f['time_s']:.1f} s" if f.get("time_s") is not None else ""
    channel = f" [{f['channel']}]" if f.get("channel") else ""
    return f"  {f['severity'].upper():7} {f['code']}{at}{channel}: {f['message']}"


def audit_lines(findings: list[dict[str, Any]] | None) -> list[str]:
    """'audit: clean' or a header and one line per finding (errors, warnings, information)."""
    if not findings:
        return ["audit: clean (no findings)"]
    rows = sorted(findings, key=lambda f: _ORDER.get(f["severity"], 3))
    n_err = sum(f["severity"] == "error" for f in rows)
    n_warn = sum(f["severity"] == "warning" for f in rows)
    return [f"audit: {n_err} error(s), {n_warn} warning(s), {len(rows) - n_err - n_warn} "
            "note(s)"] + [finding_line(f) for f in rows]


def campaign_lines(audit: dict[str, Any] | None) -> list[str]:
    """A campaign's audit counts: samples with an error, and samples per code."""
    if not audit:
        return []
    rows = [f"audit: {audit['samples_with_errors']} of {audit['samples']} samples with an "
            "error finding"]
    rows += [f"  {code}: {n} sample(s)" for code, n in audit["samples_by_code"].items() if n]
    return rows


def orbit_line(orbit: dict[str, Any] | None) -> list[str]:
    """A campaign's probability of reaching orbit (``CampaignResult.orbit_probability``):
    the estimate, its 95 % interval and the samples behind it; none without a target orbit."""
    if not orbit or orbit.get("probability") is None:
        return []
    low, high = orbit["interval_95"]
    failed = orbit.get("failures") or 0
    engines = f"; {failed} with an engine failure" if failed else ""
    return [f"orbit: P = {orbit['probability']:.4f} [{low:.4f}, {high:.4f}] "
            f"(95 % {orbit.get('interval', 'interval')}): {orbit['reached']} of {orbit['n']} "
            f"samples reached orbit{engines}"]


def km(v: float | None) -> str:
    return "undefined" if v is None else f"{v / 1e3:.1f} km"


def _num(v: Any, unit: str) -> str:
    if v is None:
        return "-"
    text = f"{v[0]:.6g} .. {v[1]:.6g}" if isinstance(v, list) else f"{v:.6g}"
    return f"{text} {unit}" if unit and unit != "1" else text


def requirement_lines(verdicts: list[dict[str, Any]] | None) -> list[str]:
    """'requirements: n of m met' and one line per requirement (value, limit, margin)."""
    if not verdicts:
        return []
    met = sum(v.get("verdict") == "met" for v in verdicts)
    rows = [f"requirements: {met} of {len(verdicts)} met"]
    for v in verdicts:
        if v.get("verdict") == "error":
            rows.append(f"  ERROR   {v['name']}: {v.get('message', '')}")
            continue
        unit = v.get("unit", "")
        rows.append(f"  {'met' if v['passed'] else 'NOT MET':7} {v['name']}: "
                    f"{_num(v.get('value'), unit)} (limit {_num(v.get('limit'), unit)}, "
                    f"margin {_num(v.get('margin'), unit)}) [{v['expression']}]")
    return rows
