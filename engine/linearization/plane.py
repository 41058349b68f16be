"""Second-order equations of one plane: M q'' + C q' + K q = F0 delta + F2 delta'' + Fw v_w.

Generalized coordinates of the pitch plane, in this order: ``z`` (m), ``theta`` (rad), the
bending coordinates ``eta_i`` (m) and the slosh displacements ``s_j`` (m, relative to the
tank, along Z_D). The equations follow from Lagrange's equations in the frame that moves with
the reference vehicle's axial acceleration a (every mass feels the pseudo-gravity a aft):

- kinetic energy of the vehicle with frozen slosh masses and locked engines (M, I_yy, the modal
  masses mu_i), plus the relative motion of the slosh masses (m_j s_j') and of the engines
  (S_e delta', I_e delta'); this gives the mass-matrix couplings
  ``M[z, s_j] = m_j``, ``M[theta, s_j] = m_j (x_j - x_cg)``, ``M[eta_i, s_j] = m_j phi_i(x_j)``
  and the tail-wags-dog terms ``S_e``, ``S_e l_PVP + I_e``, ``S_e phi_i + I_e sigma_i`` on
  delta'';
- potential of the pseudo-gravity: ``a m_j s_j theta`` (slosh) and ``a S_e delta (theta +
  sigma_i eta_i)`` (engine), springs ``m_j w_j^2`` and modal stiffness ``mu_i w_i^2``;
- virtual work of the thrust along the engine axis at the hinge, of the axial force D along
  the body axis and of the normal force ``-N_k alpha_k`` at each aerodynamic station.

With every effect off these are exactly equations (4)-(5) of reference 000. The yaw plane is
the pitch plane rotated +90 deg about the roll axis (z -> -y, theta -> psi, delta_theta ->
delta_psi, v_wz -> -v_wy); its lateral quantities are then sign-flipped to lie along +Y_D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .effects import Effects
from .point import BendingMode, PlantPoint

NAMES = {
    "pitch": {"z": "z", "theta": "theta", "delta": "delta_theta", "wind": "v_wz",
              "aero": "q_alpha", "suffix": ""},
    "yaw": {"z": "y", "theta": "psi", "delta": "delta_psi", "wind": "v_wy",
            "aero": "q_beta", "suffix": "_yaw"},
}


@dataclass
class Output:
    """y = ypos . q + yvel . q' + yw v_w (one output of one plane)."""

    name: str
    group: str
    unit: str
    ypos: np.ndarray
    yvel: np.ndarray
    yw: float = 0.0


@dataclass
class PlaneSystem:
    """Second-order matrices of one plane (or of both, once combined)."""

    axis: str
    coords: list[tuple[str, str, str]]  # (name, group, unit)
    M: np.ndarray
    C: np.ndarray
    Cv: np.ndarray  # the part of C that multiplies body velocity and body rate (aero, damping)
    K: np.ndarray
    F0: np.ndarray
    F2: np.ndarray
    Fw: np.ndarray
    outputs: list[Output]


def _mode_values(modes: tuple[BendingMode, ...], station: float, path: str) -> np.ndarray:
    """(k, 2) array of (phi, sigma) at a station."""
    return np.array([m.at(station, f"{path}[{i}]") for i, m in enumerate(modes)]).reshape(-1, 2)


def _coords(axis: str, k: int, n_slosh: int) -> list[tuple[str, str, str]]:
    nm = NAMES[axis]
    out = [(nm["z"], "rigid", "m"), (nm["theta"], "rigid", "rad")]
    out += [(f"eta{i + 1}{nm['suffix']}", "bending", "m") for i in range(k)]
    out += [(f"slosh{j + 1}{nm['suffix']}", "slosh", "m") for j in range(n_slosh)]
    return out


def build_plane(point: PlantPoint, effects: Effects, axis: str, path: str) -> PlaneSystem:
    """The plane's second-order system in physical coordinates (see the module docstring)."""
    inertia = point.pitch_inertia_kg_m2 if axis == "pitch" else point.yaw_inertia_kg_m2
    modes = point.modes(axis) if effects.bending else ()
    mpath = f"{path}.bending_yaw" if axis == "yaw" and point.bending_yaw else f"{path}.bending"
    slosh = point.slosh if effects.slosh else ()
    k, ns = len(modes), len(slosh)
    n = 2 + k + ns
    sys = PlaneSystem(axis, _coords(axis, k, ns), np.zeros((n, n)), np.zeros((n, n)),
                      np.zeros((n, n)), np.zeros((n, n)), np.zeros(n), np.zeros(n), np.zeros(n), [])
    sys.M[0, 0], sys.M[1, 1] = point.mass_kg, inertia
    for i, mode in enumerate(modes):
        mu, w = mode.generalized_mass_kg, mode.frequency_rad_s
        sys.M[2 + i, 2 + i] = mu
        sys.C[2 + i, 2 + i] = 2.0 * mode.damping_ratio * w * mu
        sys.K[2 + i, 2 + i] = mu * w**2
    _add_slosh(sys, point, slosh, modes, k, mpath)
    _add_thrust(sys, point, modes, mpath)
    _add_aero(sys, point, effects, modes, mpath)
    if effects.jet_damping:
        arm = point.nozzle_exit_station_m - point.cg_station_m
        sys.Cv[1, 1] += point.mass_flow_kg_s * arm**2
    sys.Cv[1, 1] -= point.pitch_damping_n_m_s
    if effects.tail_wags_dog:
        _add_tail_wags_dog(sys, point, modes, mpath)
    sys.C += sys.Cv
    sys.outputs = _outputs(point, effects, axis, modes, n, mpath)
    if axis == "yaw":
        _mirror(sys)
    return sys


def _add_slosh(sys, point, slosh, modes, k, mpath) -> None:
    a = point.axial_acceleration
    for j, mass in enumerate(slosh):
        js = 2 + k + j
        m, arm = mass.mass_kg, mass.station_m - point.cg_station_m
        sys.M[0, js] = sys.M[js, 0] = m
        sys.M[1, js] = sys.M[js, 1] = m * arm
        sys.M[js, js] = m
        for i, (phi, _) in enumerate(_mode_values(modes, mass.station_m, mpath)):
            sys.M[2 + i, js] = sys.M[js, 2 + i] = m * phi
        sys.C[js, js] = 2.0 * mass.damping_ratio * mass.frequency_rad_s * m
        sys.K[js, js] = m * mass.frequency_rad_s**2
        sys.K[js, 1] += a * m
        sys.K[1, js] += a * m


def _add_thrust(sys, point, modes, mpath) -> None:
    """The whole thrust turns with the body (T - D); the gimballed part turns with delta and
    with the structure at the hinge."""
    thrust, lever = point.gimballed_thrust, point.tvc_lever_arm_m
    sys.K[0, 1] += point.thrust_n - point.axial_force_n
    sys.F0[0] -= thrust
    sys.F0[1] -= thrust * lever
    hinge = _mode_values(modes, point.hinge_station_m, mpath)
    for i, (phi_h, sig_h) in enumerate(hinge):
        sys.K[0, 2 + i] += thrust * sig_h
        sys.K[1, 2 + i] -= thrust * (phi_h - lever * sig_h)
        sys.F0[2 + i] -= thrust * phi_h
        for m, (_, sig_m) in enumerate(hinge):
            sys.K[2 + i, 2 + m] += thrust * phi_h * sig_m


def _aero_stations(point: PlantPoint, effects: Effects) -> list[tuple[float, float]]:
    """(force slope N_k in N/rad, station) of each aerodynamic station."""
    if effects.distributed_aero:
        qs = point.dynamic_pressure_pa * point.reference_area_m2
        return [(qs * s.dcn_alpha_dx_per_m * s.length_m, s.station_m) for s in point.aero_stations]
    return [(point.normal_force_slope_n_per_rad, point.cp_station_m)]


def _add_aero(sys, point, effects, modes, mpath) -> None:
    """Normal force -N_k alpha_k at each station; alpha_k = local slope + local velocity / V."""
    n, speed = sys.M.shape[0], point.speed_m_s
    flexible = effects.distributed_aero and len(modes) > 0
    for slope, station in _aero_stations(point, effects):
        arm = station - point.cg_station_m
        g, h, hv = np.zeros(n), np.zeros(n), np.zeros(n)
        g[0], g[1], h[1], hv[0] = 1.0, arm, 1.0, 1.0 / speed
        hv[1] = arm / speed if effects.aero_damping else 0.0
        if flexible:
            vals = _mode_values(modes, station, mpath)
            g[2:2 + len(modes)] = vals[:, 0]
            h[2:2 + len(modes)] = vals[:, 1]
            hv[2:2 + len(modes)] = vals[:, 0] / speed
        sys.K += slope * np.outer(g, h)
        sys.Cv += slope * np.outer(g, hv)
        sys.Fw += slope * g / speed


def _add_tail_wags_dog(sys, point, modes, mpath) -> None:
    eng, a, lever = point.engine, point.axial_acceleration, point.tvc_lever_arm_m
    se, ie, cnt = eng.first_moment_kg_m, eng.hinge_inertia_kg_m2, eng.count
    sys.F2[0] -= cnt * se
    sys.F2[1] -= cnt * (se * lever + ie)
    sys.F0[1] -= cnt * a * se
    for i, (phi_h, sig_h) in enumerate(_mode_values(modes, point.hinge_station_m, mpath)):
        sys.F2[2 + i] -= cnt * (se * phi_h + ie * sig_h)
        sys.F0[2 + i] -= cnt * a * se * sig_h


def _outputs(point, effects, axis, modes, n, mpath) -> list[Output]:
    nm, speed, q = NAMES[axis], point.speed_m_s, point.dynamic_pressure_pa
    e = np.eye(n)
    cp_arm = (point.cp_station_m - point.cg_station_m) if effects.aero_damping else 0.0
    outs = [
        Output(nm["aero"], "aero", "Pa rad", q * e[1], q / speed * (e[0] + cp_arm * e[1]),
               -q / speed),
        Output(nm["z"], "rigid", "m", e[0], 0 * e[0]),
        Output(nm["z"] + "_dot", "rigid", "m/s", 0 * e[0], e[0]),
        Output(nm["theta"], "rigid", "rad", e[1], 0 * e[0]),
        Output(nm["theta"] + "_dot", "rigid", "rad/s", 0 * e[0], e[1]),
    ]
    if effects.sensor:
        station = point.sensor_station_m
        vals = _mode_values(modes, station, mpath)
        att = e[1].copy()
        att[2:2 + len(modes)] = vals[:, 1]
        pos = e[0] + (station - point.cg_station_m) * e[1]
        pos[2:2 + len(modes)] = vals[:, 0]
        outs += [
            Output(nm["theta"] + "_sensor", "sensor", "rad", att, 0 * att),
            Output(nm["theta"] + "_dot_sensor", "sensor", "rad/s", 0 * att, att),
            Output(nm["z"] + "_sensor", "sensor", "m", pos, 0 * pos),
            Output(nm["z"] + "_dot_sensor", "sensor", "m/s", 0 * pos, pos),
        ]
    return outs


def _mirror(sys: PlaneSystem) -> None:
    """Pitch-form yaw plane -> physical yaw plane: y, slosh and v_wy along +Y_D."""
    s = np.array([-1.0 if (g == "slosh" or i == 0) else 1.0
                  for i, (_, g, _) in enumerate(sys.coords)])
    S = np.diag(s)
    for name in ("M", "C", "Cv", "K"):
        setattr(sys, name, S @ getattr(sys, name) @ S)
    sys.F0, sys.F2, sys.Fw = s * sys.F0, s * sys.F2, -s * sys.Fw
    for out in sys.outputs:
        sign = -1.0 if out.name.startswith("y") else 1.0
        out.ypos, out.yvel, out.yw = sign * out.ypos * s, sign * out.yvel * s, -sign * out.yw
