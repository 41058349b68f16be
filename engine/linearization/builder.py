"""Analytic launcher linearization: PlantPoint + Effects -> LinearModel (reference 000 §4.1).

The state vector of each axis is ordered by the blocks of equation (10): actuator
(delta, delta'), rigid (z, z', theta, theta'), bending (eta_i, eta_i'), slosh (s_j, s_j');
the yaw axis follows the pitch axis. Inputs per axis: the TVC deflection (``delta_theta``, or
``delta_theta_cmd`` with the actuator effect), the nozzle angular acceleration
``delta_theta_ddot`` (tail-wags-dog without actuator, Table 1) and the wind ``v_wz``.

Pitch-yaw coupling (roll rate p) writes both planes in axes that roll with the body at
constant p, where an axisymmetric plant is time-invariant: the inertial acceleration gains
Coriolis and centripetal terms (``z'' + 2 p y' - p^2 z``), Euler's equations the gyroscopic
terms (``I_yy q' + (I_xx - I_zz) p r``, with body rates ``q = theta' - p psi``,
``r = psi' + p theta``), and the aerodynamics and gyros see body-axis velocities and rates.
Terms of order p in the slosh and bending equations are neglected.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .effects import Effects, check_axes, validate_actuator, validate_effects
from .linear_model import LinearModel, Signal
from .plane import NAMES, PlaneSystem, build_plane
from .point import PlantPoint


def build_linear_model(point: PlantPoint, effects: Effects | None = None,
                       axes: Sequence[str] = ("pitch",), path: str = "point") -> LinearModel:
    """The analytic linear model at one point; bad data raises naming ``path``'s field."""
    system, planes, effects, _, _ = plant_parts(point, effects, axes, path)
    return _first_order(system, planes, point, effects)


def plant_parts(point: PlantPoint, effects: Effects | None = None,
                axes: Sequence[str] = ("pitch",), path: str = "point") -> tuple:
    """The second-order planes of ``build_linear_model`` (mass, damping, stiffness and force
    matrices, combined over the axes): everything but the actuator, which enters only the
    first-order form (``model_from_parts``). Points that differ only in the actuator share
    them: the planes do not read it."""
    effects = effects or Effects()
    axes = check_axes(tuple(axes), effects)
    validate_effects(point, effects, axes, path)
    planes = [build_plane(point, effects, axis, path) for axis in axes]
    system = _combine(planes)
    if effects.pitch_yaw_coupling:
        _add_roll_coupling(system, point)
    return system, planes, effects, axes, path


def model_from_parts(parts: tuple, point: PlantPoint) -> LinearModel:
    """The analytic model of ``point`` from ``plant_parts`` of a point equal to it but for
    the actuator (the parts are read, not changed)."""
    system, planes, effects, _, path = parts
    validate_actuator(point, effects, path)
    return _first_order(system, planes, point, effects)


def linearize_points(points: Sequence[PlantPoint], effects: Effects | None = None,
                     axes: Sequence[str] = ("pitch",)) -> tuple[LinearModel, ...]:
    """One model per point (an LTV grid); errors name ``points[i]``."""
    return tuple(build_linear_model(p, effects, axes, path=f"points[{i}]")
                 for i, p in enumerate(points))


def _combine(planes: list[PlaneSystem]) -> PlaneSystem:
    if len(planes) == 1:
        return planes[0]
    from scipy.linalg import block_diag

    a, b = planes
    na, nb = a.M.shape[0], b.M.shape[0]
    outs = list(a.outputs)
    for o in a.outputs:
        o.ypos, o.yvel = np.r_[o.ypos, np.zeros(nb)], np.r_[o.yvel, np.zeros(nb)]
    for o in b.outputs:
        o.ypos, o.yvel = np.r_[np.zeros(na), o.ypos], np.r_[np.zeros(na), o.yvel]
        outs.append(o)

    def col(va, vb):
        return np.concatenate([np.c_[va, np.zeros(na)], np.c_[np.zeros(nb), vb]])

    return PlaneSystem(
        "both", a.coords + b.coords, block_diag(a.M, b.M), block_diag(a.C, b.C),
        block_diag(a.Cv, b.Cv), block_diag(a.K, b.K), col(a.F0, b.F0), col(a.F2, b.F2),
        col(a.Fw, b.Fw), outs,
    )


def _add_roll_coupling(sys: PlaneSystem, point: PlantPoint) -> None:
    """Rolling-axes terms (module docstring); z, theta, y, psi are coordinates 0, 1, na, na+1."""
    p = point.roll_rate_rad_s
    iz, ith = 0, 1
    iy = [n for n, _, _ in sys.coords].index("y")
    ips = iy + 1
    cv = sys.Cv.copy()
    # aerodynamics and damping see body-axis velocity (z' + p y, y' - p z) and rates (q, r)
    sys.K[:, iy] += p * cv[:, iz]
    sys.K[:, ips] -= p * cv[:, ith]
    sys.K[:, iz] -= p * cv[:, iy]
    sys.K[:, ith] += p * cv[:, ips]
    for out in sys.outputs:
        if out.group in ("aero", "sensor"):
            yv = out.yvel.copy()
            out.ypos[iy] += p * yv[iz]
            out.ypos[ips] -= p * yv[ith]
            out.ypos[iz] -= p * yv[iy]
            out.ypos[ith] += p * yv[ips]
    m = point.mass_kg
    sys.C[iz, iy] += 2.0 * p * m
    sys.K[iz, iz] -= p**2 * m
    sys.C[iy, iz] -= 2.0 * p * m
    sys.K[iy, iy] -= p**2 * m
    ix, iyy, izz = point.roll_inertia_kg_m2, point.pitch_inertia_kg_m2, point.yaw_inertia_kg_m2
    sys.C[ith, ips] += (ix - izz - iyy) * p
    sys.K[ith, ith] += (ix - izz) * p**2
    sys.C[ips, ith] += (izz + iyy - ix) * p
    sys.K[ips, ips] += (ix - iyy) * p**2


def _layout(planes: list[PlaneSystem], effects: Effects):
    """State signals and, per coordinate, its (position, velocity) state indices."""
    states: list[Signal] = []
    pos: list[int] = []
    vel: list[int] = []
    act: list[tuple[int, int]] = []
    units = {"m": "m/s", "rad": "rad/s"}
    for plane in planes:
        axis = plane.axis
        if effects.actuator:
            name = NAMES[axis]["delta"]
            act.append((len(states), len(states) + 1))
            states += [Signal(name, "actuator", axis, "rad"),
                       Signal(name + "_dot", "actuator", axis, "rad/s")]
        for name, group, unit in plane.coords:
            pos.append(len(states))
            vel.append(len(states) + 1)
            states += [Signal(name, group, axis, unit), Signal(name + "_dot", group, axis,
                                                               units[unit])]
    return states, pos, vel, act


def _inputs(planes: list[PlaneSystem], effects: Effects):
    inputs: list[Signal] = []
    ctrl, twd, wind = [], [], []
    for plane in planes:
        nm = NAMES[plane.axis]
        ctrl.append(len(inputs))
        cmd = nm["delta"] + ("_cmd" if effects.actuator else "")
        inputs.append(Signal(cmd, "control", plane.axis, "rad"))
        if effects.tail_wags_dog and not effects.actuator:
            twd.append(len(inputs))
            inputs.append(Signal(nm["delta"] + "_ddot", "twd", plane.axis, "rad/s^2"))
        wind.append(len(inputs))
        inputs.append(Signal(nm["wind"], "wind", plane.axis, "m/s"))
    return inputs, ctrl, twd, wind


def _first_order(sys: PlaneSystem, planes, point: PlantPoint, effects: Effects) -> LinearModel:
    states, pos, vel, act = _layout(planes, effects)
    inputs, ctrl, twd, wind = _inputs(planes, effects)
    nx, nu = len(states), len(inputs)
    A, B = np.zeros((nx, nx)), np.zeros((nx, nu))
    minv = np.linalg.inv(sys.M)
    nq = len(pos)
    g0, g2, gw = (minv @ np.reshape(f, (nq, -1)) for f in (sys.F0, sys.F2, sys.Fw))
    A[np.ix_(pos, vel)] = np.eye(nq)
    A[np.ix_(vel, pos)] = -minv @ sys.K
    A[np.ix_(vel, vel)] = -minv @ sys.C
    B[np.ix_(vel, wind)] = gw
    if effects.actuator:
        wn = point.actuator.natural_frequency_rad_s
        zeta = point.actuator.damping_ratio
        for k, (i_d, i_dd) in enumerate(act):
            A[i_d, i_dd] = 1.0
            A[i_dd, i_d], A[i_dd, i_dd] = -wn**2, -2.0 * zeta * wn
            B[i_dd, ctrl[k]] = wn**2
            A[vel, i_d] += g0[:, k] - g2[:, k] * wn**2
            A[vel, i_dd] += -g2[:, k] * 2.0 * zeta * wn
            B[vel, ctrl[k]] += g2[:, k] * wn**2
    else:
        B[np.ix_(vel, ctrl)] = g0
        if twd:
            B[np.ix_(vel, twd)] = g2
    outputs = [Signal(o.name, o.group, planes[0].axis if len(planes) == 1 else
                      ("pitch" if k < len(planes[0].outputs) else "yaw"), o.unit)
               for k, o in enumerate(sys.outputs)]
    C, D = np.zeros((len(outputs), nx)), np.zeros((len(outputs), nu))
    for r, o in enumerate(sys.outputs):
        C[r, pos] = o.ypos
        C[r, vel] = o.yvel
        D[r, wind] = o.yw * _axis_mask(inputs, wind, outputs[r].axis)
    info = {
        "axial_acceleration_m_s2": point.axial_acceleration,
        "bending_frequencies_rad_s": {
            p.axis: [m.frequency_rad_s for m in point.modes(p.axis)] if effects.bending else []
            for p in planes
        },
        "dynamic_pressure_pa": point.dynamic_pressure_pa,
    }
    return LinearModel(point.time_s, A, B, C, D, tuple(states), tuple(inputs), tuple(outputs),
                       effects.enabled(), info)


def _axis_mask(inputs: list[Signal], wind: list[int], axis: str) -> np.ndarray:
    return np.array([1.0 if inputs[w].axis == axis else 0.0 for w in wind])
