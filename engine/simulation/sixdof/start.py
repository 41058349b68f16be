"""Initial attitude and the phase entries of p at each phase start, per sample."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from engine.dynamics.pad import has_pad, rail_axis_E
from engine.environment.flat import C_IL_FLAT
from engine.environment.frames import ned_rotation
from engine.gnc.navigation.rotations import dcm_to_quat, quat_to_dcm
from engine.spec import Scenario
from engine.vehicle.failures import arm_event_failures
from engine.vehicle.model import VehicleModel

from .phase_loop import BatchState
from .prepare import Prepared6

ATTITUDE_COLUMNS = ("attitude_pitch_deg", "attitude_yaw_deg", "attitude_roll_deg")
RATE_COLUMNS = ("p_deg_s", "q_deg_s", "r_deg_s")
ACTUATOR_COLUMNS = ("tvc_pitch_deg", "tvc_yaw_deg", "tvc_roll_deg", "tvc_rate_pitch_deg_s",
                    "tvc_rate_yaw_deg_s", "tvc_rate_roll_deg_s")


@dataclass
class Recorded6:
    """What a 6-DoF record holds of its state at the start's row: C_BA (the attitude from
    the launch attitude frame A, ``channels6``), the body rates, the actuator's deflection
    and rate (trajectory.parquet); and with ``states6.npz`` beside it the whole state x, the
    autopilot's z and the guidance vector g of that row (``SimulationResult.save``)."""

    c_ba: np.ndarray
    omega_B: np.ndarray
    delta: np.ndarray
    delta_dot: np.ndarray
    x: np.ndarray | None = None
    z: np.ndarray | None = None
    g: np.ndarray | None = None


def attitude_from_angles(pitch: float, yaw: float, roll: float) -> np.ndarray:
    """C_BA of the 2-3-1 (pitch, yaw, roll) sequence, R1(roll) R3(yaw) R2(pitch): the inverse
    of ``channels6.attitude_angles``: its first row is the axis (cos y cos p, sin y,
    cos y sin p) in A, and roll = atan2(-C[2,1], C[1,1]) (the sequence of elementary
    rotations as in Diebel, Representing Attitude: Euler Angles, Unit Quaternions, and
    Rotation Vectors, Stanford, 2006)."""
    cp, sp_, cy, sy, cr, sr = (math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw),
                               math.cos(roll), math.sin(roll))
    r2 = np.array([[cp, 0.0, sp_], [0.0, 1.0, 0.0], [-sp_, 0.0, cp]])
    r3 = np.array([[cy, sy, 0.0], [-sy, cy, 0.0], [0.0, 0.0, 1.0]])
    r1 = np.array([[1.0, 0.0, 0.0], [0.0, cr, sr], [0.0, -sr, cr]])
    return r1 @ r3 @ r2


def recorded6(path: str, row: int, t: float) -> Recorded6 | None:
    """The 6-DoF state of row ``row`` of a record, None for a 3-DoF record (no attitude
    columns). The full state comes from ``states6.npz`` beside it when that file's row is at
    the same time (a record written by ``SimulationResult.save``)."""
    import pyarrow.parquet as pq

    names = ATTITUDE_COLUMNS + RATE_COLUMNS + ACTUATOR_COLUMNS
    have = set(pq.read_schema(path).names)
    if not set(ATTITUDE_COLUMNS + RATE_COLUMNS) <= have:
        return None
    cols = [c for c in names if c in have]
    table = pq.read_table(path, columns=cols)
    v = {c: float(table.column(c)[row].as_py()) for c in cols}
    rad = [math.radians(v.get(c, 0.0)) for c in names]
    rec = Recorded6(attitude_from_angles(*rad[0:3]), np.array(rad[3:6]), np.array(rad[6:9]),
                    np.array(rad[9:12]))
    full = Path(path).with_name("states6.npz")
    if full.exists():
        with np.load(full) as d:
            times = d["time_s"]
            if row < times.size and abs(times[row] - t) <= 1e-9 * max(1.0, abs(t)):
                rec.x, rec.z, rec.g = (d["x"][row].copy(), d["z"][row].copy(),
                                       d["g"][row].copy())
    return rec


def _c_il(lat: float, lon: float) -> np.ndarray:
    return np.array(ned_rotation(lat, lon), dtype=float).T


def initial_frames(scn: Scenario, p: np.ndarray) -> np.ndarray:
    """C_BI at lift-off: x up, y horizontal to the right of the azimuth (``reference_frame``)."""
    L = VehicleModel(scn).layout
    if scn.environment.planet.flat:
        c_il = np.array(C_IL_FLAT, dtype=float)
    else:
        c_il = _c_il(p[L.g("launch_lat_rad")], p[L.g("launch_lon_rad")])
    az = p[L.g("launch_azimuth_rad")]
    up = -c_il[:, 2]
    if has_pad(scn):  # x along the rail (I = E at t = 0)
        up = np.array(rail_axis_E(scn, p, L), dtype=float).ravel()
    right = c_il @ np.array([-np.sin(az), np.cos(az), 0.0])
    z = np.cross(up, right)
    z /= np.linalg.norm(z)
    y = np.cross(z, up)
    return np.vstack([up, y, z])


def start_frames(scn: Scenario, p: np.ndarray, axis_I: np.ndarray, roll: float) -> np.ndarray:
    """C_BI of a flight started from a state (``engine.simulation.start_point``): x along
    ``axis_I``, y horizontal to the right of the launch azimuth as at lift-off
    (``initial_frames``), then turned by ``roll`` about x."""
    L = VehicleModel(scn).layout
    c_il = _c_il(p[L.g("launch_lat_rad")], p[L.g("launch_lon_rad")])
    az = p[L.g("launch_azimuth_rad")]
    x = np.asarray(axis_I, dtype=float) / np.linalg.norm(axis_I)
    right = c_il @ np.array([-np.sin(az), np.cos(az), 0.0])
    z = np.cross(x, right)
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    c, s = np.cos(roll), np.sin(roll)
    return np.vstack([x, c * y + s * z, -s * y + c * z])


def start_state6(scn: Scenario, prep: Prepared6, p: np.ndarray, sp, a: np.ndarray,
                 g: np.ndarray) -> Recorded6 | None:
    """Put a "result" start's recorded 6-DoF state into the accumulated state ``a`` ([t; x;
    z], its 3-DoF part and t already set) and the guidance vector ``g``: the whole recorded
    x, z and g when ``states6.npz`` gives them for this vehicle's layout, else the attitude
    (C_BI = C_BA C_AI), the body rates and the actuator state of trajectory.parquet (the
    slosh, bending, autopilot and guidance states then start at 0). None when the record is
    not a 6-DoF one (the start's axis and roll then set the attitude, ``start_frames``)."""
    from engine.dynamics.translation import launch_frame

    from .functions import launch_attitude_frame

    if sp.record is None:
        return None
    rec = recorded6(sp.record[0], sp.record[1], sp.t)
    if rec is None:
        return None
    lay, n_z = prep.sizes.lay, prep.sizes.ctl.size
    if rec.x is not None and rec.x.size == lay.size and rec.z.size == n_z:
        a[1:1 + lay.size], a[1 + lay.size:] = rec.x, rec.z
        g[:] = rec.g
        return rec
    L = VehicleModel(scn).layout
    c_ai = np.array(launch_attitude_frame(launch_frame(scn, p, VehicleModel(scn)),
                                          p[L.g("launch_azimuth_rad")]), dtype=float)
    a[1 + lay.q.start:1 + lay.q.stop] = dcm_to_quat(rec.c_ba @ c_ai)
    for sl, v in ((lay.omega, rec.omega_B), (lay.delta, rec.delta),
                  (lay.delta_dot, rec.delta_dot)):
        a[1 + sl.start:1 + sl.stop] = v
    rec.g = None
    return rec


def body_axis(prep: Prepared6, a: np.ndarray) -> np.ndarray:
    lay = prep.sizes.lay
    q = a[1 + lay.q.start:1 + lay.q.stop]
    return quat_to_dcm(q / np.linalg.norm(q))[0]


def set_phase_params(scn: Scenario, model: VehicleModel, prep: Prepared6, st: BatchState,
                     s: int, i: int) -> None:
    """Throttle, start time, held axis (the body axis now), kick; ignition of new burners;
    the failures at the event that ended the phase before."""
    L = model.layout
    ph = scn.mission.phases[i]
    p, a = st.p[:, s], st.a[:, s]
    t = a[0]
    for k in model.phase(i).burning:
        if not any(k in model.phase(j).burning for j in range(i)):
            p[L.e(k, "t_ignition_s")] = t
    p[L.ph("throttle")] = ph.throttle
    p[L.ph("t_start_s")] = t
    for name in ("pitch_bias_rad", "yaw_bias_rad", "time_shift_s"):
        p[L.ph(name)] = 0.0
    p[L.ph("hold_x"):L.ph("hold_z") + 1] = body_axis(prep, a)
    sp = st.starts[s] if st.starts else None
    if sp is not None and i == sp.phase:  # the phase in progress at the start
        p[L.ph("t_start_s")] = sp.t_phase_start
        p[L.ph("hold_x"):L.ph("hold_z") + 1] = sp.hold_axis_I
        for k, t_ign in sp.ignition.items():
            p[L.e(k, "t_ignition_s")] = t_ign
    if ph.attitude.law == "kick":
        p[L.ph("kick_rad")] = np.radians(ph.attitude.kick_deg)
        p[L.ph("kick_rate_rad_s")] = np.radians(ph.attitude.rate_deg_s)
    st.g[7, s] = 0.0
    if sp is not None and i == sp.phase and sp.guidance_g is not None:
        st.g[:, s] = sp.guidance_g  # the record's guidance, steering included
    arm_event_failures(scn, L, p, i, t)
