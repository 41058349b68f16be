"""Control analysis at every point: closed-loop poles and loop-at-a-time margins."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .autopilot import AutopilotPoint
from .linear_model import LinearModel
from .loop import closed_loop, control_axes, discrete_plant, open_loop
from .margins import LoopMargins, loop_margins


@dataclass(frozen=True, eq=False)
class PointAnalysis:
    """One point: discrete closed-loop poles and the margins of each axis."""

    time_s: float
    sample_time_s: float
    poles_z: np.ndarray  #: closed-loop eigenvalues in z (plant + controller states)
    margins: dict[str, LoopMargins]  #: axis -> margins (loop broken at that axis)
    drift: np.ndarray | None = None  #: per pole: a lateral-position drift mode (``_drift``)

    @property
    def poles_s(self) -> np.ndarray:
        """Equivalent continuous poles ln(z)/Ts (rad/s); -inf real part for z = 0."""
        with np.errstate(divide="ignore"):
            return np.log(self.poles_z.astype(complex)) / self.sample_time_s

    @property
    def stable(self) -> bool:
        """All |z| < 1; neutral poles on the unit circle (|z| = 1 within 1e-9) are accepted,
        and so are the lateral drift modes (``drift``): the autopilot feeds back attitude
        only, so z and y are integrators that small aerodynamic or orbital terms move off
        z = 1 (``_drift``)."""
        ok = np.abs(self.poles_z) < 1.0 + 1e-9
        if self.drift is not None:
            ok |= self.drift
        return bool(np.all(ok))


def analyze_point(model: LinearModel, autopilot: AutopilotPoint,
                  rigid_band_rad_s: float | None = None,
                  controllers: dict | None = None) -> PointAnalysis:
    """Closed-loop poles and, per axis, rigid and bending margins."""
    plant_d = discrete_plant(model, autopilot, controllers)
    cl = closed_loop(model, autopilot, plant_d)
    modes = model.info.get("bending_frequencies_rad_s", {})
    margins = {}
    for axis in control_axes(model):
        named = [(f"{axis}_mode{i + 1}", w) for i, w in enumerate(modes.get(axis, []))]
        margins[axis] = loop_margins(open_loop(model, autopilot, axis, plant_d), named,
                                     rigid_band_rad_s=rigid_band_rad_s)
    poles, drift = _drift(model, cl.A, autopilot.sample_time_s)
    return PointAnalysis(model.time_s, autopilot.sample_time_s, poles, margins, drift)


DRIFT_GROWTH_1_S = 1e-2  #: a lateral drift doubling in more than 70 s (``_drift``)
DRIFT_SHARE = 0.999  #: eigenvector share of z, y (and their rates) that makes a drift mode


def _drift(model: LinearModel, a: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Closed-loop poles (sorted as ``LoopSystem.poles``) and, per pole, whether it is a
    drift: a pole near z = 1 growing slower than ``DRIFT_GROWTH_1_S`` whose eigenvector lies
    in the lateral position and velocity (share of its norm >= ``DRIFT_SHARE``): the
    position integrators, and in orbit the relative motion of the Clohessy-Wiltshire
    equations (growth up to sqrt(3) n, 2e-3 1/s in low orbit), which attitude control does
    not act on."""
    if not a.size:
        return np.zeros(0, complex), np.zeros(0, bool)
    lam, vec = np.linalg.eig(a)
    lateral = [i for i, s in enumerate(model.states)
               if s.group == "rigid" and s.name.removesuffix("_dot") in ("z", "y")]
    share = np.linalg.norm(vec[lateral], axis=0) / np.linalg.norm(vec, axis=0)
    growth = np.abs(np.log(np.where(lam == 0, 1e-300, lam).astype(complex))) / dt
    drift = (growth < DRIFT_GROWTH_1_S) & (share >= DRIFT_SHARE)
    order = np.lexsort((lam.imag, lam.real))
    return lam[order], drift[order]


def analyze_points(models: Sequence[LinearModel],
                   autopilots: Sequence[AutopilotPoint] | AutopilotPoint,
                   rigid_band_rad_s: float | None = None,
                   progress: Callable[[float, str], None] | None = None) -> MarginsResult:
    """``analyze_point`` at each model, with the matching (or one common) autopilot."""
    if isinstance(autopilots, AutopilotPoint):
        autopilots = [autopilots] * len(models)
    if len(autopilots) != len(models):
        raise ValueError(f"autopilots: {len(autopilots)} given for {len(models)} models")
    out = []
    controllers: dict = {}  # the same gains give the same controller (constant schedules)
    for k, (m, ap) in enumerate(zip(models, autopilots, strict=True)):
        out.append(analyze_point(m, ap, rigid_band_rad_s, controllers))
        if progress is not None:
            progress((k + 1) / len(models), f"point {k + 1}/{len(models)} at t={m.time_s} s")
    return MarginsResult(tuple(out))


@dataclass(frozen=True)
class MarginsResult:
    """Margins and poles over the points of interest."""

    points: tuple[PointAnalysis, ...]

    def to_pandas(self):
        """One row per (point, axis): rigid margins, crossover, stability."""
        import pandas as pd

        rows = []
        for p in self.points:
            max_re = float(np.max(p.poles_s.real)) if p.poles_z.size else -math.inf
            for axis, m in p.margins.items():
                worst_bend = min((b.gain_margin_db for b in m.bending), default=math.nan)
                rows.append({
                    "time_s": p.time_s, "axis": axis, "stable": p.stable,
                    "gain_margin_low_db": m.gain_margin_low_db,
                    "gain_margin_high_db": m.gain_margin_high_db,
                    "phase_margin_deg": m.phase_margin_deg,
                    "delay_margin_s": m.delay_margin_s,
                    "gain_crossover_rad_s": m.gain_crossover_rad_s,
                    "max_pole_real_rad_s": max_re,
                    "min_bending_gain_margin_db": worst_bend,
                })
        return pd.DataFrame(rows)

    def bending_to_pandas(self):
        """One row per (point, axis, mode)."""
        import pandas as pd

        rows = [{"time_s": p.time_s, "axis": axis, **b.__dict__}
                for p in self.points for axis, m in p.margins.items() for b in m.bending]
        return pd.DataFrame(rows)

    def poles_to_pandas(self):
        """One row per closed-loop pole: z, and s = ln(z)/Ts."""
        import pandas as pd

        rows = [{"time_s": p.time_s, "z_real": z.real, "z_imag": z.imag, "s_real": s.real,
                 "s_imag": s.imag} for p in self.points
                for z, s in zip(p.poles_z, p.poles_s, strict=True)]
        return pd.DataFrame(rows)

    def frequency_response(self, index: int, axis: str = "pitch"):
        """Bode/Nichols arrays of the loop at point ``index`` (see ``FrequencyResponse``)."""
        return self.points[index].margins[axis].response
