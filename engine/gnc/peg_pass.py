"""One pass of Powered Explicit Guidance and the iteration of passes (internal to peg.py).

The steps of a pass are listed in ``engine.gnc.peg``; this module holds the state carried from
pass to pass (``Memory``), the steering solve, the predictor calls and the per-sample
iteration with Anderson acceleration.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from engine.gnc.peg_anderson import anderson_step
from engine.gnc.peg_predict import make_grid, steering
from engine.gnc.peg_target import desired_state
from engine.gnc.peg_vehicle import PegVehicle, stage_burn_times, thrust_moments


@dataclass(frozen=True)
class Memory:
    """What a pass carries to the next (batch axis first, last for the node gravities)."""

    v_go: np.ndarray  # velocity to be gained by thrust (N, 3) [m/s]
    r_bias: np.ndarray  # r_go - r_thrust (N, 3) [m]
    g_nodes: np.ndarray  # gravity at the path nodes (3, q, S * segments, N) [m/s^2]
    r_d: np.ndarray  # desired cutoff position (N, 3) [m]
    i_z: np.ndarray  # downrange unit vector at cutoff (N, 3)


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (N, 3) arrays."""
    return np.einsum("ij,ij->i", a, b)


def norm3(a: np.ndarray) -> np.ndarray:
    return np.sqrt(dot3(a, a))


def unit3(x: np.ndarray) -> np.ndarray:
    return x / np.maximum(norm3(x), 1e-300)[:, None]


def _free_components(r_go, lam, s_int, i_z, n_hat, radius_free: bool) -> np.ndarray:
    """Set the unconstrained components of r_go so that lam . r_go = S (UPFG)."""
    if not radius_free:
        lam_z = dot3(lam, i_z)
        lam_z = np.where(np.abs(lam_z) < 0.05, np.copysign(0.05, lam_z), lam_z)
        r_xy = r_go - dot3(i_z, r_go)[:, None] * i_z
        return r_xy + ((s_int - dot3(lam, r_xy)) / lam_z)[:, None] * i_z
    r_n, lam_n = dot3(r_go, n_hat), dot3(lam, n_hat)
    c = (s_int - r_n * lam_n) / np.maximum(1.0 - lam_n * lam_n, 1e-6)
    return c[:, None] * (lam - lam_n[:, None] * n_hat) + r_n[:, None] * n_hat


def _steer(mem, r, v, t_go, integrals, r_grav, tgt, radius_free) -> tuple[np.ndarray, ...]:
    """lambda, lambda_dot and r_go of step 3 of the module docstring."""
    big_l, big_j, s_int, q_int = integrals
    lam = unit3(mem.v_go)
    r_go = mem.r_d - (r + v * t_go[:, None] + r_grav) + mem.r_bias
    r_go = _free_components(r_go, lam, s_int, mem.i_z, tgt["normal_I"], radius_free)
    denom = q_int - s_int * big_j / big_l
    ok = np.abs(denom) > 1e-12 * np.maximum(np.abs(q_int), 1e-300)
    lam_dot = (r_go - s_int[:, None] * lam) / np.where(ok, denom, 1.0)[:, None]
    lam_dot = np.where(ok[:, None], lam_dot - dot3(lam_dot, lam)[:, None] * lam, 0.0)
    return lam, lam_dot, r_go


def _pass(mem: Memory, r, v, t, vehicle, tgt, cfg, radius_free, frozen_ok) -> tuple:
    """One PEG pass (module docstring): new memory, outputs and |v_miss| per sample."""
    burn = stage_burn_times(vehicle, norm3(mem.v_go))
    t_go = burn.sum(axis=1)
    big_l, big_j, big_h = (m[:, 0] for m in thrust_moments(vehicle, burn, t_go[:, None]))
    s_int, q_int = t_go * big_l - big_j, t_go * big_j - big_h
    grid = make_grid(vehicle.exhaust_velocity_m_s, vehicle.tau_s, burn, cfg.nodes, cfg.segments)
    dt_dnu = grid.dt_dnu
    lever = t_go - grid.s  # T - t: int_0^T (T - t) f dt
    g_old = mem.g_nodes * dt_dnu
    lam, lam_dot, r_go = _steer(mem, r, v, t_go, (big_l, big_j, s_int, q_int),
                                grid.total(g_old * lever), tgt, radius_free)
    frozen = frozen_ok & (t_go < cfg.freeze_time_s)
    t_lam = big_j / np.maximum(big_l, 1e-300)
    u = steering(grid, lam, np.where(frozen[:, None], 0.0, lam_dot), t_lam)
    v_thrust, r_thrust = grid.total(u), grid.total(u * lever)
    r_bias = np.where(frozen[:, None], mem.r_bias, r_go - r_thrust)
    displacement = grid.cumulative(grid.cumulative(u + g_old) * dt_dnu)
    g_nodes = cfg.accel(r.T[:, None, None, :] + v.T[:, None, None, :] * grid.s + displacement)
    g_new = g_nodes * dt_dnu
    r_p = r + v * t_go[:, None] + grid.total(g_new * lever) + r_thrust
    v_p = v + grid.total(g_new) + v_thrust
    r_d, v_d, _, i_z = desired_state(tgt, r_p, v_p, cfg.mu_m3_s2)
    v_miss = v_d - v_p
    new = Memory(mem.v_go + v_miss, r_bias, g_nodes, r_d, i_z)
    out = {"lam": lam, "lam_dot": lam_dot, "t_ref": t + t_lam, "t_go": t_go,
           "r_p": r_p, "v_p": v_p, "frozen": frozen}
    return new, out, norm3(v_miss)


def _take(x: Any, keep: np.ndarray) -> Any:
    """The samples ``keep`` (index or mask) of a batch object (the batch axis is the last one
    of the node gravities, the first one elsewhere)."""
    if isinstance(x, dict):
        return {key: _take(value, keep) for key, value in x.items()}
    if isinstance(x, Memory):
        fields = {f: getattr(x, f)[keep] for f in Memory.__dataclass_fields__ if f != "g_nodes"}
        return Memory(g_nodes=x.g_nodes[..., keep], **fields)
    if isinstance(x, PegVehicle):
        return PegVehicle(x.thrust_N[keep], x.exhaust_velocity_m_s[keep], x.mass_kg[keep],
                          x.burn_time_s[keep])
    return x[keep]


def _put(full: Any, idx: np.ndarray, part: Any) -> None:
    """Write the samples idx of a batch object in place (fresh arrays of this update only)."""
    if isinstance(full, dict):
        for key in full:
            full[key][idx] = part[key]
        return
    for f in Memory.__dataclass_fields__:
        if f == "g_nodes":
            full.g_nodes[..., idx] = part.g_nodes
        else:
            getattr(full, f)[idx] = getattr(part, f)


def _accelerate(xs, gs, mem: Memory, new: Memory, scale, miss, cfg) -> Memory:
    """Anderson step on (v_go, r_bias / scale) once |v_miss| is below anderson_start_m_s.

    The slowest mode of the PEG iteration (v_go and r_bias coupled through the turning losses)
    contracts by about 0.93 a pass in a strongly lofted ascent; Anderson mixing of depth 2
    removes it (the residual then falls by orders of magnitude in ten passes).
    """
    if cfg.anderson_depth == 0:
        return new
    xs.append(np.concatenate([mem.v_go, mem.r_bias / scale[:, None]], axis=1))
    gs.append(np.concatenate([new.v_go, new.r_bias / scale[:, None]], axis=1))
    del xs[:-(cfg.anderson_depth + 1)], gs[:-(cfg.anderson_depth + 1)]
    if len(xs) < 2:
        return new
    x = np.where((miss <= cfg.anderson_start_m_s)[:, None],
                 anderson_step(xs, gs, cfg.anderson_depth), gs[-1])
    return replace(new, v_go=x[:, :3], r_bias=x[:, 3:] * scale[:, None])


def iterate(mem, r, v, t, vehicle, tgt, cfg, radius_free, previous, max_iter):
    """Passes until each sample converges; later passes run on the unconverged samples only
    (elementwise arithmetic, so a sample's result does not depend on the rest of the batch)."""
    n = r.shape[0]
    converged = np.zeros(n, bool)
    iterations = np.zeros(n, int)
    idx = np.arange(n)
    sub = (mem, r, v, t, vehicle, tgt)
    full_mem = full_out = None
    xs, gs, scale = [], [], None
    for it in range(max_iter):
        new_mem, new_out, miss = _pass(*sub, cfg, radius_free, previous is not None)
        scale = np.maximum(new_out["t_go"], 1.0) if scale is None else scale
        new_mem = _accelerate(xs, gs, sub[0], new_mem, scale, miss, cfg)
        if full_mem is None:
            full_mem, full_out = new_mem, new_out
        else:
            _put(full_mem, idx, new_mem)
            _put(full_out, idx, new_out)
        iterations[idx] += 1
        done = miss <= cfg.tolerance_m_s + cfg.tolerance_rel * norm3(new_mem.v_go)
        converged[idx[done]] = True
        if done.all() or it == max_iter - 1:
            break
        keep = np.flatnonzero(~done)
        idx, scale = idx[keep], scale[keep]
        xs, gs = [x[keep] for x in xs], [g[keep] for g in gs]
        sub = (_take(new_mem, keep), *(_take(a, keep) for a in sub[1:]))
    return full_mem, full_out, converged, iterations
