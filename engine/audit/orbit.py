"""Audit checks of the orbit: impact, no orbit reached, and undefined orbital elements."""

from __future__ import annotations

from engine.results import injection_index
from engine.simulation.channels import NAMES
from engine.simulation.conditions import describe
from engine.simulation.limits import STOPS, phase_path

from .finding import Finding
from .flight import SPACE_ALT_M

UNBOUND_ECC = 1.0 - 1e-9
"""At e >= 1 - 1e-9 the orbit is unbound: apogee and semi-major axis do not exist (the
simulator's apsis function returns 1e12 m there, a sentinel, not an altitude)."""

DEGENERATE_PERIGEE_RADIUS_M = 1_000.0
"""A perigee radius under 1 km means the angular momentum vanishes (a vertical flight has
r_p = h^2 / (mu (1 + e)) = 0, e -> 1): the orbit is a line, and inclination, node, argument
of perigee and the apsides are undefined (issue 18: a vertical flight's perigee read -R)."""

APSIS_KEYS = ("apogee_alt_m", "sma_m")
PLANE_KEYS = ("perigee_alt_m", "inclination_deg", "raan_deg", "argp_deg")


def undefined_keys(row: dict, radius_m: float) -> list[str]:
    """Keys of an orbit row (summary ``injection``/``final``) whose value is undefined."""
    out: list[str] = []
    ecc, rp = row.get("ecc"), row.get("perigee_alt_m")
    if rp is not None and rp + radius_m < DEGENERATE_PERIGEE_RADIUS_M:
        out += list(APSIS_KEYS) + list(PLANE_KEYS)
    elif ecc is not None and ecc >= UNBOUND_ECC:
        out += list(APSIS_KEYS)
    elif row.get("apogee_alt_m") is not None and row["apogee_alt_m"] >= 1e11:
        out += list(APSIS_KEYS)
    return out


def with_defined_elements(row: dict, radius_m: float) -> dict:
    """The row with its undefined elements as None (JSON null), never a sentinel."""
    bad = set(undefined_keys(row, radius_m))
    return {k: (None if k in bad else v) for k, v in row.items()}


def _row(res, j: int) -> dict:
    keys = ("perigee_alt_m", "apogee_alt_m", "sma_m", "ecc")
    return {k: float(res.outputs[j, NAMES.index(k)]) for k in keys}


def impact(res) -> list[Finding]:
    """Error when the mission targets an orbit and the flight hits the ground (information
    otherwise: a suborbital flight ends on the ground by design)."""
    if res.status != "impact":
        return []
    sev = "error" if res.scenario.mission.target_orbit is not None else "info"
    return [Finding(sev, "impact", f"the flight impacts at {res.time_s[-1]:.1f} s",
                    float(res.time_s[-1]), "alt_m")]


def truncated(res) -> list[Finding]:
    """Warning: the run stopped at ``mission.max_duration_s`` before its phases ended, so it
    is a slice of the flight, not the whole mission, and the orbit checks (which need the
    injection) are left out."""
    if res.status != "max_duration":
        return []
    return [Finding("warning", "truncated",
                    f"the run stopped at the maximum mission duration ({res.time_s[-1]:.1f} s) "
                    "before the mission's last phase ended; no injection to check",
                    float(res.time_s[-1]), None)]


def phase_limit(res) -> list[Finding]:
    """Error: a phase reached its maximum duration (``Mission.phase_limit``) before its end
    condition fired, and the flight stopped there: the condition never fires on this flight
    (a burnout of an engine too weak to burn its load, an apoapsis never reached), so the
    scenario or the vehicle is wrong, whatever the rest of the flight did."""
    if res.status != "phase_limit":
        return []
    scn = res.scenario
    i = int(res.phase_index[-1])
    limit, source = scn.mission.phase_limit(i)
    ph = scn.mission.phases[i]
    return [Finding("error", "phase_limit",
                    f"{phase_path(scn, i)} reached its maximum duration ({source} = "
                    f"{limit:g} s) at {res.time_s[-1]:.1f} s before its end condition "
                    f"({describe(ph.end.condition)}) fired; the flight stops there",
                    float(res.time_s[-1]), None)]


def no_orbit(res) -> list[Finding]:
    """Error: the mission targets an orbit and the injection orbit's perigee is below
    SPACE_ALT_M (or the orbit is undefined): the payload re-enters within a revolution."""
    if res.scenario.mission.target_orbit is None or res.status in STOPS:
        return []
    j = injection_index(res)
    row = _row(res, j)
    radius = res.scenario.environment.planet.equatorial_radius_m
    bad = undefined_keys(row, radius)
    rp = row["perigee_alt_m"]
    if "perigee_alt_m" not in bad and rp >= SPACE_ALT_M and "apogee_alt_m" not in bad:
        return []
    why = ("its elements are undefined" if "perigee_alt_m" in bad else
           "it is unbound" if "apogee_alt_m" in bad else f"its perigee is {rp / 1e3:.1f} km")
    return [Finding("error", "no_orbit",
                    f"no orbit at injection ({res.time_s[j]:.1f} s): {why}, below "
                    f"{SPACE_ALT_M / 1e3:.0f} km or not an ellipse", float(res.time_s[j]),
                    "perigee_alt_m")]


TARGET_APSIS_FRACTION = 0.05
TARGET_INCLINATION_DEG = 0.5
"""Injection this far from the target orbit (5 % of a target apsis altitude, 0.5 deg of
inclination) is a missed mission, not a dispersion: guided launchers insert within a few
kilometres and hundredths of a degree. The scenario's requirements state the real
tolerances; this catches a result that reads 'completed' far off its target (issue 18: the
three-stage example's GTO apogee 17,600 km short)."""


def target_missed(res) -> list[Finding]:
    """Warning: the injection orbit is farther from the mission's target orbit than
    TARGET_APSIS_FRACTION / TARGET_INCLINATION_DEG (no_orbit covers no orbit at all)."""
    tgt = res.scenario.mission.target_orbit
    if tgt is None or res.status in STOPS:
        return []
    j = injection_index(res)
    row = _row(res, j)
    radius = res.scenario.environment.planet.equatorial_radius_m
    if undefined_keys(row, radius) or row["perigee_alt_m"] < SPACE_ALT_M:
        return []
    inc = float(res.outputs[j, NAMES.index("inc_deg")])
    misses = [f"{k.split('_')[0]} {row[k] / 1e3:.1f} km (target {getattr(tgt, k) / 1e3:.1f} km)"
              for k in ("perigee_alt_m", "apogee_alt_m")
              if abs(row[k] - getattr(tgt, k)) > TARGET_APSIS_FRACTION * getattr(tgt, k)]
    if abs(inc - tgt.inclination_deg) > TARGET_INCLINATION_DEG:
        misses.append(f"inclination {inc:.2f} deg (target {tgt.inclination_deg:g} deg)")
    if not misses:
        return []
    return [Finding("warning", "target_missed", f"injection misses the target orbit: "
                    f"{'; '.join(misses)}", float(res.time_s[j]), "apogee_alt_m")]


def undefined_elements(res) -> list[Finding]:
    """Information: an orbital element at injection or at the end is undefined (unbound or
    degenerate orbit); summary.json reports it as null."""
    radius = res.scenario.environment.planet.equatorial_radius_m
    out = []
    for label, j in (("injection", injection_index(res)), ("final", len(res.time_s) - 1)):
        bad = undefined_keys(_row(res, j), radius)
        if bad:
            out.append(Finding("info", "orbit_undefined",
                               f"{label}: {', '.join(bad)} undefined (e = "
                               f"{_row(res, j)['ecc']:.6g}); reported as null",
                               float(res.time_s[j]), f"{label}.{bad[0]}"))
    return out
