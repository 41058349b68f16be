"""Combination of the load sources, reference 002 equations (3) and (4).

Eq. (3), JSC-65829 Appendix B 2.5.1:
    L = 1 STEL + 1/3 GUST + 0.335 BUFFET + MEAN TO
        + sqrt((2/3 GUST)^2 + (0.665 BUFFET)^2 + (TO - MEAN TO)^2)
Eq. (4), Titan IV maximum airloads (VII.M-16):
    M = 1 M_STEL + 1/3 M_GUST + 0.415 M_BUFFET
        + sqrt((2/3 M_GUST)^2 + (0.585 M_BUFFET)^2 + M_DISPERSIONS^2)

Inputs are magnitudes (gust, buffet and the thrust-oscillation amplitude TO - MEAN TO act in
either sense) already multiplied by their uncertainty factors; STEL and MEAN TO are signed.
"""

from __future__ import annotations

import numpy as np


def jsc_65829(stel, gust, buffet, to_mean=0.0, to_amplitude=0.0) -> np.ndarray:
    """Eq. (3): the combined load (largest in the sense of STEL + MEAN TO)."""
    return (np.asarray(stel) + gust / 3.0 + 0.335 * np.asarray(buffet) + to_mean
            + _rss(2.0 / 3.0 * np.asarray(gust), 0.665 * np.asarray(buffet),
                   np.asarray(to_amplitude)))


def titan_iv(stel, gust, buffet, dispersions=0.0) -> np.ndarray:
    """Eq. (4): the combined moment."""
    return (np.asarray(stel) + gust / 3.0 + 0.415 * np.asarray(buffet)
            + _rss(2.0 / 3.0 * np.asarray(gust), 0.585 * np.asarray(buffet),
                   np.asarray(dispersions)))


def _rss(*terms) -> np.ndarray:
    return np.sqrt(sum(np.asarray(t, dtype=float) ** 2 for t in terms))


def combine_lateral(rule: str, stel, gust, buffet, dispersion_fraction: float = 0.0):
    """Combined magnitude of a lateral load (shear or moment): STEL taken as |STEL| (the
    vehicle is axisymmetric, the gust adds in the sense of the static load)."""
    s = np.abs(stel)
    if rule == "titan_iv":
        return titan_iv(s, gust, buffet, dispersion_fraction * s)
    return jsc_65829(s, gust, buffet)


def combine_axial(rule: str, stel, to_mean, to_amplitude, dispersion_fraction: float = 0.0):
    """(largest, smallest) combined axial force, compression positive. Eq. (3) carries the
    thrust oscillation; under eq. (4), a moment rule, it adds linearly with its dispersion."""
    stel = np.asarray(stel, dtype=float)
    mean = stel + to_mean
    if rule == "titan_iv":
        spread = np.abs(to_amplitude) + dispersion_fraction * np.abs(stel)
    else:
        spread = np.abs(to_amplitude)
    return mean + spread, mean - spread
