"""The sampled autopilot loop: the continuous plant discretized, the discrete controller.

Choice: the continuous plant from the deflection command to the measurements is discretized
with a zero-order hold at the autopilot's sample time (exact at the sampling instants for a
command held between samples), and the loop is analysed in the z domain. The measurements are
``theta_sensor``/``theta_dot_sensor`` when the model has them (sensor effect: bending slope at
the sensor station) and ``theta``/``theta_dot`` otherwise; the same in yaw with ``psi``.

Latency (``AutopilotPoint.delay_s`` = tau = d Ts + eps, 0 <= eps < Ts): the command computed
from the measurements at t_k reaches the actuator at t_k + tau. The whole samples are z^-d in
the controller; the fraction eps is exact in the plant's discretization with an input delay
(Franklin, Powell & Workman, Digital Control of Dynamic Systems, 3rd ed., section 4.3.4;
Astrom & Wittenmark, Computer-Controlled Systems, section 2.3)::

    x[k+1] = Phi x[k] + Gamma1 w[k-1] + Gamma0 w[k],    w[k] = u[k-d]
    Gamma0 = int_0^(Ts-eps) e^(A s) ds B,   Gamma1 = e^(A (Ts-eps)) int_0^eps e^(A s) ds B

with w[k-1] one more plant state per input. The loop is continuous in tau (at eps -> Ts,
Gamma0 -> 0 and Gamma1 -> the whole-sample Gamma, one sample later).

An open loop can keep the whole samples of its own axis out of the states
(``open_loop(..., factored_delay=True)``): they are in series with the break point, so
L(z) = z^-d L0(z), and on the unit circle z^-d = e^(-j w d Ts) is a scalar factor
(``LoopSystem.output_delay``). Loops of different latency then have the same states (the
fraction's one per input aside) and a modal form; d samples in the states are a chain of d
poles at z = 0, defective from d = 2 on. Poles and ``to_control`` use the augmented system.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import block_diag, expm

from .autopilot import AutopilotPoint, AxisAutopilot, DiscreteFilter
from .linear_model import LinearModel
from .plane import NAMES

StateSpace = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True, eq=False)
class LoopSystem:
    """A state-space system with its sample time (``dt`` None: continuous)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float | None
    delay_states: int = 0  #: states of the latency (their number changes at whole samples)
    output_delay: int = 0  #: whole samples z^-d of a SISO loop outside the states

    def augmented(self) -> LoopSystem:
        """The same system with ``output_delay`` as states (a chain after the output)."""
        if not self.output_delay:
            return self
        sys = (self.A, self.B, self.C, self.D)
        A, B, C, D = _series(sys, _tf_ss([1.0], np.r_[1.0, np.zeros(self.output_delay)]))
        return LoopSystem(A, B, C, D, self.dt, self.delay_states + self.output_delay)

    def poles(self) -> np.ndarray:
        A = self.augmented().A
        ev = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
        return ev[np.lexsort((ev.imag, ev.real))]

    def to_control(self):
        import control as ct

        s = self.augmented()
        return ct.ss(s.A, s.B, s.C, s.D, dt=0 if s.dt is None else s.dt)


def _tf_ss(num, den) -> StateSpace:
    """Controllable canonical form of a proper SISO transfer function."""
    num = np.trim_zeros(np.asarray(num, dtype=float), "f")
    den = np.asarray(den, dtype=float)
    num, den = (num if num.size else np.zeros(1)) / den[0], den / den[0]
    n = den.size - 1
    if n == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[num[-1]]])
    num = np.r_[np.zeros(n + 1 - num.size), num]
    d = num[0]
    A = np.zeros((n, n))
    A[0, :] = -den[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    C = (num[1:] - d * den[1:]).reshape(1, n)
    return A, B, C, np.array([[d]])


def _series(first: StateSpace, second: StateSpace) -> StateSpace:
    a1, b1, c1, d1 = first
    a2, b2, c2, d2 = second
    n1, n2 = a1.shape[0], a2.shape[0]
    A = np.block([[a1, np.zeros((n1, n2))], [b2 @ c1, a2]])
    return A, np.vstack([b1, b2 @ d1]), np.hstack([d2 @ c1, c2]), d2 @ d1


def controller(axis: AxisAutopilot, dt: float, delay_samples: int = 0) -> StateSpace:
    """Discrete controller of one axis: inputs (theta_m, omega_m), output delta_cmd."""
    g = axis.gains
    if g.ki != 0.0:
        att = _tf_ss([g.kp + g.ki * dt, -g.kp], [1.0, -1.0])
    else:
        att = _tf_ss([g.kp], [1.0])
    rate_f = axis.rate_filter or DiscreteFilter((1.0,), (1.0,))
    rate = _series(_tf_ss(rate_f.num, rate_f.den), _tf_ss([g.kd], [1.0]))
    na, nr = att[0].shape[0], rate[0].shape[0]
    summed = (block_diag(att[0], rate[0]).reshape(na + nr, na + nr),
              block_diag(att[1], rate[1]).reshape(na + nr, 2),
              np.hstack([att[2], rate[2]]), np.hstack([att[3], rate[3]]))
    if axis.bending_filter is not None:
        summed = _series(summed, _tf_ss(axis.bending_filter.num, axis.bending_filter.den))
    if delay_samples:
        summed = _series(summed, _tf_ss([1.0], np.r_[1.0, np.zeros(delay_samples)]))
    return summed


def measured_plant(model: LinearModel, axes: tuple[str, ...]) -> tuple[StateSpace, list[int]]:
    """The continuous plant from the control inputs to (attitude, rate) per axis."""
    if any(s.group == "twd" for s in model.inputs):
        raise ValueError("model: tail-wags-dog without actuator has a delta'' input; "
                         "closed-loop analysis needs the actuator effect")
    u_idx, y_idx = [], []
    for axis in axes:
        ctrl = [i for i, s in enumerate(model.inputs) if s.group == "control" and s.axis == axis]
        if not ctrl:
            raise ValueError(f"model: no control input for axis {axis!r}")
        u_idx.append(ctrl[0])
        theta = NAMES[axis]["theta"]
        names = model.output_names
        for meas in (theta, theta + "_dot"):
            name = meas + "_sensor" if meas + "_sensor" in names else meas
            y_idx.append(model.index("output", name))
    D = model.D[np.ix_(y_idx, u_idx)]
    if np.any(D != 0.0):
        raise ValueError("model: the measurements have a direct feedthrough from the deflection")
    return (model.A, model.B[:, u_idx], model.C[y_idx, :], D), u_idx


def _zoh(a: np.ndarray, b: np.ndarray, h) -> tuple[np.ndarray, np.ndarray]:
    """(e^(A h), int_0^h e^(A s) ds B) of a stack, from one ``expm`` of [[A, B], [0, 0]] h
    (``h`` a scalar or one per system of the stack)."""
    n, m = b.shape[-2:]
    h = np.asarray(h, float)[..., None, None]
    big = np.zeros(a.shape[:-2] + (n + m, n + m))
    big[..., :n, :n], big[..., :n, n:] = a * h, b * h
    e = expm(big)
    return e[..., :n, :n], e[..., :n, n:]


def discretize(sys: StateSpace, dt: float, delay_s=0.0) -> StateSpace:
    """Zero-order-hold discretization (a stack of systems, ``a`` of shape (..., n, n), one
    ``expm`` call per interval), with an input delay ``delay_s`` in [0, dt) (module
    docstring; a scalar or one per system): unless it is 0, the states are [x; w[k-1]] and
    C gains zero columns."""
    a, b, c, d = sys
    eps = np.asarray(delay_s, float)
    if not np.any(eps):
        return (*_zoh(a, b, dt), c, d)
    if np.any(eps < 0.0) or np.any(eps >= dt):
        raise ValueError(f"delay_s: the fraction of a sample must lie in [0, {dt}), got {delay_s}")
    n, m = b.shape[-2:]
    phi0, gamma0 = _zoh(a, b, dt - eps)
    phi1, g1 = _zoh(a, b, eps)
    big_a = np.zeros(a.shape[:-2] + (n + m, n + m))
    big_a[..., :n, :n], big_a[..., :n, n:] = phi0 @ phi1, phi0 @ g1
    big_b = np.zeros(a.shape[:-2] + (n + m, m))
    big_b[..., :n, :], big_b[..., n:, :] = gamma0, np.eye(m)
    if c is not None:
        c = np.concatenate([c, np.zeros(c.shape[:-1] + (m,))], axis=-1)
    return big_a, big_b, c, d


def control_axes(model: LinearModel) -> tuple[str, ...]:
    """The axes (pitch, yaw, in that order) with a control input in ``model``."""
    present = {s.axis for s in model.inputs if s.group == "control"}
    return tuple(a for a in ("pitch", "yaw") if a in present)


def discrete_plant(model: LinearModel, autopilot: AutopilotPoint, cache: dict | None = None,
                   undelayed: str | None = None):
    """The parts shared by the closed loop and every open loop of one point: the measured
    plant discretized at the autopilot's sample time and the stacked controller (``cache``:
    controllers already made, by axis data, sample time and delay; ``undelayed``: as
    ``controller_stack``'s, for ``open_loop``'s ``factored_delay`` at that axis)."""
    plant, _ = measured_plant(model, control_axes(model))
    eps = autopilot.delay_split[1]
    return (discretize(plant, autopilot.sample_time_s, eps),
            controller_stack(model, autopilot, cache, undelayed))


def discrete_plants(models: list[LinearModel], autopilots: list[AutopilotPoint],
                    cache: dict | None = None, undelayed: str | None = None) -> list:
    """``discrete_plant`` of many models of one shape and sample time, discretized in one
    ``expm`` call (two with a fraction of a sample of delay, ``discretize``)."""
    made: dict = {}  # models that share their matrices (a family's) share their plant
    plants = []
    for m in models:
        key = (id(m.A), id(m.B), id(m.C), id(m.D), id(m.inputs), id(m.outputs))
        if key not in made:
            made[key] = measured_plant(m, control_axes(m))[0]
        plants.append(made[key])
    dt = autopilots[0].sample_time_s
    if any(ap.sample_time_s != dt for ap in autopilots) or \
            len({p[0].shape + p[1].shape for p in plants}) > 1:
        return [discrete_plant(m, ap, cache, undelayed)
                for m, ap in zip(models, autopilots, strict=True)]
    eps = np.array([ap.delay_split[1] for ap in autopilots])
    out: list = [None] * len(models)
    cache = {} if cache is None else cache
    for ks in (np.nonzero(eps == 0.0)[0], np.nonzero(eps > 0.0)[0]):  # two state sizes
        if not ks.size:
            continue
        first: dict = {}  # one discretization per plant and delay
        for k in ks:
            first.setdefault((id(plants[k]), eps[k]), k)
        at = list(first.values())
        index = {key: j for j, key in enumerate(first)}
        ad, bd, _, _ = discretize((np.stack([plants[k][0] for k in at]),
                                   np.stack([plants[k][1] for k in at]), None, None), dt,
                                  eps[at])
        for k in ks:
            j = index[(id(plants[k]), eps[k])]
            c, d = plants[k][2], plants[k][3]
            if eps[k]:
                c = np.hstack([c, np.zeros((c.shape[0], bd.shape[-1]))])
            out[k] = ((ad[j], bd[j], c, d),
                      controller_stack(models[k], autopilots[k], cache, undelayed))
    return out


def controller_stack(model: LinearModel, autopilot: AutopilotPoint, cache: dict | None = None,
                     undelayed: str | None = None):
    """The controllers of the model's axes stacked (``discrete_plant``); ``undelayed``: an
    axis whose whole samples of latency are left out (``open_loop``'s ``factored_delay``)."""
    autopilot.validate()
    axes, dt = control_axes(model), autopilot.sample_time_s
    cache = {} if cache is None else cache
    ks = []
    for a in axes:
        key = (autopilot.axis(a), dt, 0 if a == undelayed else autopilot.delay_split[0])
        if key not in cache:
            cache[key] = controller(*key)
        ks.append(cache[key])
    if len(ks) == 1:
        return ks[0]
    ak = block_diag(*[k[0] for k in ks]) if any(k[0].size for k in ks) else np.zeros((0, 0))
    nk = sum(k[0].shape[0] for k in ks)
    ak = ak.reshape(nk, nk)
    bk = block_diag(*[k[1] for k in ks]).reshape(nk, 2 * len(axes))
    ck = block_diag(*[k[2] for k in ks]).reshape(len(axes), nk)
    dk = block_diag(*[k[3] for k in ks]).reshape(len(axes), 2 * len(axes))
    return ak, bk, ck, dk


def _assemble(model: LinearModel, autopilot: AutopilotPoint, open_axis: int | None,
              plant_d=None, outside: int = 0) -> LoopSystem:
    """The loop; ``outside``: the open axis's whole samples left out of its controller."""
    axes, dt = control_axes(model), autopilot.sample_time_s
    plant_d = plant_d if plant_d is not None else discrete_plant(model, autopilot)
    (ap, bp, cp, _), (ak, bk, ck, dk) = plant_d
    nk = ak.shape[0]
    d, eps = autopilot.delay_split
    extra = (d + (eps > 0.0)) * len(axes) - outside
    z = np.eye(len(axes))
    if open_axis is not None:
        z[open_axis, open_axis] = 0.0
    A = np.block([[ap + bp @ z @ dk @ cp, bp @ z @ ck], [bk @ cp, ak]])
    n = A.shape[0]
    if open_axis is None:
        return LoopSystem(A, np.zeros((n, 0)), np.zeros((0, n)), np.zeros((0, 0)), dt, extra)
    B = np.vstack([bp[:, [open_axis]], np.zeros((nk, 1))])
    C = -np.hstack([dk[[open_axis]] @ cp, ck[[open_axis]]])
    return LoopSystem(A, B, C, np.zeros((1, 1)), dt, extra, outside)


def closed_loop(model: LinearModel, autopilot: AutopilotPoint,
                plant_d=None) -> LoopSystem:
    """The discrete closed loop (plant states, then controller states); its poles are in z.
    ``plant_d``: ``discrete_plant(model, autopilot)``, if already made."""
    return _assemble(model, autopilot, None, plant_d)


def open_loop(model: LinearModel, autopilot: AutopilotPoint, axis: str = "pitch",
              plant_d=None, factored_delay: bool = False) -> LoopSystem:
    """Loop transfer L(z) broken at the ``axis`` deflection command, other axes closed.

    Sign: negative-feedback convention, the closed loop is stable iff 1 + L has no
    zeros outside the unit circle (``L = -K G``). ``factored_delay``: the axis's whole
    samples of latency as ``output_delay`` instead of states (module docstring; ``plant_d``
    then ``discrete_plant(model, autopilot, undelayed=axis)``, if already made).
    """
    axes = control_axes(model)
    if axis not in axes:
        raise ValueError(f"axis: {axis!r} not in the model's axes {axes}")
    d = autopilot.delay_split[0] if factored_delay else 0
    if factored_delay and plant_d is None:
        plant_d = discrete_plant(model, autopilot, undelayed=axis)
    return _assemble(model, autopilot, axes.index(axis), plant_d, d)
