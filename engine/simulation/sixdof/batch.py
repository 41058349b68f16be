"""Batched evaluation helpers: mapped functions on preallocated buffers, vectorized conditions."""

from __future__ import annotations

import casadi as ca
import numpy as np

from engine.simulation.conditions import UNARMED
from engine.simulation.fastcall import FastCall
from engine.spec.mission import AllOf, AnyOf, Condition, EndCondition


class Mapped:
    """``f.map(n)`` for any n, cached, called on dense column-major numpy blocks."""

    def __init__(self, f: ca.Function):
        self.f = f
        self._by_n: dict[int, FastCall] = {}

    def __call__(self, n: int, *args: np.ndarray) -> list[np.ndarray]:
        fc = self._by_n.get(n)
        if fc is None:
            fc = FastCall(self.f.map(n) if n > 1 else self.f)
            self._by_n[n] = fc
        for buf, a in zip(fc.args, args, strict=True):
            buf[:] = np.asarray(a, dtype=float).ravel(order="F")
        fc()
        return [r.copy() for r in fc.res]


def columns(flat: np.ndarray, rows: int) -> np.ndarray:
    """A flat column-major result as a (rows, columns) array."""
    return flat.reshape((-1, rows)).T


def composite_np(c: EndCondition, g: np.ndarray, armed: np.ndarray, i: int = 0):
    """Vectorized ``conditions.composite`` over the trailing axes of g (leaves first)."""
    if isinstance(c, Condition):
        return np.where(armed[i], g[i], UNARMED), i + 1
    children = c.any if isinstance(c, AnyOf) else c.all
    vals = []
    for child in children:
        v, i = composite_np(child, g, armed, i)
        vals.append(v)
    stack = np.stack(vals)
    return (stack.max(axis=0) if isinstance(c, AnyOf) else stack.min(axis=0)), i


def totals(tree: EndCondition, n_leaves: int, g: np.ndarray, armed: np.ndarray):
    """(value, reason index) of [condition, backup, impact]: value >= 0 fires."""
    cond, _ = composite_np(tree, g[:n_leaves], armed[:n_leaves])
    backup = np.where(armed[n_leaves], g[n_leaves], UNARMED)
    impact = np.where(armed[n_leaves + 1], g[n_leaves + 1], UNARMED)
    stack = np.stack([cond, backup, impact])
    return stack.max(axis=0), stack.argmax(axis=0)


__all__ = ["AllOf", "AnyOf", "Mapped", "columns", "composite_np", "totals"]
