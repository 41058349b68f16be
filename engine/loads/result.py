"""The loads result: loads per time, case and station; envelopes; indicators; its files.

Arrays are [T, S] (analysis time x station) unless stated; gust arrays are [G, T, S]. Axial
force is compression positive; shear and moment are in the plane of the angle of attack (the
STEL values signed, the case values magnitudes). STEL, gust, buffet and thrust-oscillation
arrays are unfactored; ``combined_*`` carry the uncertainty factors and the combination rule.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .indicators import KINDS

QUANTITY_UNITS = {"time_s": "s", "station_m": "m", "axial_N": "N", "shear_N": "N",
                  "bending_Nm": "N*m", "indicator": "1"}
QUANTITY_DESCRIPTIONS = {
    "time_s": "Mission time of the analysis", "station_m": "Station from the nose, aft positive",
    "axial_N": "Axial force, compression positive (combined: the largest)",
    "shear_N": "Shear force (STEL signed, other cases peak magnitude)",
    "bending_Nm": "Bending moment (STEL signed, other cases peak magnitude)",
    "indicator": "Load indicator, combined load / allowable (combined case only)",
}


@dataclass(frozen=True)
class LoadsResult:
    station_m: np.ndarray  # [S]
    time_s: np.ndarray  # [T]
    phase_index: np.ndarray
    labels: tuple[str, ...]
    gust_names: tuple[str, ...]
    axial_N: np.ndarray
    shear_N: np.ndarray
    bending_Nm: np.ndarray
    gust_shear_N: np.ndarray  # [G, T, S]
    gust_bending_Nm: np.ndarray  # [G, T, S]
    gust_length_m: np.ndarray  # [G, T]: tuned length or worst thickness
    gust_dlf: np.ndarray  # [G, T]
    buffet_shear_N: np.ndarray
    buffet_bending_Nm: np.ndarray
    to_mean_axial_N: np.ndarray
    to_amplitude_axial_N: np.ndarray
    combined_axial_max_N: np.ndarray
    combined_axial_min_N: np.ndarray
    combined_shear_N: np.ndarray
    combined_bending_Nm: np.ndarray
    critical_gust: np.ndarray  # [T, S] index into gust_names of the governing gust
    indicator: np.ndarray  # [T, S], NaN without allowables
    indicator_kind: np.ndarray  # [T, S] index into indicators.KINDS, -1 where none
    allowables: dict[str, np.ndarray]  # on station_m
    tvc_force_N: np.ndarray  # [T]
    tvc_deflection_deg: np.ndarray
    x_cg_m: np.ndarray
    qalpha_Pa_deg: np.ndarray
    residual_shear: np.ndarray  # [T]: |V| at the free ends / peak |V|
    residual_moment: np.ndarray
    summary: dict[str, Any] = field(default_factory=dict)
    # static aeroelastic correction (loads.stel_aeroelastic), [T]; NaN when it is off
    stel_eta_m: np.ndarray | None = None  # modal displacement of the first bending mode
    stel_amplification: np.ndarray | None = None  # eta / eta_rigid = 1 / (1 - q / q_div)
    stel_divergence_margin: np.ndarray | None = None  # 1 - q / q_div

    def cases(self) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
        """(case name, axial, shear, moment) of every case, [T, S] each."""
        zero = np.zeros_like(self.axial_N)
        out = [("stel", self.axial_N, self.shear_N, self.bending_Nm)]
        out += [(f"gust: {n}", zero, self.gust_shear_N[k], self.gust_bending_Nm[k])
                for k, n in enumerate(self.gust_names)]
        out.append(("buffet", zero, self.buffet_shear_N, self.buffet_bending_Nm))
        out.append(("thrust oscillation", self.to_amplitude_axial_N, zero, zero))
        out.append(("combined", self.combined_axial_max_N, self.combined_shear_N,
                    self.combined_bending_Nm))
        return out

    def table(self) -> dict[str, np.ndarray]:
        """Long table, one row per time x case x station: columns of QUANTITY_UNITS plus
        label and case."""
        T, S = self.axial_N.shape
        cols: dict[str, list] = {k: [] for k in ("time_s", "label", "case", "station_m",
                                                 "axial_N", "shear_N", "bending_Nm",
                                                 "indicator")}
        nan = np.full((T, S), np.nan)
        for name, ax, sh, mo in self.cases():
            cols["time_s"].append(np.repeat(self.time_s, S))
            cols["label"].append(np.repeat(np.array(self.labels, dtype=object), S))
            cols["case"].append(np.full(T * S, name, dtype=object))
            cols["station_m"].append(np.tile(self.station_m, T))
            cols["axial_N"].append(ax.ravel())
            cols["shear_N"].append(sh.ravel())
            cols["bending_Nm"].append(mo.ravel())
            cols["indicator"].append((self.indicator if name == "combined" else nan).ravel())
        return {k: np.concatenate(v) for k, v in cols.items()}

    def to_pandas(self):
        """The long table as a DataFrame, units in ``df.attrs['units']``."""
        import pandas as pd

        df = pd.DataFrame(self.table())
        df.attrs["units"] = dict(QUANTITY_UNITS)
        return df

    def envelopes(self) -> dict[str, np.ndarray]:
        """Per station: min and max over the times of the STEL and combined loads."""
        out = {"station_m": self.station_m}
        for name, arr in (("stel_axial_N", self.axial_N), ("stel_shear_N", self.shear_N),
                          ("stel_bending_Nm", self.bending_Nm),
                          ("combined_axial_N", self.combined_axial_max_N),
                          ("combined_shear_N", self.combined_shear_N),
                          ("combined_bending_Nm", self.combined_bending_Nm)):
            low = self.combined_axial_min_N if name == "combined_axial_N" else arr
            out[f"{name}.max"] = arr.max(axis=0)
            out[f"{name}.min"] = low.min(axis=0)
        for k, n in enumerate(self.gust_names):
            out[f"gust: {n}.bending_Nm.max"] = self.gust_bending_Nm[k].max(axis=0)
        for key, values in self.allowables.items():
            out[f"allowable.{key}"] = values
        return out

    def stations_table(self) -> list[dict[str, Any]]:
        """The indicator table: per station its peak indicator, margin, time, case and kind."""
        return list(self.summary.get("stations", []))

    def save(self, directory: str | Path) -> dict[str, Path]:
        """loads.parquet (time x case x station), envelopes.parquet, stations.csv and
        summary.json, with units in the Parquet column metadata."""
        from engine.results import json_default, write_parquet

        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = {"parquet": d / "loads.parquet", "envelopes": d / "envelopes.parquet",
                 "stations": d / "stations.csv", "summary": d / "summary.json"}
        _write_table(self.table(), paths["parquet"])
        env = self.envelopes()
        units = {k: _unit_of(k) for k in env}
        write_parquet(env, units, paths["envelopes"])
        _write_csv(self.stations_table(), paths["stations"])
        paths["summary"].write_text(json.dumps(self.summary, indent=2, default=json_default))
        return paths


def _unit_of(name: str) -> str:
    if name.startswith("allowable."):
        return {"bending": "N*m", "radius": "m"}.get(name.split(".")[1], "N")
    base = name.split(".")[0] if "gust" not in name else name.split(".")[1]
    for suffix, unit in (("_Nm", "N*m"), ("_N", "N"), ("_m", "m")):
        if base.endswith(suffix):
            return unit
    return ""


def _write_table(cols: dict[str, np.ndarray], path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    fields, arrays = [], []
    for name, values in cols.items():
        arr = pa.array(values.tolist() if values.dtype == object else values)
        meta = {"unit": QUANTITY_UNITS.get(name, ""),
                "description": QUANTITY_DESCRIPTIONS.get(name, name)}
        fields.append(pa.field(name, arr.type, metadata=meta))
        arrays.append(arr)
    pq.write_table(pa.Table.from_arrays(arrays, schema=pa.schema(fields)), path)


def _write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    import csv

    with path.open("w", newline="") as fh:
        if not rows:
            return
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def kind_name(k: int) -> str:
    return KINDS[k] if k >= 0 else ""
