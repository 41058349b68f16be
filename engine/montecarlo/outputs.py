"""Scalars collected per sample, and channels resampled on the common envelope grid.

Scalar outputs are named like the requirement language names them (``injection.perigee_alt_m``,
``max_q.value_Pa``, ``events.stage_1_separation.time_s``): they are the flattened run summary
(``engine.requirements.evaluate.flatten_summary``), so a re-run's summary.json reproduces a
campaign row key by key. The list of names is fixed by the scenario's structure, not by what a
sample happened to produce; a quantity a sample lacks (an event it never reached) is NaN.

Extension point: the 6-DoF and closed-loop simulators will add summary keys (guidance margin,
TVC deflection peaks, slosh amplitudes). Add a function to ``EXTRACTORS`` that
lists their names, and they become campaign columns, statistics and tornado rows.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from engine.requirements.evaluate import flatten_summary, normalize_key
from engine.requirements.units import BASE_UNIT, name_dimension
from engine.spec import Scenario

INJECTION_KEYS = ("perigee_alt_m", "apogee_alt_m", "inclination_deg", "sma_m", "ecc", "raan_deg",
                  "argp_deg", "alt_m", "speed_I_m_s", "flight_path_angle_I_deg", "mass_kg",
                  "time_s")
MAX_ENVELOPE_POINTS = 1001


def injection_names(scn: Scenario) -> list[str]:
    names = [f"injection.{k}" for k in INJECTION_KEYS]
    if scn.mission.target_orbit is not None:
        names += [f"target_errors.{k}" for k in ("perigee_alt_m", "apogee_alt_m",
                                                  "inclination_deg")]
    return names


def peak_names(scn: Scenario) -> list[str]:
    return ["max_q.value_Pa", "max_q.time_s", "max_qalpha.value_Pa_deg", "max_qalpha.time_s",
            "max_axial_load_g"]


def propellant_names(scn: Scenario) -> list[str]:
    return [f"propellant_remaining_kg.{normalize_key(e.name)}"
            for e in scn.vehicle.elements if e.has_propulsion]


def event_names(scn: Scenario) -> list[str]:
    """Event times in flight order; names as engine.simulation.run gives them."""
    names = ["lift-off"] + [ph.event.name if ph.event else f"end of {ph.name}"
                            for ph in scn.mission.phases]
    out: list[str] = []
    for n in names:
        key = f"events.{normalize_key(n)}.time_s"
        if key not in out and n != "lift-off":
            out.append(key)
    return out


AUDIT_PREFIX = "audit."


def audit_names(scn: Scenario) -> list[str]:
    """Per sample, the flight audit's error and warning counts and the count of each code
    (``engine.audit.CODES``): columns of samples.parquet, summed in the campaign summary."""
    from engine.audit import CODES

    return [f"{AUDIT_PREFIX}errors", f"{AUDIT_PREFIX}warnings"] + [
        f"{AUDIT_PREFIX}{c}" for c in CODES]


def audit_scalars(findings: list[dict] | None) -> dict[str, float]:
    """The audit columns of one sample from its summary's findings (0 for a code it lacks)."""
    from engine.audit import CODES

    out = {f"{AUDIT_PREFIX}{c}": 0.0 for c in CODES}
    out[f"{AUDIT_PREFIX}errors"] = float(sum(f["severity"] == "error" for f in findings or []))
    out[f"{AUDIT_PREFIX}warnings"] = float(sum(f["severity"] == "warning"
                                               for f in findings or []))
    for f in findings or []:
        key = f"{AUDIT_PREFIX}{f['code']}"
        out[key] = out.get(key, 0.0) + 1.0
    return out


# Each extractor lists output names for a scenario (see the module docstring).
EXTRACTORS: tuple[Callable[[Scenario], list[str]], ...] = (
    injection_names, peak_names, propellant_names, event_names, audit_names,
)


SIXDOF_NAMES = ("guidance_margin_s", "max_tvc_deflection_deg", "max_tvc_rate_deg_s")


def output_names(scn: Scenario, dof: int = 3, loads: bool | None = None) -> list[str]:
    """Scalars collected per sample, with the guidance margin (both simulators report it);
    6-DoF adds the TVC peaks, loads (by default when the scenario has a ``loads`` section) the
    load indicators (``engine.montecarlo.loads``)."""
    from .loads import LOADS_NAMES

    out: list[str] = []
    for extract in EXTRACTORS:
        out += [n for n in extract(scn) if n not in out]
    with_loads = scn.loads is not None if loads is None else loads
    return out + (list(SIXDOF_NAMES) if dof == 6 else [SIXDOF_NAMES[0]]) + (
        list(LOADS_NAMES) if with_loads else [])


def unit_of(name: str) -> str:
    """Unit of an output from its name suffix ('' for plain numbers)."""
    return BASE_UNIT.get(name_dimension(name), "")


def scalar_row(summary: dict, names: list[str]) -> np.ndarray:
    flat = flatten_summary(summary)
    if "audit" in summary:
        flat |= audit_scalars(summary["audit"])
    return np.array([flat.get(n, math.nan) for n in names], dtype=float)


def envelope_grid(t_max_s: float, step_s: float) -> np.ndarray:
    """Common time grid [0, t_max] at ``step_s``, thinned to at most MAX_ENVELOPE_POINTS."""
    n = min(int(math.floor(t_max_s / step_s + 1e-9)) + 1, MAX_ENVELOPE_POINTS)
    return np.linspace(0.0, t_max_s, max(n, 2))


def resample(time_s: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Linear interpolation on the grid; NaN outside the run's time span."""
    return np.interp(grid, time_s, values, left=np.nan, right=np.nan)
