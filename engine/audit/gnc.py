"""Audit checks of guidance and control: guidance margin and TVC saturation."""

from __future__ import annotations

import numpy as np

from engine.simulation.margin import burn_time_left, last_row

from .finding import Finding

MIN_GUIDANCE_MARGIN_S = 2.0
"""Burn time a guided stage must keep at its cutoff. Reference 001 §14 designs for about 3 s:
dispersions in thrust, Isp and mass must not deplete the stage before guidance cuts it off,
or the orbit is missed. Below 2 s a 3-sigma dispersion of a few tenths of a percent of a
stage's propellant already reaches it."""

SATURATION_FRACTION = 0.05
"""Longest share of a powered phase an actuator may spend at its position or rate limit.
Saturated, the loop is no longer the linear one whose margins the linearization measured
(reference 000 §4): short transients (lift-off, staging) are normal, 5 % of a burn is not."""

AT_LIMIT = 0.999
"""A deflection or rate counts as at its limit above 99.9 % of it (the actuator's own
saturation is exact; the recorded sample may sit just under it)."""

CUTOFF = "guidance cutoff"
_UNIT = {"deflection": "deg", "rate": "deg/s"}


def guided(res) -> bool:
    """True when closed-loop guidance flew (``res.guided_phases``, set by both simulators),
    or a guidance cutoff happened."""
    return bool(res.guided_phases) or any(e.get("reason") == CUTOFF for e in res.events)


def margin_at(res, event: dict) -> float | None:
    """Burn time left at a cutoff event (``engine.simulation.margin``)."""
    i = [ph.name for ph in res.scenario.mission.phases].index(event["phase"])
    return burn_time_left(res, i, last_row(res, i))


def guidance_margin(res) -> list[Finding]:
    """Error: a guidance cutoff with less than MIN_GUIDANCE_MARGIN_S of burn time left; a
    guided flight whose guidance never cut off (the stage burned out or a back-up timer ended
    it: the orbit is whatever the propellant gave); a margin reported where nothing guides."""
    out: list[Finding] = []
    if not guided(res):
        reported = res.summary.get("guidance_margin_s") if res.summary else None
        if reported is not None:
            out.append(Finding("error", "guidance_margin_unguided",
                               f"a guidance margin of {reported:.1f} s is reported but nothing "
                               "guides (unburned propellant is not a guidance margin)",
                               None, "guidance_margin_s"))
        return out
    cuts = [e for e in res.events if e.get("reason") == CUTOFF]
    if res.status == "completed":  # a truncated run may end before guidance
        out += _uncut_burns(res)
    for ev in cuts:
        m = margin_at(res, ev)
        if m is not None and m < MIN_GUIDANCE_MARGIN_S:
            out.append(Finding(
                "error", "guidance_margin_low",
                f"guidance cuts '{ev['phase']}' off with {m:.2f} s of burn time left "
                f"(< {MIN_GUIDANCE_MARGIN_S:g} s, reference 001 §14)", float(ev["time_s"]),
                "guidance_margin_s"))
    return out


def _uncut_burns(res) -> list[Finding]:
    """guidance_no_cutoff findings: the last phase of each run of consecutive phases that
    guidance flew (``res.guided_phases``) must end on a guidance cutoff (reference 001 §14);
    ended otherwise (burnout, back-up timer), the orbit is whatever the propellant gave, not
    what guidance aimed at."""
    names = [ph.name for ph in res.scenario.mission.phases]
    peg = {names[i] for i in res.guided_phases}
    ends = {e.get("phase"): e for e in res.events if e.get("kind") == "phase_end"}
    out = []
    for i, name in enumerate(names):
        chain_end = name in peg and (i + 1 == len(names) or names[i + 1] not in peg)
        ev = ends.get(name)
        if chain_end and ev is not None and ev.get("reason") != CUTOFF:
            out.append(Finding("error", "guidance_no_cutoff",
                               f"PEG flies '{name}' but guidance never cut it off (it ended on "
                               f"{ev.get('reason') or 'its end condition'})",
                               float(ev["time_s"]), "guidance_margin_s"))
    return out


def _phase_limit_deg(scn, ph) -> float | None:
    """Deflection limit of a phase's TVC: the first gimbal of its burning engines (as
    ``engine.dynamics.tvc.phase_tvc`` lumps them); None without a gimbal."""
    for name in ph.burning:
        el = scn.vehicle.element(name)
        if el.solid_motor is not None and el.gimbal is not None:
            return el.gimbal.max_deflection_deg
        for eng in el.engines:
            if eng.gimbal is not None:
                return eng.gimbal.max_deflection_deg
    return None


def _time_share(t: np.ndarray, flags: np.ndarray) -> float:
    """Share of [t0, t_end] where a flag holds, each sample standing for the interval after
    it (samples are uniform inside a 6-DoF phase)."""
    if t.size < 2 or t[-1] <= t[0]:
        return 0.0
    dt = np.diff(t)
    return float(np.sum(dt[flags[:-1]]) / (t[-1] - t[0]))


def tvc_saturation(res) -> list[Finding]:
    """Error (6-DoF): a TVC axis at its deflection limit or its rate limit for more than
    SATURATION_FRACTION of a powered phase."""
    if res.dof != 6 or "tvc_pitch_deg" not in res.channels:
        return []
    scn, out = res.scenario, []
    rate_limit = scn.gnc.actuator.rate_limit_deg_s
    for i, ph in enumerate(scn.mission.phases):
        limit = _phase_limit_deg(scn, ph) if ph.burning else None
        rows = np.nonzero(res.phase_index == i)[0]
        if limit is None or rows.size < 2:
            continue
        t = res.time_s[rows]
        for axis in ("pitch", "yaw", "roll"):
            for channel, lim, what in ((f"tvc_{axis}_deg", limit, "deflection"),
                                       (f"tvc_rate_{axis}_deg_s", rate_limit, "rate")):
                v = np.abs(res.channel(channel)[rows])
                share = _time_share(t, v >= AT_LIMIT * lim)
                if share > SATURATION_FRACTION:
                    j = rows[int(np.argmax(v >= AT_LIMIT * lim))]
                    out.append(Finding(
                        "error", f"tvc_{what}_saturation",
                        f"TVC {axis} {what} at its limit ({lim:g} {_UNIT[what]}) "
                        f"for {100 * share:.1f} % of '{ph.name}' (> {100 * SATURATION_FRACTION:g} %)",
                        float(res.time_s[j]), channel))
    return out


BEYOND_STOP = 1.001
"""A deflection more than 0.1 % past its stop is past the mechanical limit: the stop is hard,
so the actuator model let the engine swing further than the hardware can."""


def tvc_beyond_stop(res) -> list[Finding]:
    """Error (6-DoF): the largest TVC deflection of the flight (``max_tvc_deflection_deg``,
    the peak over every control period) beyond the largest stop of its gimbals (issue 18:
    6.04 deg against a 6 deg stop)."""
    peak = (res.summary or {}).get("max_tvc_deflection_deg")
    scn = res.scenario
    limits = [lim for ph in scn.mission.phases if ph.burning
              and (lim := _phase_limit_deg(scn, ph)) is not None]
    if res.dof != 6 or peak is None or not limits or peak <= BEYOND_STOP * max(limits):
        return []
    return [Finding("error", "tvc_beyond_stop",
                    f"TVC deflection reaches {peak:.3f} deg, past the {max(limits):g} deg stop",
                    None, "max_tvc_deflection_deg")]
