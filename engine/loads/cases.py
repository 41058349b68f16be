"""Loads of the gust, buffet and thrust-oscillation cases at the analysis times (magnitudes,
not yet factored). See ``engine.loads.gust`` for the gust response formulation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.spec.loadcases import NasaDiscreteGust, TunedCosineGust

from . import gust as g
from .aeroelastic import bending_frequency_hz
from .flight import Flight
from .quasi_static import Lateral, axial_loads
from .stel import Model, thrust_nodes


@dataclass(frozen=True)
class CaseLoads:
    """Peak magnitudes of one gust case at each time and station."""

    name: str
    kind: str
    moment_Nm: np.ndarray  # [T, S]
    shear_N: np.ndarray
    alpha_rad: np.ndarray  # [T] gust angle of attack times its DLF (or k sigma)
    dlf: np.ndarray  # [T]
    length_m: np.ndarray  # [T]: tuned length or worst thickness (NaN for turbulence)


def gust_loads(scn, flight: Flight, unit: Lateral) -> list[CaseLoads]:
    """Each gust case: |M per rad| times the gust angle of attack and its DLF."""
    loads = scn.loads
    f1 = bending_frequency_hz(loads.bending, flight.time_s)
    zeta = loads.bending.damping_ratio
    speed = np.maximum(flight.airspeed_m_s, 1e-3)
    out, table = [], None
    for case in loads.gusts:
        length = np.full(flight.n, np.nan)
        if isinstance(case, NasaDiscreteGust):
            amp = case.amplitude_scale * g.nasa_gust_amplitude(flight.height_m)
            lams = np.linspace(case.thickness_min_m, case.thickness_max_m, case.n_thickness)
            dlf, length = g.nasa_dlf(g.nasa_dlf_table(tuple(lams), zeta), f1, flight.climb_rate_m_s,
                                     lams)
            alpha = np.arctan(amp / speed) * dlf
        elif isinstance(case, TunedCosineGust):
            amp = (g.nasa_gust_amplitude(flight.height_m) if case.amplitude_m_s is None
                   else np.full(flight.n, case.amplitude_m_s))
            table = table or g.cosine_dlf_table(zeta)
            lengths = np.geomspace(case.length_min_m, case.length_max_m, case.n_lengths)
            dlf, length = g.tuned_cosine_dlf(table, f1, speed, lengths)
            alpha = np.arctan(amp / speed) * dlf
        else:
            alt = flight.height_m + scn.mission.launch_site.altitude_m
            rms = np.interp(alt, case.rms_altitude_m, case.rms_m_s)
            sigma = g.von_karman_alpha_rms(f1, speed, rms, case.length_scale_m,
                                           case.von_karman_constant, zeta)
            alpha = case.k_sigma * sigma
            dlf = np.full(flight.n, np.nan)
        out.append(CaseLoads(name=case.name, kind=case.kind,
                             moment_Nm=np.abs(unit.moment_Nm) * alpha[:, None],
                             shear_N=np.abs(unit.shear_N) * alpha[:, None], alpha_rad=alpha,
                             dlf=dlf, length_m=length))
    return out


def buffet_loads(scn, model: Model, flight: Flight, unit: Lateral):
    """(moment, shear) [T, S]: the envelope of the buffet entries."""
    shape = (flight.n, model.grid.x_m.size)
    moment, shear = np.zeros(shape), np.zeros(shape)
    slope = np.where(model.cn_alpha_per_rad > 0, model.cn_alpha_per_rad, np.inf)
    for b in scn.loads.buffet:
        inside = (flight.mach >= b.mach[0]) & (flight.mach <= b.mach[-1])
        if b.kind == "amplitude":
            dcn = np.where(inside, np.interp(flight.mach, b.mach, b.delta_cn), 0.0) / slope
            moment = np.maximum(moment, np.abs(unit.moment_Nm) * dcn[:, None])
            shear = np.maximum(shear, np.abs(unit.shear_N) * dcn[:, None])
            continue
        rows = np.asarray(b.bending_moment_Nm, dtype=float)
        at_mach = np.array([np.interp(flight.mach, b.mach, rows[:, s])
                            for s in range(rows.shape[1])]).T  # [T, stations of the table]
        m = np.array([np.interp(model.grid.x_m, b.station_m, r, left=0.0, right=0.0)
                      for r in at_mach])
        scale = np.where(inside, flight.q_Pa if b.per_q else 1.0, 0.0)
        moment = np.maximum(moment, np.abs(m) * scale[:, None])
    return moment, shear


def thrust_oscillation_loads(scn, model: Model, flight: Flight):
    """(mean, amplitude) of the axial force [T, S] from the thrust oscillations, reacted by the
    axial inertia (quasi-static)."""
    index = {e.name: k for k, e in enumerate(scn.vehicle.elements)}
    shape = (flight.n, model.grid.x_m.size)
    mean, amp = np.zeros(shape), np.zeros(shape)
    for to in scn.loads.thrust_oscillation:
        k = index[to.element]
        only = np.zeros_like(flight.element_thrust_N)
        only[:, k] = flight.element_thrust_N[:, k]
        unit = axial_loads(model.grid, model.mass, thrust_nodes(scn, model.grid, only))
        mean += to.mean_fraction * unit.compression_N
        amp += to.amplitude_fraction * np.abs(unit.compression_N)
    return mean, amp
