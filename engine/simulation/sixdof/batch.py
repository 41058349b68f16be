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


def _composite(c: EndCondition, vals: np.ndarray, i: int):
    """Vectorized ``conditions.composite`` over the trailing axes of the leaves' masked
    values (``np.where(armed, g, UNARMED)``), from leaf i; also the index after its leaves."""
    if isinstance(c, Condition):
        return vals[i], i + 1
    children = c.any if isinstance(c, AnyOf) else c.all
    parts = []
    for child in children:
        v, i = _composite(child, vals, i)
        parts.append(v)
    stack = np.stack(parts)
    return (stack.max(axis=0) if isinstance(c, AnyOf) else stack.min(axis=0)), i


def totals(tree: EndCondition, n_leaves: int, g: np.ndarray, armed: np.ndarray):
    """(value, reason index) of [condition, backup, impact]: value >= 0 fires. The leaves are
    masked in one call; a single-leaf tree's rows are then [condition, backup, impact] as
    they stand (no stack: this runs after every block)."""
    vals = np.where(armed, g, UNARMED)
    if isinstance(tree, Condition):
        stack = vals
    else:
        stack = np.stack([_composite(tree, vals, 0)[0], vals[n_leaves], vals[n_leaves + 1]])
    return stack.max(axis=0), stack.argmax(axis=0)


__all__ = ["AllOf", "AnyOf", "Mapped", "columns", "totals"]
