"""Gust models against the equations of reference 002 (Irvine, Combined Ascent Loads, Rev J)
and the first-mode response against closed-form solutions."""

from __future__ import annotations

import numpy as np
import pytest

from engine.loads import gust as g


@pytest.mark.parametrize("base_m, amplitude", [
    (0.0, 6.0), (150.0, 6.0), (299.0, 6.0),  # below 300 m: 6 m/s
    (300.0, 6.0), (650.0, 7.5), (1000.0, 9.0),  # 6 + 3/700 (H_b - 300): 650 m -> 6 + 1.5
    (1001.0, 9.0), (12000.0, 9.0),  # above 1000 m: 9 m/s
])
def test_nasa_gust_amplitude_eq_2_74(base_m, amplitude):
    """Eq. (2.74) by hand: A = 6 m/s (H_b < 300 m), 3/700 (H_b - 300) + 6 (300..1000 m),
    9 m/s (H_b > 1000 m)."""
    assert g.nasa_gust_amplitude(base_m) == pytest.approx(amplitude, abs=1e-12)


def test_nasa_gust_shape_eq_2_73():
    """Eq. (2.73) with H_b = 500 m, lambda = 200 m, A = 8 m/s, by hand:
    H - H_b = 7.5 m: 4 (1 - cos(pi/4)) = 1.171573; 15 m: 4 (1 - cos(pi/2)) = 4; 30 m: 8;
    100 m (plateau): 8; 185 m: 4 (1 - cos(-pi/2)) = 4; 200 m: 0; outside the layer: 0."""
    h = 500.0 + np.array([-10.0, 0.0, 7.5, 15.0, 30.0, 100.0, 170.0, 185.0, 200.0, 230.0])
    u = g.nasa_gust_profile(h, 500.0, 200.0, 8.0)
    expected = [0.0, 0.0, 4 * (1 - np.cos(np.pi / 4)), 4.0, 8.0, 8.0, 8.0, 4.0, 0.0, 0.0]
    assert u == pytest.approx(expected, abs=1e-12)


def test_tuned_cosine_gust_eq_1_2():
    """(A/2)(1 - cos wt), w = 2 pi f_G, f_G = V/L_G (eq. 1-2). V = 400 m/s, L_G = 200 m:
    f_G = 2 Hz; t = 0.125 s: A/2; 0.25 s: A; 0.5 s: 0; after the gust (0.6 s): 0."""
    u = g.cosine_gust([0.0, 0.125, 0.25, 0.375, 0.5, 0.6], 400.0, 200.0, 9.0)
    assert u == pytest.approx([0.0, 4.5, 9.0, 4.5, 0.0, 0.0], abs=1e-12)


def test_von_karman_spectrum_integrates_to_the_variance():
    """Eq. (B-2) is one-sided with variance v_rms^2: with y = 2 pi a f L/U the integral is
    v_rms^2 / (pi a) * int_0^inf (1 + 8/3 y^2)/(1 + y^2)^(11/6) dy, and the y-integral equals
    sqrt(pi) Gamma(4/3)/(2 Gamma(11/6)) + (8/3) sqrt(pi) Gamma(1/3)/(4 Gamma(11/6)) = 4.2065
    = pi * 1.339 (von Karman constant). Integrated numerically over frequency here."""
    rms, length, speed = 25.9, 762.0, 300.0
    f = np.concatenate([[0.0], np.geomspace(1e-9, 1e6, 400_001)])
    var = np.trapezoid(g.von_karman_psd(f, rms, length, speed), f)
    assert var == pytest.approx(rms**2, rel=2e-4)
    assert g.von_karman_psd(0.0, rms, length, speed) == pytest.approx(rms**2 * 2 * length / speed)


def test_von_karman_response_without_resonance_is_sigma_over_speed():
    """A mode far above the spectrum and damped to a flat response (zeta = 1/sqrt 2, |H| = 1
    below it, no resonant peak) passes the gust unchanged: RMS gust angle = v_rms / V."""
    sigma = g.von_karman_alpha_rms(np.array([1e4]), np.array([300.0]), np.array([20.0]), 762.0,
                                   1.339, 2**-0.5)
    assert sigma[0] == pytest.approx(20.0 / 300.0, rel=2e-3)


def _resonant_closed_form() -> float:
    """Undamped x'' + w^2 x = w^2 (1 - cos wt)/2 from rest (gust frequency = mode frequency):
    x = (1 - cos wt)/2 - (wt/4) sin wt during the pulse; afterwards free vibration of amplitude
    |x'(2 pi/w)|/w = pi/2. Peak = max of both."""
    th = np.linspace(0.0, 2 * np.pi, 200_001)
    during = np.max(np.abs(0.5 * (1 - np.cos(th)) - th / 4 * np.sin(th)))
    return max(during, np.pi / 2)


def test_sdof_peak_matches_the_resonant_closed_form():
    dt = 1.0 / 400
    t = np.arange(0.0, 1.0 + dt / 2, dt)
    u = 0.5 * (1 - np.cos(2 * np.pi * t))
    peak = g.sdof_peak(u[None, :], dt, 1e-6)[0]
    assert peak == pytest.approx(_resonant_closed_form(), rel=1e-2)


def test_slow_gust_is_quasi_static():
    """A gust many periods long loads the mode statically: DLF -> 1."""
    dt = 0.02
    t = np.arange(0.0, 40.0, dt)
    u = 0.5 * (1 - np.cos(2 * np.pi * t / 40.0))
    assert g.sdof_peak(u[None, :], dt, 0.02)[0] == pytest.approx(1.0, abs=0.01)


def test_tuned_gust_peaks_when_gust_frequency_equals_bending_frequency():
    """Searching L_G, the response peaks where f_G = V/L_G equals the bending frequency f_1
    (eq. 1): V = 300 m/s, f_1 = 3 Hz -> L_G = 100 m; the peak is the resonant closed form."""
    table = g.cosine_dlf_table(1e-4)
    lengths = np.geomspace(10.0, 1000.0, 801)
    dlf, tuned = g.tuned_cosine_dlf(table, np.array([3.0]), np.array([300.0]), lengths)
    assert tuned[0] == pytest.approx(100.0, rel=0.05)
    assert dlf[0] == pytest.approx(_resonant_closed_form(), rel=1e-2)
    r_grid, values = table
    assert r_grid[np.argmax(values)] == pytest.approx(1.0, rel=0.05)


def test_nasa_gust_flown_slowly_is_quasi_static_and_fast_amplifies():
    """Climbing at 1 m/s through 30 m edges with a 3 Hz mode (90 periods): DLF 1. At 300 m/s
    (0.3 periods per edge) the 60 m gust is a short 1-cos pulse and a 300 m one a near-square
    pulse: both amplify (a square pulse of a lightly damped mode reaches nearly 2)."""
    lams = np.array([60.0, 300.0])
    table = g.nasa_dlf_table(tuple(lams), 0.01)
    slow, _ = g.nasa_dlf(table, np.array([3.0]), np.array([1.0]), lams)
    fast, worst = g.nasa_dlf(table, np.array([3.0]), np.array([300.0]), lams)
    assert slow[0] == pytest.approx(1.0, abs=0.02)
    assert 1.5 < fast[0] <= 2.0 and worst[0] in lams
