"""A finding of the flight audit: severity, code, message, time and channel (JSON-ready)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

Severity = Literal["error", "warning", "info"]
SEVERITY_ORDER = {"error": 0, "warning": 1, "info": 2}


@dataclass(frozen=True)
class Finding:
    """One physical-plausibility finding on a result.

    ``error``: the result is physically wrong or misses what the mission is for (it must not
    read as a plain success); ``warning``: it is plausible but outside good practice;
    ``info``: a fact the reader needs to read the summary right (such as why a figure is
    null). ``time_s`` is the mission time where it is worst (None when it has no time) and
    ``channel`` the output channel or summary key it is about.
    """

    severity: Severity
    code: str
    message: str
    time_s: float | None = None
    channel: str | None = None

    def as_dict(self) -> dict[str, Any]:
        t = None if self.time_s is None or not math.isfinite(self.time_s) else float(self.time_s)
        return {"severity": self.severity, "code": self.code, "message": self.message,
                "time_s": t, "channel": self.channel}


def ordered(findings: list[Finding]) -> list[Finding]:
    """Errors first, then warnings, then information; by time within a severity."""
    return sorted(findings, key=lambda f: (SEVERITY_ORDER[f.severity],
                                           math.inf if f.time_s is None else f.time_s))


def counts(findings: list[dict[str, Any]]) -> dict[str, Any]:
    """Findings per severity and per code, from their dicts (as summary.json holds them)."""
    out: dict[str, Any] = {"error": 0, "warning": 0, "info": 0, "by_code": {}}
    for f in findings:
        out[f["severity"]] = out.get(f["severity"], 0) + 1
        out["by_code"][f["code"]] = out["by_code"].get(f["code"], 0) + 1
    return out


def has_errors(findings: list[dict[str, Any]] | None) -> bool:
    return any(f.get("severity") == "error" for f in findings or [])
