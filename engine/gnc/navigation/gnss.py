"""GNSS receiver model: antenna position and velocity fixes in frame I with white noise.

A fix is the true antenna position r_I [m] and velocity v_I [m/s] plus independent Gaussian
noise of the spec's sigma per axis (no clock, multipath or latency model: the errors are
white, which is what the filter assumes). The antenna sits at a station along the body axis;
``antenna_truth`` moves a CG state to it (rigid body).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.spec.sensors import Gnss

from .strapdown import cross3, dcm_of


@dataclass(frozen=True)
class GnssFix:
    """Antenna position r_I [m] and velocity v_I [m/s], frame I."""

    r_I: np.ndarray
    v_I: np.ndarray


def antenna_truth(r_I, v_I, q_BI, omega_B, lever_B) -> GnssFix:
    """True antenna state from the CG state: r + C_IB l, v + C_IB (omega x l).

    ``lever_B`` [m] is the antenna position from the CG in body axes (None: at the CG).
    """
    if lever_B is None:
        return GnssFix(np.asarray(r_I, float), np.asarray(v_I, float))
    q = np.asarray(q_BI, float)
    c_ib = dcm_of(q * np.array([1.0, -1.0, -1.0, -1.0]))
    w = np.zeros(3) if omega_B is None else np.asarray(omega_B, float)
    return GnssFix(np.asarray(r_I, float) + c_ib @ lever_B,
                   np.asarray(v_I, float) + c_ib @ cross3(w, lever_B))


class GnssModel:
    """Noisy fixes of an ``engine.spec.sensors.Gnss``, drawing from ``rng``."""

    def __init__(self, spec: Gnss, rng: np.random.Generator):
        self.spec = spec
        self.rng = rng

    def measure(self, truth: GnssFix) -> GnssFix:
        s = self.spec
        noise = self.rng.standard_normal(6)
        return GnssFix(truth.r_I + s.position_sigma_m * noise[:3],
                       truth.v_I + s.velocity_sigma_m_s * noise[3:])
