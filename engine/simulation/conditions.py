"""End-condition trees: flattening to leaves and edge-triggered evaluation.

Each leaf has a value g that is >= 0 once it holds. A leaf is *armed* once it has been seen
not to hold (g < 0) after the phase started, so a condition fires on a crossing, never because
it already held at the phase start. 'any' fires when its first armed child holds; 'all' when
every child is armed and holds at the same time. The composite value is continuous (max for 'any', min for
'all'), so the crossing time is found by root finding on it.
"""

from __future__ import annotations

from collections.abc import Sequence

from engine.spec.mission import AllOf, AnyOf, Condition, EndCondition

UNARMED = -1.0e30


def flatten(c: EndCondition) -> list[Condition]:
    """Leaves of the tree in depth-first order."""
    if isinstance(c, Condition):
        return [c]
    children = c.any if isinstance(c, AnyOf) else c.all
    out: list[Condition] = []
    for child in children:
        out += flatten(child)
    return out


def composite(c: EndCondition, g: Sequence[float], armed: Sequence[bool]) -> float:
    """Value of the tree: >= 0 when it fires. Unarmed leaves count as not holding."""
    value, _ = _eval(c, g, armed, 0)
    return value


def _eval(c: EndCondition, g, armed, i: int) -> tuple[float, int]:
    if isinstance(c, Condition):
        return (g[i] if armed[i] else UNARMED), i + 1
    children = c.any if isinstance(c, AnyOf) else c.all
    vals = []
    for child in children:
        v, i = _eval(child, g, armed, i)
        vals.append(v)
    return (max(vals) if isinstance(c, AnyOf) else min(vals)), i


def describe(c: EndCondition) -> str:
    """Human-readable form of a condition tree."""
    if isinstance(c, Condition):
        if c.kind == "burnout":
            return f"burnout of {c.element}"
        if c.kind == "apoapsis":
            return "apoapsis"
        return f"{c.kind} {c.direction} {c.value:g}"
    sep = " or " if isinstance(c, AnyOf) else " and "
    children = c.any if isinstance(c, AnyOf) else c.all
    return "(" + sep.join(describe(ch) for ch in children) + ")"


def armable(c: EndCondition, pg) -> list[bool] | None:
    """Which of [leaves..., back-up timer, impact] may arm in a phase flown by guidance entry
    ``pg`` (None: every one). With ``pg.phase_end == "burnout"`` guidance owns the cutoff:
    the leaves other than burnouts are the open-loop program's cutoff and never arm."""
    if pg is None or pg.phase_end != "burnout":
        return None
    return [leaf.kind == "burnout" for leaf in flatten(c)] + [True, True]


__all__ = ["AllOf", "AnyOf", "armable", "composite", "describe", "flatten"]
