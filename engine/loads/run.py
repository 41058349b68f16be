"""``compute_loads``: station loads of a scenario along a simulated trajectory.

Steps: pick the analysis times (``flight``), discretize the vehicle at each (``stel.Model``),
solve the steady loads (``stel``), the gust, buffet and thrust-oscillation cases (``cases``),
factor and combine them by eq. (3) or (4) of reference 002 (``combine``), and compare with the
allowables (``indicators``). Everything is vectorized over the analysis times.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np

from . import combine as cb
from .cases import buffet_loads, gust_loads, thrust_oscillation_loads
from .flight import choose_times, flight_at
from .indicators import allowables_at, indicator, margin_of_safety, peaks
from .quasi_static import rigid_body
from .result import LoadsResult, kind_name
from .stel import build_model, steady_loads, unit_alpha_loads

log = logging.getLogger(__name__)


def compute_loads(scenario, trajectory, *, tvc_force_N: np.ndarray | None = None,
                  progress: Callable[[float, str], None] | None = None,
                  should_cancel: Callable[[], bool] | None = None) -> LoadsResult:
    """Loads of ``scenario.loads`` on ``trajectory`` (an ``engine.results.SimulationResult``).

    ``tvc_force_N`` (one value per analysis time, the hook for a 6-DoF side-force history)
    replaces the 3-DoF trim force. Raises ValueError without a loads section.
    """
    scn = scenario if scenario is not None else trajectory.scenario
    if scn.loads is None:
        raise ValueError("loads: the scenario has no loads section")
    loads = scn.loads
    idx, labels = choose_times(trajectory, loads.times)
    flight = flight_at(trajectory, idx, labels)
    _step(progress, should_cancel, 0.1, f"{flight.n} analysis times")
    model = build_model(scn, flight)
    steady = steady_loads(scn, model, flight, tvc_force_N)
    unit = unit_alpha_loads(model, flight)
    _step(progress, should_cancel, 0.4, "steady loads")
    gusts = gust_loads(scn, flight, unit)
    buffet_m, buffet_v = buffet_loads(scn, model, flight, unit)
    to_mean, to_amp = thrust_oscillation_loads(scn, model, flight)
    _step(progress, should_cancel, 0.8, "gust, buffet and thrust oscillation")
    comb = _combine(loads, steady, gusts, (buffet_m, buffet_v), (to_mean, to_amp),
                    allowables_at(loads.allowables, model.grid.x_m))
    lat = steady.lateral
    res = LoadsResult(
        station_m=model.grid.x_m, time_s=flight.time_s, phase_index=flight.phase_index,
        labels=flight.labels, gust_names=tuple(c.name for c in gusts),
        axial_N=steady.axial.compression_N, shear_N=lat.shear_N, bending_Nm=lat.moment_Nm,
        gust_shear_N=comb.pop("gust_v")[:len(gusts)], gust_bending_Nm=comb.pop("gust_m")[
            :len(gusts)],
        gust_length_m=np.array([c.length_m for c in gusts]).reshape(len(gusts), flight.n),
        gust_dlf=np.array([c.dlf for c in gusts]).reshape(len(gusts), flight.n),
        buffet_shear_N=buffet_v, buffet_bending_Nm=buffet_m, to_mean_axial_N=to_mean,
        to_amplitude_axial_N=to_amp, **comb, tvc_force_N=lat.tvc_force_N,
        tvc_deflection_deg=np.degrees(np.arcsin(np.clip(np.divide(
            lat.tvc_force_N, model.gimbal_thrust_N, out=np.zeros(flight.n),
            where=model.gimbal_thrust_N > 0), -1, 1))),
        x_cg_m=rigid_body(model.grid, model.mass).x_cg_m, qalpha_Pa_deg=flight.qalpha_Pa_deg,
        residual_shear=_relative(lat.tail_shear_N, lat.shear_N),
        residual_moment=_relative(lat.tail_moment_Nm, lat.moment_Nm),
        **_stel_fields(steady.aeroelastic, flight.n),
    )
    res = _with_summary(res, scn, trajectory, gusts)
    _step(progress, should_cancel, 1.0, "loads done")
    return res


def _stel_fields(corr, n: int) -> dict[str, np.ndarray]:
    if corr is None:
        nan = np.full(n, np.nan)
        return {"stel_eta_m": nan, "stel_amplification": nan.copy(),
                "stel_divergence_margin": nan.copy()}
    return {"stel_eta_m": corr.eta_m, "stel_amplification": corr.amplification,
            "stel_divergence_margin": corr.divergence_margin}


def _stel_summary(res: LoadsResult, on: bool) -> dict:
    """The static aeroelastic correction per analysis time (summary.json ``stel_aeroelastic``)."""
    if not on:
        return {"enabled": False}
    amp, margin = res.stel_amplification, res.stel_divergence_margin
    applied = np.isfinite(margin)

    def listed(a: np.ndarray) -> list:
        return [_finite(v) for v in a]

    out = {"enabled": True, "note": "null: not applied (the stack is not the lift-off stack)",
           "time_s": res.time_s.tolist(), "eta_m": listed(res.stel_eta_m),
           "amplification": listed(amp), "divergence_margin": listed(margin),
           "max_amplification": None, "min_divergence_margin": None, "min_margin_time_s": None}
    if applied.any():
        j = int(np.nanargmin(margin))
        out.update(max_amplification=float(np.nanmax(amp)),
                   min_divergence_margin=float(margin[j]), min_margin_time_s=float(res.time_s[j]))
    return out


def _step(progress, should_cancel, fraction: float, message: str) -> None:
    if should_cancel is not None and should_cancel():
        raise InterruptedError("cancelled")
    if progress is not None:
        progress(fraction, message)


def _combine(loads, steady, gusts, buffet, thrust_osc, allow) -> dict[str, np.ndarray]:
    """Factored loads combined by the chosen rule for every gust case, the indicators, and
    the governing gust case per time and station."""
    uf, rule = loads.uncertainty, loads.combination
    buffet_m, buffet_v = buffet
    empty = np.zeros((1, *buffet_m.shape))
    g_m = np.stack([c.moment_Nm for c in gusts]) if gusts else empty
    g_v = np.stack([c.shear_N for c in gusts]) if gusts else empty
    lat = steady.lateral
    comb_m = cb.combine_lateral(rule.rule, uf.stel * lat.moment_Nm, uf.gust * g_m,
                                uf.buffet_loads * buffet_m, rule.dispersion_fraction)
    comb_v = cb.combine_lateral(rule.rule, uf.stel * lat.shear_N, uf.gust * g_v,
                                uf.buffet_loads * buffet_v, rule.dispersion_fraction)
    ax_max, ax_min = cb.combine_axial(rule.rule, uf.stel * steady.axial.compression_N,
                                      uf.thrust_oscillation * thrust_osc[0],
                                      uf.thrust_oscillation * thrust_osc[1],
                                      rule.dispersion_fraction)
    ind = indicator(allow, ax_max[None], comb_v, comb_m)  # [G, T, S]
    worst = _worst_gust(ind.value, comb_m)

    def take(a: np.ndarray) -> np.ndarray:
        return np.take_along_axis(a, worst[None], axis=0)[0]

    return {"gust_m": g_m, "gust_v": g_v, "combined_axial_max_N": ax_max,
            "combined_axial_min_N": ax_min, "combined_shear_N": take(comb_v),
            "combined_bending_Nm": take(comb_m), "critical_gust": worst,
            "indicator": take(ind.value), "indicator_kind": take(ind.kind), "allowables": allow}


def _worst_gust(ind: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """[T, S]: the gust case governing each point (largest indicator, else largest moment)."""
    if np.all(np.isnan(ind)):
        return np.argmax(moment, axis=0)
    return np.argmax(np.where(np.isnan(ind), -np.inf, ind), axis=0)


def _relative(tail: np.ndarray, values: np.ndarray) -> np.ndarray:
    peak = np.max(np.abs(values), axis=1)
    return np.divide(np.abs(tail), peak, out=np.zeros_like(peak), where=peak > 0)


def _finite(v: float) -> float | None:
    return float(v) if math.isfinite(float(v)) else None


def _station_rows(res: LoadsResult) -> list[dict]:
    peak, j = peaks(res.indicator)
    ms = margin_of_safety(peak)
    rows = []
    for s, x in enumerate(res.station_m):
        t = int(j[s])
        has = not np.isnan(peak[s])
        rows.append({
            "station_m": float(x), "peak_indicator": _finite(peak[s]) if has else None,
            "margin_of_safety": _finite(ms[s]) if has else None,
            "time_s": float(res.time_s[t]) if has else None,
            "label": res.labels[t] if has else "",
            "gust_case": res.gust_names[int(res.critical_gust[t, s])] if has and res.gust_names
            else "",
            "kind": kind_name(int(res.indicator_kind[t, s])) if has else "",
            "combined_axial_max_N": float(res.combined_axial_max_N[:, s].max()),
            "combined_bending_max_Nm": float(res.combined_bending_Nm[:, s].max()),
        })
    return rows


def _with_summary(res: LoadsResult, scn, traj, gusts) -> LoadsResult:
    from dataclasses import replace

    from engine import __version__

    loads = scn.loads
    rows = _station_rows(res)
    checked = [r for r in rows if r["peak_indicator"] is not None]
    crit = max(checked, key=lambda r: r["peak_indicator"]) if checked else None
    qa = float(np.max(traj.channel("qalpha_Pa_deg")))
    summary = {
        "scenario": scn.name, "scenario_hash": scn.content_hash(), "engine_version": __version__,
        "combination_rule": loads.combination.rule, "trim": loads.trim,
        "uncertainty_factors": loads.uncertainty.model_dump(),
        "n_times": int(res.time_s.size), "n_stations": int(res.station_m.size),
        "max_indicator": crit["peak_indicator"] if crit else None,
        "min_margin_of_safety": crit["margin_of_safety"] if crit else None,
        "critical": crit, "passed": None if crit is None else bool(crit["peak_indicator"] <= 1),
        "failed_stations": [r["station_m"] for r in checked if r["peak_indicator"] > 1.0],
        "analysis_times": [{"time_s": float(t), "label": lab}
                           for t, lab in zip(res.time_s, res.labels, strict=True) if lab],
        "max_qalpha": {"value_Pa_deg": qa, "time_s": float(
            traj.time_s[int(np.argmax(traj.channel("qalpha_Pa_deg")))])},
        "qalpha_indicator": (qa / loads.qalpha_allowable_Pa_deg
                             if loads.qalpha_allowable_Pa_deg else None),
        "max_tvc_deflection_deg": float(np.max(np.abs(res.tvc_deflection_deg))),
        "audit": list(traj.summary.get("audit", [])),  # the flight audit of the trajectory
        "equilibrium_residual": {"shear": float(np.max(res.residual_shear)),
                                 "moment": float(np.max(res.residual_moment))},
        "gust_cases": [{"name": c.name, "kind": c.kind,
                        "max_bending_Nm": float(np.max(c.moment_Nm)),
                        "max_dlf": _finite(np.nanmax(c.dlf)) if np.any(np.isfinite(c.dlf))
                        else None} for c in gusts],
        "stel_aeroelastic": _stel_summary(res, loads.stel_aeroelastic),
        "stations": rows,
    }
    summary["verdicts"] = verdicts(summary)
    return replace(res, summary=summary)


def verdicts(summary: dict) -> list[dict]:
    """Requirement verdicts: the load indicator <= 1 overall and at each failing station, and
    the Q-alpha indicator <= 1 (``engine.requirements`` Verdict dictionaries)."""
    from engine.requirements.evaluate import Verdict

    out = []
    if summary["max_indicator"] is not None:
        mx = summary["max_indicator"]
        out.append(Verdict("load indicator", "max_indicator <= 1", mx <= 1.0, 1.0 - mx, "1",
                           (mx, 1.0), (False, True)))
        for r in summary["stations"]:
            li = r["peak_indicator"]
            if li is not None and li > 1.0:
                out.append(Verdict(f"load indicator at {r['station_m']:.3f} m",
                                   f"indicator(x = {r['station_m']:.3f} m) <= 1", False,
                                   1.0 - li, "1", (li, 1.0), (False, True)))
    qi = summary["qalpha_indicator"]
    if qi is not None:
        out.append(Verdict("Q-alpha indicator", "max_qalpha / qalpha_allowable <= 1", qi <= 1,
                           1.0 - qi, "1", (qi, 1.0), (False, True)))
    return [v.as_dict() for v in out]
