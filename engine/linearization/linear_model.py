"""A labelled state-space model: A, B, C, D with named and grouped states, inputs and outputs.

Files (``save``) hold, per model, ``A``, ``B``, ``C``, ``D``, ``time_s`` and the names. In
MATLAB the saved ``.mat`` builds an ``ss`` object in one line::

    m = load('model.mat'); sys = ss(m.A, m.B, m.C, m.D, 'StateName', m.state_names, ...
        'InputName', m.input_names, 'OutputName', m.output_names);

(the names are cell arrays of char). ``save_grid`` writes a whole LTV grid in one file, each
point with its own names (``points{k}`` in MATLAB, ``A_000``... in the npz); see its docstring.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

_PER_POINT = re.compile(r"_\d{3,}$")  # npz keys of one point (A_000): the .mat has points{k}
GROUPS = ("actuator", "rigid", "bending", "slosh", "control", "twd", "wind", "aero", "sensor")


@dataclass(frozen=True)
class Signal:
    """A named state, input or output: its group (eq. 10 block), axis and unit."""

    name: str
    group: str
    axis: str
    unit: str


def _pick(signals: Sequence[Signal], groups, axes) -> list[int]:
    groups = (groups,) if isinstance(groups, str) else groups
    axes = (axes,) if isinstance(axes, str) else axes
    return [
        i
        for i, s in enumerate(signals)
        if (groups is None or s.group in groups) and (axes is None or s.axis in axes)
    ]


@dataclass(frozen=True, eq=False)
class LinearModel:
    """x' = A x + B u, y = C x + D u at one point of interest (continuous time, SI units)."""

    time_s: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[Signal, ...]
    inputs: tuple[Signal, ...]
    outputs: tuple[Signal, ...]
    effects: tuple[str, ...] = ()
    info: dict = field(default_factory=dict, compare=False)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.outputs)

    def index(self, kind: str, name: str) -> int:
        """Position of a state/input/output by name (kind in 'state', 'input', 'output')."""
        names = {"state": self.state_names, "input": self.input_names,
                 "output": self.output_names}[kind]
        if name not in names:
            raise KeyError(f"{kind} {name!r} not in model; have {names}")
        return names.index(name)

    def poles(self) -> np.ndarray:
        """Eigenvalues of A (rad/s), sorted by real part then imaginary part."""
        ev = np.linalg.eigvals(self.A) if self.A.size else np.zeros(0, complex)
        return ev[np.lexsort((ev.imag, ev.real))]

    def block(self, matrix: str, rows: str | Iterable[str] | None = None,
              cols: str | Iterable[str] | None = None, axes=None) -> np.ndarray:
        """A sub-matrix of eq. (10) by groups, e.g. ``block('A', 'rigid', 'bending')`` is
        A^{flex->rig} (rows: the derivatives of the rigid states; columns: bending states)."""
        row_sig = self.states if matrix in ("A", "B") else self.outputs
        col_sig = self.states if matrix in ("A", "C") else self.inputs
        r = _pick(row_sig, rows, axes)
        c = _pick(col_sig, cols, axes)
        return getattr(self, matrix)[np.ix_(r, c)]

    def select(self, states=None, inputs=None, outputs=None, axes=None) -> LinearModel:
        """The sub-model on the given groups (a truncation: other states are dropped)."""
        s = _pick(self.states, states, axes)
        u = _pick(self.inputs, inputs, axes)
        y = _pick(self.outputs, outputs, axes)
        return LinearModel(
            self.time_s, self.A[np.ix_(s, s)], self.B[np.ix_(s, u)], self.C[np.ix_(y, s)],
            self.D[np.ix_(y, u)], tuple(self.states[i] for i in s),
            tuple(self.inputs[i] for i in u), tuple(self.outputs[i] for i in y),
            self.effects, dict(self.info),
        )

    def to_pandas(self) -> dict:
        """{'A', 'B', 'C', 'D'} -> DataFrames labelled by the names, plus 'signals'."""
        import pandas as pd

        xs, us, ys = self.state_names, self.input_names, self.output_names
        out = {
            "A": pd.DataFrame(self.A, index=xs, columns=xs),
            "B": pd.DataFrame(self.B, index=xs, columns=us),
            "C": pd.DataFrame(self.C, index=ys, columns=xs),
            "D": pd.DataFrame(self.D, index=ys, columns=us),
        }
        rows = [(k, s.name, s.group, s.axis, s.unit)
                for k, sig in (("state", self.states), ("input", self.inputs),
                               ("output", self.outputs)) for s in sig]
        out["signals"] = pd.DataFrame(rows, columns=["kind", "name", "group", "axis", "unit"])
        return out

    def to_control(self):
        """A python-control ``StateSpace`` with the state, input and output names."""
        import control as ct

        return ct.ss(self.A, self.B, self.C, self.D, states=list(self.state_names),
                     inputs=list(self.input_names), outputs=list(self.output_names))

    def arrays(self) -> dict[str, np.ndarray]:
        """The file payload: matrices, time and names (with groups, axes and units)."""
        out = {"A": self.A, "B": self.B, "C": self.C, "D": self.D,
               "time_s": np.array(self.time_s)}
        for kind, sig in (("state", self.states), ("input", self.inputs),
                          ("output", self.outputs)):
            for attr in ("name", "group", "axis", "unit"):
                out[f"{kind}_{attr}s"] = np.array([getattr(s, attr) for s in sig], dtype=str)
        return out

    def save(self, directory: str | Path, stem: str = "linear_model") -> dict[str, Path]:
        """Write ``stem.npz`` and ``stem.mat`` (see the module docstring for MATLAB)."""
        return _write(Path(directory), stem, self.arrays())


def grid_json(models: Sequence[LinearModel]) -> list[dict]:
    """Per point: time, A, B, C, D as nested lists, and the named signals (with groups)."""
    out = []
    for m in models:
        signals = {kind: [{"name": s.name, "group": s.group, "axis": s.axis, "unit": s.unit}
                          for s in sig]
                   for kind, sig in (("states", m.states), ("inputs", m.inputs),
                                     ("outputs", m.outputs))}
        out.append({"time_s": float(m.time_s), **signals,
                    **{k: np.asarray(getattr(m, k), float).tolist() for k in "ABCD"}})
    return out


def save_grid(models: Sequence[LinearModel], directory: str | Path,
              stem: str = "linear_models") -> dict[str, Path]:
    """The whole LTV grid in one npz and one .mat, every point with its own signals.

    Points whose states differ (a tank emptied, a stage gone, an effect dropped) are saved
    as they are: per point k the npz holds ``A_k``, ``B_k``, ``C_k``, ``D_k`` and
    ``state_names_k`` (``_groups_k``, ``_axes_k``, ``_units_k``; the same for inputs and
    outputs), k written with 3 digits (``A_000``), and ``time_s`` (all points) and
    ``n_points``; the .mat holds the cell array ``points`` of structs with fields ``time_s``,
    ``A``, ``B``, ``C``, ``D`` and the names as char matrices, one row per name (MATLAB:
    ``cellstr(p.state_names)``; a cell per name would take seconds to write for a whole
    flight). When every point shares its signals the stacked ``A[k]`` (and ``B``, ``C``,
    ``D``) and one set of names (cells) are written as well.
    """
    if not models:
        raise ValueError("models: at least one model is needed")
    first = models[0]
    payload: dict[str, np.ndarray] = {"time_s": np.array([m.time_s for m in models]),
                                      "n_points": np.array(len(models))}
    if all((m.states, m.inputs, m.outputs) == (first.states, first.inputs, first.outputs)
           for m in models):
        payload |= first.arrays()
        for key in ("A", "B", "C", "D"):
            payload[key] = np.stack([getattr(m, key) for m in models])
        payload["time_s"] = np.array([m.time_s for m in models])
    for k, m in enumerate(models):
        payload |= {f"{name}_{k:03d}": v for name, v in m.arrays().items()}
    mat_points = np.empty(len(models), dtype=object)
    for k, m in enumerate(models):
        mat_points[k] = m.arrays()  # names as char matrices, one row per name: cellstr()
    return _write(Path(directory), stem, payload, {"points": mat_points})


def _mat(payload: dict[str, np.ndarray]) -> dict:
    """Strings as cell arrays of char (MATLAB), numbers as they are."""
    return {k: (np.array(list(v), dtype=object) if v.dtype.kind == "U" else v)
            for k, v in payload.items()}


def _write(directory: Path, stem: str, payload: dict[str, np.ndarray],
           mat_extra: dict | None = None) -> dict[str, Path]:
    from scipy.io import savemat

    directory.mkdir(parents=True, exist_ok=True)
    paths = {"npz": directory / f"{stem}.npz", "mat": directory / f"{stem}.mat"}
    np.savez(paths["npz"], **payload)
    mat = {k: v for k, v in _mat(payload).items() if not _PER_POINT.search(k)}
    savemat(paths["mat"], mat | (mat_extra or {}), oned_as="column")
    return paths
