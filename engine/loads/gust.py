"""Gust models of reference 002 and the first-mode response used to size gust loads.

- NASA discrete gust, eq. (2.73) shape and (2.74) 1-percent-risk amplitude vs base height.
- Discrete 1-cos gust, f_G = V/L_G and w = 2 pi f_G (eq. 1-2).
- Von Karman spectrum, eq. (B-2).

Gust response (quasi-static hook): a gust normal to the flight adds an angle of attack
atan(u_g / V); its rigid, untrimmed bending moment per radian (``engine.loads.run``) is
amplified by the peak response of a single-degree-of-freedom oscillator at the first bending
frequency to the gust's time history (the dynamic load factor, DLF). The 6-DoF bending data
(mode shapes, several modes) will replace the single mode through the same inputs.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter, ss2tf

EDGE_M = 30.0  # eq. (2.73): 1-cos build-up and decay over 30 m


def nasa_gust_amplitude(base_height_m) -> np.ndarray:
    """Eq. (2.74): 6 m/s below 300 m, 6 + 3/700 (H_b - 300) up to 1000 m, 9 m/s above."""
    h = np.asarray(base_height_m, dtype=float)
    return np.clip(6.0 + 3.0 / 700.0 * (h - 300.0), 6.0, 9.0)


def nasa_gust_profile(height_m, base_height_m: float, thickness_m: float, amplitude_m_s: float):
    """Eq. (2.73): gust speed at heights ``height_m`` for a gust of base H_b and thickness
    lambda (60 <= lambda <= 300 m); zero outside [H_b, H_b + lambda]."""
    z = np.asarray(height_m, dtype=float) - base_height_m
    lam, a = thickness_m, amplitude_m_s
    rise = 0.5 * a * (1 - np.cos(np.pi / EDGE_M * z))
    fall = 0.5 * a * (1 - np.cos(np.pi / EDGE_M * (z - lam)))
    out = np.where(z <= EDGE_M, rise, np.where(z <= lam - EDGE_M, a, fall))
    return np.where((z >= 0) & (z <= lam), out, 0.0)


def cosine_gust(t_s, speed_m_s: float, length_m: float, amplitude_m_s: float):
    """(A/2)(1 - cos w t) for 0 <= t <= L_G/V, with w = 2 pi V/L_G (eq. 1-2); zero after."""
    t = np.asarray(t_s, dtype=float)
    w = 2 * np.pi * speed_m_s / length_m
    return np.where((t >= 0) & (t <= length_m / speed_m_s), 0.5 * amplitude_m_s * (1 - np.cos(
        w * t)), 0.0)


def von_karman_psd(f_hz, rms_m_s, length_m: float, speed_m_s, a: float = 1.339):
    """Eq. (B-2): S_v(f) = v_rms^2 (2L/U) (1 + 8/3 (2 pi a f L/U)^2) / (1 + (2 pi a f L/U)^2)^(11/6),
    one-sided, in (m/s)^2/Hz."""
    f = np.asarray(f_hz, dtype=float)
    u = np.asarray(speed_m_s, dtype=float)
    y2 = (2 * np.pi * a * f * length_m / u) ** 2
    return np.asarray(rms_m_s) ** 2 * (2 * length_m / u) * (1 + 8 / 3 * y2) / (1 + y2) ** (11 / 6)


def sdof_peak(profiles: np.ndarray, dt_periods: float, damping: float) -> np.ndarray:
    """Peak |x| of x'' + 2 zeta w x' + w^2 x = w^2 u(t), from rest, for each row of ``profiles``
    (u sampled every ``dt_periods`` natural periods, held over each step, then free decay for
    two periods). Equals 1 for a slowly applied unit load: the dynamic load factor. The exact
    zero-order-hold discretization runs as a recursive filter over each row."""
    w = 2 * np.pi
    a = np.array([[0.0, 1.0], [-w * w, -2 * damping * w]])
    ad = expm(a * dt_periods)
    bd = np.linalg.solve(a, ad - np.eye(2)) @ np.array([0.0, w * w])
    num, den = ss2tf(ad, bd[:, None], np.array([[1.0, 0.0]]), np.zeros((1, 1)))
    u = np.concatenate([profiles, np.zeros((profiles.shape[0], int(2 / dt_periods)))], axis=1)
    return np.max(np.abs(lfilter(num[0], den, u, axis=1)), axis=1)


@lru_cache(maxsize=16)
def cosine_dlf_table(damping: float, r_max: float = 20.0, n: int = 240,
                     steps_per_period: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """DLF of the 1-cos pulse vs r = f_n / f_G = f_n L_G / V (pulse length in natural periods),
    on a log grid 0.02..r_max. Beyond r_max the pulse is slow and the DLF is taken as 1."""
    r = np.geomspace(0.02, r_max, n)
    dt = 1.0 / steps_per_period
    t = np.arange(0.0, r_max + dt, dt)
    prof = np.where(t[None, :] <= r[:, None],
                    0.5 * (1 - np.cos(2 * np.pi * t[None, :] / r[:, None])), 0.0)
    return _frozen(r), _frozen(sdof_peak(prof, dt, damping))


def tuned_cosine_dlf(table: tuple[np.ndarray, np.ndarray], f1_hz, speed_m_s, lengths_m):
    """(DLF, tuned length) per time: the 1-cos gust length giving the largest DLF."""
    r_grid, dlf = table
    r = np.outer(np.asarray(f1_hz) / np.asarray(speed_m_s), lengths_m)  # [T, K]
    val = np.where(r > r_grid[-1], 1.0, np.interp(np.log(r), np.log(r_grid), dlf))
    k = np.argmax(val, axis=1)
    return val[np.arange(r.shape[0]), k], np.asarray(lengths_m)[k]


@lru_cache(maxsize=16)
def nasa_dlf_table(thicknesses_m: tuple[float, ...], damping: float, cap_periods: float = 20.0, n: int = 60,
                   steps_per_period: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """DLF of the eq. (2.73) gust [n, L] vs p = f_1 * 30 m / climb rate (edge duration in
    natural periods, log grid 0.02..cap) for each thickness. Plateaus longer than the window
    (``cap_periods``) are cut: the response has settled by then."""
    lam = np.asarray(thicknesses_m, dtype=float)
    p = np.geomspace(0.02, cap_periods, n)
    dt = 1.0 / steps_per_period
    t = np.arange(0.0, cap_periods + dt, dt)
    z = (EDGE_M * t[None, None, :] / p[:, None, None])  # metres into the gust
    prof = nasa_gust_profile(z, 0.0, lam[None, :, None], 1.0)
    return _frozen(p), _frozen(sdof_peak(prof.reshape(-1, t.size), dt, damping).reshape(
        n, lam.size))


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def nasa_dlf(table: tuple[np.ndarray, np.ndarray], f1_hz, climb_rate_m_s, thicknesses_m):
    """(DLF, worst thickness) per time of the eq. (2.73) gust flown through at the climb rate
    (a horizontal gust layer); edges slower than the table's window give the quasi-static 1."""
    p_grid, dlf = table
    vz = np.maximum(np.abs(np.asarray(climb_rate_m_s, dtype=float)), 1e-3)
    p = EDGE_M * np.asarray(f1_hz, dtype=float) / vz
    lp = np.log(np.clip(p, p_grid[0], None))
    val = np.stack([np.interp(lp, np.log(p_grid), dlf[:, k]) for k in range(dlf.shape[1])],
                   axis=1)
    val = np.where((p > p_grid[-1])[:, None], 1.0, val)
    k = np.argmax(val, axis=1)
    return val[np.arange(p.size), k], np.asarray(thicknesses_m, dtype=float)[k]


def von_karman_alpha_rms(f1_hz, speed_m_s, rms_m_s, length_m: float, a: float,
                         damping: float, n: int = 600) -> np.ndarray:
    """RMS of the first-mode-amplified gust angle of attack, sqrt(int S_v |H|^2 df) / V, per
    time; |H|^2 = 1 / ((1 - r^2)^2 + (2 zeta r)^2), r = f / f_1."""
    f1 = np.asarray(f1_hz, dtype=float)[:, None]
    u = np.asarray(speed_m_s, dtype=float)[:, None]
    f_c = u / (2 * np.pi * a * length_m)  # corner of the spectrum
    lo, hi = 1e-4 * np.minimum(f_c, f1), 1e3 * np.maximum(f_c, f1)
    s = np.linspace(0.0, 1.0, n)[None, :]
    f_log = lo * (hi / lo) ** s
    f_res = f1 * (1 + 0.3 * (2 * s[:, ::2] - 1))  # resolve the resonance (bandwidth 2 zeta f_1)
    f = np.sort(np.concatenate([f_log, f_res], axis=1), axis=1)
    r = f / f1
    h2 = 1.0 / ((1 - r**2) ** 2 + (2 * damping * r) ** 2)
    psd = von_karman_psd(f, np.asarray(rms_m_s)[:, None], length_m, u, a)
    var = np.trapezoid(psd * h2 * f, np.log(f), axis=1)  # in ln f: even on the log grid
    return np.sqrt(var) / u[:, 0]
