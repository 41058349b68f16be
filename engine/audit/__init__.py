"""The flight audit: physical-plausibility findings on any simulation result.

``audit_flight(res)`` runs every check on a ``SimulationResult`` (3-DoF, 6-DoF, an
optimization's replay, a Monte Carlo sample) and returns its findings, errors first. A
result with an error finding is physically wrong or misses its mission, whatever its status
says: a converged optimizer or a finished job is not yet right. The checks and their
thresholds (each with its reason) live in ``flight``, ``orbit`` and ``gnc``.
"""

from __future__ import annotations

from typing import Any

from .finding import Finding, counts, has_errors, ordered
from .flight import (
    engine_failures,
    jettison_with_propellant,
    negative_propellant,
    no_aero_q,
    no_liftoff,
    reentry_between_burns,
    scenario_limits,
)
from .gnc import guidance_margin, tvc_beyond_stop, tvc_saturation
from .integration import coarse_bending_step
from .orbit import (
    impact,
    no_orbit,
    phase_limit,
    target_missed,
    truncated,
    undefined_elements,
    with_defined_elements,
)

CHECKS = (no_liftoff, no_aero_q, negative_propellant, jettison_with_propellant, reentry_between_burns,
          scenario_limits, guidance_margin, tvc_saturation, tvc_beyond_stop, impact,
          phase_limit, no_orbit, target_missed, truncated, undefined_elements, engine_failures,
          coarse_bending_step)

CODES = ("no_liftoff", "no_aero_q", "negative_propellant", "jettison_with_propellant",
         "reentry_between_burns", "limit_exceeded", "guidance_margin_low",
         "guidance_no_cutoff", "guidance_margin_unguided", "tvc_deflection_saturation",
         "tvc_rate_saturation", "tvc_beyond_stop", "impact", "phase_limit", "no_orbit",
         "target_missed", "truncated", "orbit_undefined", "engine_failure", "bending_step_coarse")
"""Every code a finding can carry (Monte Carlo counts each per sample)."""


def audit_flight(res) -> list[Finding]:
    """Every check on a simulation result (and its scenario, ``res.scenario``), ordered."""
    findings: list[Finding] = []
    for check in CHECKS:
        findings += check(res)
    return ordered(findings)


def audit_dicts(res) -> list[dict[str, Any]]:
    """The findings as plain dicts, as summary.json holds them under ``audit``."""
    return [f.as_dict() for f in audit_flight(res)]


__all__ = ["CHECKS", "CODES", "Finding", "audit_dicts", "audit_flight", "counts",
           "has_errors", "with_defined_elements"]
