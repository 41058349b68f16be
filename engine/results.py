"""Result objects and their files: time series with units, events and summaries."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from engine.simulation.channels import DESCRIPTIONS, NAMES, UNITS
from engine.spec import Scenario


@dataclass
class SimulationResult:
    """A simulated trajectory: samples of the state and output channels, events, summary.

    ``outputs[:, j]`` is channel ``channels.NAMES[j]`` (units in ``units``). ``states`` are the
    raw state vectors (see ``engine.vehicle.model``).
    """

    time_s: np.ndarray
    phase_index: np.ndarray
    states: np.ndarray
    outputs: np.ndarray
    events: list[dict[str, Any]]
    params: np.ndarray
    scenario: Scenario
    status: str
    stats: dict[str, Any]
    summary: dict[str, Any] = field(default_factory=dict)
    dof: int = 3
    extra_channels: tuple[tuple[str, str, str], ...] = ()  # (name, unit, description) after NAMES
    full_states: dict[str, np.ndarray] | None = None  # 6-DoF: x, z, g per sample, p per phase
    guided_phases: tuple[int, ...] = ()  # the phases closed-loop guidance (PEG) flew

    def check_requirements(self) -> list[dict[str, Any]]:
        """Evaluate the scenario's ``requirements`` on this run (``engine.requirements``) into
        ``summary["requirements"]``: name, expression, value, limit, margin, verdict."""
        from engine.requirements.evaluate import check_all

        self.summary["requirements"] = check_all(self.scenario.requirements or [], self)
        return self.summary["requirements"]

    @property
    def channels(self) -> tuple[str, ...]:
        return NAMES + tuple(c[0] for c in self.extra_channels)

    @property
    def units(self) -> dict[str, str]:
        return dict(UNITS) | {c[0]: c[1] for c in self.extra_channels}

    @property
    def descriptions(self) -> dict[str, str]:
        return dict(DESCRIPTIONS) | {c[0]: c[2] for c in self.extra_channels}

    def channel(self, name: str) -> np.ndarray:
        if name == "time_s":
            return self.time_s
        if name == "phase_index":
            return self.phase_index
        return self.outputs[:, self.channels.index(name)]

    def series(self) -> dict[str, np.ndarray]:
        """Channel name -> samples, including time_s and phase_index."""
        out = {"time_s": self.time_s, "phase_index": self.phase_index}
        out.update({n: self.outputs[:, j] for j, n in enumerate(self.channels)})
        return out

    def to_pandas(self):
        """A DataFrame of all channels, with units in ``df.attrs['units']``."""
        import pandas as pd

        df = pd.DataFrame(self.series())
        phases = [ph.name for ph in self.scenario.mission.phases]
        df.insert(2, "phase", [phases[i] for i in self.phase_index])
        df.attrs["units"] = self.units
        return df

    def save(self, directory: str | Path) -> dict[str, Path]:
        """Write trajectory.parquet (units in the column metadata), trajectory.csv,
        trajectory.mat (MATLAB: one variable per channel and a ``units`` struct) and
        summary.json."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = {
            "parquet": write_parquet(self.series(), self.units, d / "trajectory.parquet",
                                     self.descriptions),
            "csv": d / "trajectory.csv",
            "mat": write_mat(self.series(), self.units, d / "trajectory.mat"),
            "summary": d / "summary.json",
        }
        self.to_pandas().to_csv(paths["csv"], index=False)
        if self.full_states is not None:  # what a linearization of this run needs
            paths["states6"] = d / "states6.npz"
            np.savez(paths["states6"], **self.full_states)
        paths["summary"].write_text(json.dumps(self.summary, indent=2, default=_json_default))
        return paths


def _mat_name(name: str) -> str:
    out = "".join(c if c.isalnum() or c == "_" else "_" for c in name)
    return out if out[:1].isalpha() else f"x_{out}"


def write_mat(series: dict[str, np.ndarray], units: dict[str, str], path: Path) -> Path:
    """A MATLAB .mat file with one variable per channel (names made valid MATLAB identifiers)
    and a ``units`` struct of the same names."""
    import scipy.io

    data: dict[str, Any] = {_mat_name(k): np.asarray(v, dtype=float) for k, v in series.items()}
    data["units"] = {_mat_name(k): units.get(k, "") for k in series}
    scipy.io.savemat(path, data, do_compression=True)
    return path


def write_parquet(series: dict[str, np.ndarray], units: dict[str, str], path: Path,
                  descriptions: dict[str, str] | None = None) -> Path:
    """Parquet with each column's unit and description in its field metadata."""
    descriptions = DESCRIPTIONS if descriptions is None else descriptions
    import pyarrow as pa
    import pyarrow.parquet as pq

    fields, arrays = [], []
    for name, values in series.items():
        arr = pa.array(np.asarray(values))
        meta = {"unit": units.get(name, ""), "description": descriptions.get(name, "")}
        fields.append(pa.field(name, arr.type, metadata=meta))
        arrays.append(arr)
    pq.write_table(pa.Table.from_arrays(arrays, schema=pa.schema(fields)), path)
    return path


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serializable: {type(o).__name__}")


def _at(res: SimulationResult, j: int) -> dict[str, float]:
    keys = ("perigee_alt_m", "apogee_alt_m", "inc_deg", "sma_m", "ecc", "raan_deg", "argp_deg",
            "alt_m", "speed_I_m_s", "flight_path_angle_I_deg", "mass_kg")
    row = {k: float(res.outputs[j, NAMES.index(k)]) for k in keys}
    row["inclination_deg"] = row.pop("inc_deg")
    row["time_s"] = float(res.time_s[j])
    return row


def injection_index(res: SimulationResult) -> int:
    """Last sample of the last phase with burning propulsion (or the last sample)."""
    phases = res.scenario.mission.phases
    powered = [i for i, ph in enumerate(phases) if ph.burning]
    if not powered:
        return len(res.time_s) - 1
    idx = np.nonzero(res.phase_index == powered[-1])[0]
    return int(idx[-1]) if len(idx) else len(res.time_s) - 1


def _peak(res: SimulationResult, name: str, key: str) -> dict[str, float]:
    v = res.channel(name)
    j = int(np.argmax(v))
    return {key: float(v[j]), "time_s": float(res.time_s[j])}


def summarize(res: SimulationResult) -> dict[str, Any]:
    """The summary a GNC engineer reads first (keys documented in the README).

    Orbital elements that do not exist (apogee of an unbound orbit, the plane of a vertical
    flight) are null, never a sentinel; ``audit`` holds the flight audit's findings
    (``engine.audit``), errors first."""
    from engine import __version__
    from engine.audit import audit_dicts, with_defined_elements
    from engine.simulation.margin import guidance_margin_s

    s = res.scenario
    radius = s.environment.planet.equatorial_radius_m
    inj = injection_index(res)
    injection = _at(res, inj)
    injection["orbit_closed"] = bool(injection["perigee_alt_m"] > 0 and injection["ecc"] < 1)
    injection = with_defined_elements(injection, radius)
    summary: dict[str, Any] = {
        "scenario": s.name,
        "scenario_hash": s.content_hash(),
        "engine_version": __version__,
        "status": res.status,
        "dof": res.dof,
        "injection": injection,
        "final": with_defined_elements(_at(res, len(res.time_s) - 1), radius),
        "max_q": _peak(res, "q_Pa", "value_Pa"),
        "max_qalpha": _peak(res, "qalpha_Pa_deg", "value_Pa_deg"),
        "max_axial_load_g": float(np.max(res.channel("n_axial_g"))),
        "events": [{"name": e["name"], "time_s": e["time_s"], "reason": e.get("reason", "")}
                   for e in res.events],
        "propellant_remaining_kg": {
            el.name: float(max(res.states[inj, 7 + k], 0.0))
            for k, el in enumerate(s.vehicle.elements) if el.has_propulsion
        },
        "stats": {k: v for k, v in res.stats.items()},
        "guidance_margin_s": guidance_margin_s(res),
    }
    tgt = s.mission.target_orbit
    if tgt is not None:
        summary["target_errors"] = {
            k: None if injection[k] is None else injection[k] - getattr(tgt, k)
            for k in ("perigee_alt_m", "apogee_alt_m", "inclination_deg")}
    summary["audit"] = audit_dicts(res)
    return _finite(summary)


def _finite(o: Any) -> Any:
    """Replace non-finite floats by None so summary.json stays valid JSON."""
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, list):
        return [_finite(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o
