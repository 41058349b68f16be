"""What the loads need from a 3-DoF trajectory, per analysis time, derived from its channels.

Nothing of the dynamics is re-evaluated: the aerodynamic axial and normal forces come from the
sensed accelerations (in 3-DoF the thrust is along the vehicle axis, so the sensed normal
acceleration is aerodynamic: F_N = m n_normal g0, and F_A = T - m n_axial g0), and the thrust of
each element is the total thrust split in proportion to its vacuum thrust (propellant flow times
vacuum Isp, from the propellant states) less its back-pressure loss. While the vehicle is
held or on its rail the sensed accelerations also count the pad's or the rail's reaction
(``engine.dynamics.pad``), which these two forces then include: a loads time before the rail
exit reads the reaction as an external force where the aerodynamic one acts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from engine.vehicle.model import N_KINEMATIC
from engine.vehicle.propulsion import G0, nominal_element_params


@dataclass(frozen=True)
class Flight:
    """Per analysis time (index j): the trajectory quantities the loads use, SI."""

    index: np.ndarray  # sample index in the trajectory
    time_s: np.ndarray
    phase_index: np.ndarray
    labels: tuple[str, ...]
    q_Pa: np.ndarray
    mach: np.ndarray
    alpha_rad: np.ndarray
    qalpha_Pa_deg: np.ndarray
    airspeed_m_s: np.ndarray
    climb_rate_m_s: np.ndarray
    height_m: np.ndarray  # above the launch site (natural grade)
    mass_kg: np.ndarray
    thrust_N: np.ndarray
    axial_aero_N: np.ndarray
    normal_aero_N: np.ndarray
    propellant_kg: np.ndarray  # [T, E]
    element_thrust_N: np.ndarray  # [T, E]

    @property
    def n(self) -> int:
        return int(self.time_s.size)


def choose_times(traj, times) -> tuple[np.ndarray, tuple[str, ...]]:
    """Sample indices and labels: the chosen times first (max q, max Q-alpha, max axial g, each
    staging, extra times), then evenly spread samples of the powered or atmospheric flight."""
    chosen: dict[int, list[str]] = {}
    for flag, name, label in ((times.max_q, "q_Pa", "max q"),
                              (times.max_qalpha, "qalpha_Pa_deg", "max Q-alpha"),
                              (times.max_axial_g, "n_axial_g", "max axial g")):
        if flag:
            chosen.setdefault(int(np.argmax(traj.channel(name))), []).append(label)
    if times.staging:
        for j, label in _staging(traj):
            chosen.setdefault(j, []).append(label)
    for t in times.extra_s:
        chosen.setdefault(int(np.argmin(np.abs(traj.time_s - t))), []).append(f"t = {t:g} s")
    idx = list(chosen)
    if times.trajectory_samples:
        active = np.nonzero((traj.channel("thrust_N") > 0)
                            | (traj.channel("q_Pa") >= times.min_q_Pa))[0]
        if active.size:
            pick = np.unique(np.round(np.linspace(0, active.size - 1, min(
                times.trajectory_samples, active.size))).astype(int))
            idx += [int(j) for j in active[pick] if int(j) not in chosen]
    order = sorted(range(len(idx)), key=lambda k: (traj.time_s[idx[k]], idx[k]))
    idx = [idx[k] for k in order]
    return np.array(idx, dtype=int), tuple(" + ".join(chosen.get(j, [])) for j in idx)


def _staging(traj):
    phases = traj.scenario.mission.phases
    for i, ph in enumerate(phases):
        if ph.event is None or not ph.event.drop:
            continue
        js = np.nonzero(traj.phase_index == i)[0]
        if js.size:
            yield int(js[-1]), f"before {ph.event.name}"


def flight_at(traj, idx: np.ndarray, labels: tuple[str, ...]) -> Flight:
    """The loads inputs at trajectory samples ``idx``."""
    ch = traj.channel
    q, rho = ch("q_Pa")[idx], ch("density_kg_m3")[idx]
    speed = np.where(rho > 1e-12, np.sqrt(2 * q / np.maximum(rho, 1e-12)), ch("speed_E_m_s")[idx])
    mass, thrust = ch("mass_kg")[idx], ch("thrust_N")[idx]
    site = traj.scenario.mission.launch_site.altitude_m
    n_el = len(traj.scenario.vehicle.elements)
    prop = traj.states[:, N_KINEMATIC:N_KINEMATIC + n_el]
    return Flight(
        index=idx, time_s=traj.time_s[idx], phase_index=traj.phase_index[idx], labels=labels,
        q_Pa=q, mach=ch("mach")[idx], alpha_rad=np.radians(ch("alpha_deg")[idx]),
        qalpha_Pa_deg=ch("qalpha_Pa_deg")[idx], airspeed_m_s=speed,
        climb_rate_m_s=ch("radial_velocity_m_s")[idx], height_m=ch("alt_m")[idx] - site,
        mass_kg=mass, thrust_N=thrust,
        axial_aero_N=thrust - mass * ch("n_axial_g")[idx] * G0,
        normal_aero_N=mass * ch("n_normal_g")[idx] * G0,
        propellant_kg=np.maximum(prop[idx], 0.0),
        element_thrust_N=_element_thrust(traj, prop)[idx],
    )


def _flow(traj, prop: np.ndarray) -> np.ndarray:
    """Propellant flow (kg/s, >= 0) per sample and element, differenced within each phase."""
    t = traj.time_s
    mdot = np.zeros_like(prop)
    for ph in np.unique(traj.phase_index):
        js = np.nonzero(traj.phase_index == ph)[0]
        keep = js[np.concatenate([[True], np.diff(t[js]) > 1e-9])]
        if keep.size < 2:
            continue
        rate = -np.gradient(prop[keep], t[keep], axis=0)
        mdot[js] = np.array([np.interp(t[js], t[keep], rate[:, k])
                             for k in range(prop.shape[1])]).T
    return np.maximum(mdot, 0.0)


def _element_thrust(traj, prop: np.ndarray) -> np.ndarray:
    """Delivered thrust per element: vacuum thrust from the flow, minus back-pressure, scaled so
    that the elements sum to the trajectory's thrust."""
    scn = traj.scenario
    params = [nominal_element_params(el) for el in scn.vehicle.elements]
    isp = np.array([p[1] for p in params])
    area = np.array([p[2] for p in params])
    burning = np.zeros_like(prop, dtype=bool)
    for i, ph in enumerate(scn.mission.phases):
        cols = [k for k, el in enumerate(scn.vehicle.elements) if el.name in ph.burning]
        burning[np.ix_(traj.phase_index == i, cols)] = True
    vac = _flow(traj, prop) * isp * G0
    rated = np.array([p[0] if el.solid_motor is None else p[0] * max(el.solid_motor.thrust_vac_N)
                      for p, el in zip(params, scn.vehicle.elements, strict=True)])
    vac = np.where(vac.sum(axis=1, keepdims=True) > 0, vac, rated)  # no flow: rated split
    delivered = np.where(burning, np.maximum(vac - traj.channel("pressure_Pa")[:, None] * area, 0),
                         0.0)
    total = delivered.sum(axis=1, keepdims=True)
    share = np.divide(delivered, total, out=np.zeros_like(delivered), where=total > 0)
    return share * traj.channel("thrust_N")[:, None]
