"""Where a flight starts (``mission.start``): the launch site, a given state, or a recorded
trajectory's sample.

Rules (the scenario reference states them too):

- **state**: the flight starts with the first phase whose configuration's propulsive
  elements are exactly those named in ``propellant_kg`` (every other propulsive element is
  gone: jettisoned, its propellant 0), at ``time_s``, which is that phase's start: its
  burning elements ignite then (a solid motor's thrust table starts there), its held axis
  (law "hold") is the start's attitude. ``v_ng`` starts at 0.
- **result**: the flight goes on in the phase recorded at ``time_s`` (the later one at a
  phase boundary, whose row the event has already changed), from the recorded state (r_I,
  v_I, v_ng and each element's propellant, columns of ``trajectory.parquet``), with the
  phase's recorded start time, its held axis (the axis recorded at its start) and the
  ignition times of the record (the start of the first recorded phase that burns each
  element). ``time_s`` must be a recorded sample's (within 1e-9 s): no interpolation, so
  that a run continued at a phase boundary is the full run. A 6-DoF flight started from a
  6-DoF record also carries its attitude, roll included, its body rates and its actuator
  state, and, from the ``states6.npz`` saved beside the record, its whole state (slosh and
  bending), its autopilot's and its guidance's (``engine.simulation.sixdof.start``).

The engine reads a file only; a ``job`` is resolved by the service into its file first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from engine.spec import Scenario
from engine.vehicle.model import VehicleModel

TIME_MATCH_S = 1e-9


@dataclass
class StartPoint:
    """The state and phase a flight starts from, with the phase entries it needs."""

    phase: int
    t: float
    x: np.ndarray  # the 3-DoF state (``engine.vehicle.model``)
    t_phase_start: float
    ignition: dict[int, float] = field(default_factory=dict)  # element index -> mission time
    hold_axis_I: np.ndarray | None = None  # the vehicle axis at the phase's start, in I
    axis_I: np.ndarray | None = None  # the axis at t, in I
    roll_rad: float = 0.0
    record: tuple[str, int] | None = None  # (trajectory.parquet, row) of a "result" start
    guidance_g: np.ndarray | None = None  # 6-DoF: the record's guidance vector at the start


def propellant_column(k: int) -> str:
    """The trajectory column of element k's propellant."""
    return f"m_prop_{k}_kg"


def start_point(scn: Scenario, p: np.ndarray) -> StartPoint | None:
    """The flight's start from ``mission.start`` (None: the launch site, the default)."""
    st = scn.mission.start
    if st.kind == "launch_site":
        return None
    if st.kind == "state":
        return _from_state(scn, p)
    if st.file is None:
        raise ValueError("mission.start.job: a job's trajectory is resolved into "
                         "mission.start.file by the service before the engine runs")
    return _from_file(scn, st.file, st.time_s)


def launch_axes(scn: Scenario, p: np.ndarray) -> np.ndarray:
    """C_IL (columns north, east, down of the launch site at mission time 0, in I)."""
    from engine.dynamics.translation import launch_frame

    return np.array(launch_frame(scn, p, VehicleModel(scn)), dtype=float)


def axis_from_angles_np(c_il: np.ndarray, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """The axis of (pitch, yaw) in L, in I (``engine.gnc.attitude_laws.axis_from_angles``)."""
    return c_il @ np.array([math.cos(pitch_rad) * math.cos(yaw_rad),
                            math.cos(pitch_rad) * math.sin(yaw_rad), -math.sin(pitch_rad)])


def _from_state(scn: Scenario, p: np.ndarray) -> StartPoint:
    st = scn.mission.start
    model = VehicleModel(scn)
    at = "mission.start.propellant_kg"
    props = np.zeros(model.n_elements)
    for name, kg in st.propellant_kg.items():
        if name not in {e.name for e in model.elements}:
            raise ValueError(f"{at}.{name}: no element named {name!r}")
        k = model.index(name)
        el = model.elements[k]
        if not el.has_propulsion:
            raise ValueError(f"{at}.{name}: element {name!r} has no engines or motor")
        if kg > el.propellant_mass_kg * el.count * (1 + 1e-9):
            raise ValueError(f"{at}.{name}: {kg:g} kg is more than its load "
                             f"({el.propellant_mass_kg * el.count:g} kg)")
        props[k] = kg
    wanted = set(st.propellant_kg)
    i = _phase_with(scn, wanted)
    if i is None:
        raise ValueError(f"{at}: no phase's configuration has exactly the propulsive elements "
                         f"{sorted(wanted)}")
    r, v = np.array(st.position_I_m, dtype=float), np.array(st.velocity_I_m_s, dtype=float)
    if st.attitude_deg is None:
        axis, roll = v / max(np.linalg.norm(v), 1e-12), 0.0
    else:
        a = st.attitude_deg
        axis = axis_from_angles_np(launch_axes(scn, p), math.radians(a.pitch),
                                   math.radians(a.yaw))
        roll = math.radians(a.roll)
    x = np.concatenate([r, v, [0.0], props])
    ign = {k: st.time_s for k in model.phase(i).burning}
    return StartPoint(i, st.time_s, x, st.time_s, ign, axis, axis, roll)


def _phase_with(scn: Scenario, propulsive: set[str]) -> int | None:
    configs = {c.name: c for c in scn.vehicle.configurations}
    elements = {e.name: e for e in scn.vehicle.elements}
    for i, ph in enumerate(scn.mission.phases):
        have = {e for e in configs[ph.configuration].elements if elements[e].has_propulsion}
        if have == propulsive:
            return i
    return None


def _from_file(scn: Scenario, path: str, t: float) -> StartPoint:
    import pyarrow.parquet as pq

    model = VehicleModel(scn)
    try:
        table = pq.read_table(path)
    except (OSError, ValueError) as err:
        raise ValueError(f"mission.start.file: cannot read {path!r} as Parquet: {err}") from err
    cols = set(table.column_names)
    need = (["time_s", "phase_index", "velocity_ng_m_s"]
            + [f"{q}_I_{c}_{u}" for q, u in (("r", "m"), ("v", "m_s")) for c in "xyz"]
            + [f"b_I_{c}" for c in "xyz"]
            + [propellant_column(k) for k in range(model.n_elements)])
    missing = [c for c in need if c not in cols]
    if missing:
        raise ValueError(f"mission.start.file: {path!r} lacks the columns {missing} of a "
                         "trajectory.parquet written by Ascent for this vehicle")
    col = {c: table.column(c).to_numpy() for c in need}
    times, phases = col["time_s"], col["phase_index"].astype(int)
    hits = np.nonzero(np.abs(times - t) <= TIME_MATCH_S * max(1.0, abs(t)))[0]
    if not hits.size:
        j = int(np.argmin(np.abs(times - t)))
        raise ValueError(f"mission.start.time_s: no recorded sample at {t:.9g} s (the nearest "
                         f"is at {times[j]:.9g} s)")
    j = int(hits[-1])
    i = int(phases[j])
    if j + 1 < phases.size and phases[j + 1] != i:  # a phase's last row: the next one's start
        i = int(phases[j + 1])
    if not 0 <= i < len(scn.mission.phases):
        raise ValueError(f"mission.start.file: phase {i} of the record is not in this mission")
    # each recorded phase's start: the row before its first (the previous phase's end row,
    # where its parameters were set), else its first
    first = {int(q): max(int(np.nonzero(phases == q)[0][0]) - 1, 0) for q in np.unique(phases)}
    x = np.concatenate([[col[f"r_I_{c}_m"][j] for c in "xyz"],
                        [col[f"v_I_{c}_m_s"][j] for c in "xyz"], [col["velocity_ng_m_s"][j]],
                        [col[propellant_column(k)][j] for k in range(model.n_elements)]])
    ign = {}
    for k in model.phase(i).burning:
        burnt = [q for q in first if q <= i and k in model.phase(q).burning]
        ign[k] = float(times[first[min(burnt)]])
    b = np.column_stack([col[f"b_I_{c}"] for c in "xyz"])
    return StartPoint(i, float(times[j]), x.astype(float), float(times[first[i]]), ign,
                      b[first[i]].copy(), b[j].copy(), record=(path, j))

