"""Load indicators (reference 002 Appendix G): combined load over the allowable per station.

Appendix G item 5: the loads are normalized by the vehicle's capability at every x-station; a
value above 1.0 means the assumed limit load is exceeded. The indicator of a station is the
largest ratio among the allowables given (axial compression, bending moment, shear, equivalent
axial load P + 2M/R with P the compression). Margin of safety: MS = 1/indicator - 1.
Appendix G item 1, the Q-alpha indicator, is Q-alpha over its allowable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

KINDS = ("axial", "bending", "shear", "equivalent_axial")


def allowables_at(allowables, x_m: np.ndarray) -> dict[str, np.ndarray]:
    """Allowables and radius on the stations (linear; NaN outside the allowables' stations)."""
    if allowables is None:
        return {}
    xs = np.asarray(allowables.station_m)
    out = {}
    fields = {"axial": "axial_compression_N", "bending": "bending_moment_Nm",
              "shear": "shear_N", "equivalent_axial": "equivalent_axial_N",
              "radius": "radius_m"}
    for key, name in fields.items():
        values = getattr(allowables, name)
        if values is not None:
            out[key] = np.interp(x_m, xs, values, left=np.nan, right=np.nan)
    return out


def equivalent_axial(compression_N, moment_Nm, radius_m) -> np.ndarray:
    """P + 2M/R: the peak running load of a thin shell times its circumference 2 pi R."""
    return np.asarray(compression_N) + 2.0 * np.abs(moment_Nm) / np.asarray(radius_m)


@dataclass(frozen=True)
class Indicator:
    value: np.ndarray  # [..., S]; NaN where no allowable applies
    kind: np.ndarray  # index into KINDS, -1 where none


def indicator(allow: dict[str, np.ndarray], compression_N, shear_N, moment_Nm) -> Indicator:
    """Largest load/allowable ratio per station (compression only for the axial kinds)."""
    comp = np.maximum(np.asarray(compression_N), 0.0)
    ratios = []
    for key in KINDS:
        if key not in allow:
            ratios.append(np.full(np.shape(moment_Nm), np.nan))
            continue
        if key == "axial":
            load = comp
        elif key == "bending":
            load = np.abs(moment_Nm)
        elif key == "shear":
            load = np.abs(shear_N)
        else:
            load = np.maximum(equivalent_axial(compression_N, moment_Nm, allow["radius"]), 0.0)
        ratios.append(load / allow[key])
    stack = np.stack(ratios)
    none = np.all(np.isnan(stack), axis=0)
    kind = np.where(none, -1, np.argmax(np.where(np.isnan(stack), -np.inf, stack), axis=0))
    value = np.where(none, np.nan, np.nanmax(np.where(np.isnan(stack), -np.inf, stack), axis=0))
    return Indicator(value=value, kind=kind)


def margin_of_safety(ind) -> np.ndarray:
    """MS = 1/indicator - 1 (positive: within the limit load)."""
    ind = np.asarray(ind, dtype=float)
    return np.divide(1.0, ind, out=np.full(ind.shape, np.inf), where=ind > 0) - 1.0


def peaks(value: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per station: the largest indicator over the times (axis 0) and the time index."""
    filled = np.where(np.isnan(value), -np.inf, value)
    j = np.argmax(filled, axis=0)
    peak = filled[j, np.arange(value.shape[1])]
    return np.where(np.isfinite(peak), peak, np.nan), j
