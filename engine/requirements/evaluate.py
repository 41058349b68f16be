"""Evaluate requirement expressions on a run's summary and channels: pass/fail and margin.

Names resolve, in order, to a numeric summary field by its dotted path (spaces and '-' in keys
read as '_': ``propellant_remaining_kg.kick_stage``, ``events.stage_1_separation.time_s``) or,
inside min/max, to a channel by its name (``q_Pa``) or its name without the unit suffix (``q``).

The margin of ``a <= b`` is b - a, of ``a >= b`` a - b (positive: met), of a range the smaller
of its two margins; it is given in the first unit written in the expression (``45 kPa``), else
in the base unit of the compared quantity.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .parser import Binary, Call, Comparison, Name, Number, Unary, parse
from .units import BASE_UNIT, CHANNEL_DIMENSIONS, UNITS, channel_suffix, name_dimension


class RequirementError(ValueError):
    """A requirement that cannot be evaluated: unknown name, mixed units, not a number."""


@dataclass
class Namespace:
    """What names may refer to: flat scalars (dotted) and channels with their units."""

    scalars: dict[str, float]
    series: dict[str, np.ndarray] = field(default_factory=dict)
    series_units: dict[str, str] = field(default_factory=dict)

    def channel(self, name: str) -> tuple[np.ndarray, str] | None:
        if name in self.series:
            return self.series[name], self.series_units.get(name, "1")
        for ch, unit in self.series_units.items():
            if unit not in ("", "1") and ch == name + channel_suffix(unit) and ch in self.series:
                return self.series[ch], unit
        return None


@dataclass(frozen=True)
class Verdict:
    """Outcome of one requirement on one run. ``margin`` is in ``unit`` (positive: met)."""

    name: str
    expression: str
    passed: bool
    margin: float
    unit: str
    values: tuple[float, ...]
    limits: tuple[bool, ...] = ()  # per value: a literal of the expression (a limit)

    @property
    def value(self) -> float | None:
        """The measured side: the first operand that is not a literal."""
        measured = [v for v, lim in zip(self.values, self.limits, strict=False) if not lim]
        return measured[0] if measured else (self.values[0] if self.values else None)

    @property
    def limit(self) -> float | list[float] | None:
        """The literal bound, or [low, high] of a range."""
        bounds = [v for v, lim in zip(self.values, self.limits, strict=False) if lim]
        return bounds[0] if len(bounds) == 1 else (bounds or None)

    def as_dict(self) -> dict[str, Any]:
        limit = self.limit
        return {"name": self.name, "expression": self.expression, "passed": self.passed,
                "verdict": "met" if self.passed else "not met",
                "value": _finite(self.value) if self.value is not None else None,
                "limit": [_finite(v) for v in limit] if isinstance(limit, list)
                else (None if limit is None else _finite(limit)),
                "margin": _finite(self.margin), "unit": self.unit,
                "values": [_finite(v) for v in self.values]}


def _finite(v: float) -> float | None:
    return v if math.isfinite(v) else None


_KEY = re.compile(r"[^A-Za-z0-9_]+")


def normalize_key(key: str) -> str:
    """'stage 1 separation' -> 'stage_1_separation' (a name segment of the language)."""
    return _KEY.sub("_", str(key)).strip("_")


def flatten_summary(summary: Mapping[str, Any]) -> dict[str, float]:
    """Numeric leaves of a summary by dotted name; events by name: events.<name>.time_s."""
    out: dict[str, float] = {}

    def walk(prefix: str, node: Any) -> None:
        if isinstance(node, Mapping):
            for k, v in node.items():
                walk(f"{prefix}.{normalize_key(k)}" if prefix else normalize_key(k), v)
        elif isinstance(node, bool):
            out[prefix] = float(node)
        elif isinstance(node, int | float):
            out[prefix] = float(node)
        elif node is None:
            out[prefix] = math.nan

    for key, value in summary.items():
        if key == "events" and isinstance(value, list):
            for ev in value:
                if isinstance(ev, Mapping) and "name" in ev:
                    out.setdefault(f"events.{normalize_key(ev['name'])}.time_s",
                                   float(ev.get("time_s", math.nan)))
        else:
            walk(normalize_key(key), value)
    return out


def namespace_from_result(res: Any) -> Namespace:
    """The namespace of a SimulationResult: its summary and its channels."""
    return Namespace(flatten_summary(res.summary), res.series(), res.units)


@dataclass(frozen=True)
class _Q:
    value: float
    dim: str | None  # None: a bare number


def _same(a: _Q, b: _Q, what: str) -> str | None:
    if a.dim is not None and b.dim is not None and a.dim != b.dim:
        raise RequirementError(f"cannot {what} {_dim_text(a.dim)} and {_dim_text(b.dim)}")
    return a.dim if a.dim is not None else b.dim


def _dim_text(dim: str) -> str:
    return "a plain number" if dim == "1" else f"{dim} ({BASE_UNIT.get(dim, '?')})"


class _Evaluator:
    def __init__(self, ns: Namespace):
        self.ns = ns

    def value(self, node: object) -> _Q:
        if isinstance(node, Number):
            return _Q(node.value, node.dim)
        if isinstance(node, Name):
            return self.name(node.name)
        if isinstance(node, Unary):
            q = self.value(node.operand)
            return _Q(-q.value if node.op == "-" else q.value, q.dim)
        if isinstance(node, Binary):
            return self.binary(node)
        if isinstance(node, Call):
            return self.call(node)
        raise RequirementError(f"not an expression node: {type(node).__name__}")

    def name(self, name: str) -> _Q:
        if name in self.ns.scalars:
            return _Q(self.ns.scalars[name], name_dimension(name))
        if self.ns.channel(name) is not None:
            raise RequirementError(f"{name!r} is a time series; use max({name}) or min({name})")
        raise RequirementError(f"unknown name {name!r}{self._hint(name)}")

    def _hint(self, name: str) -> str:
        head = name.split(".")[0]
        near = sorted(k for k in self.ns.scalars if k.split(".")[0] == head)[:8]
        return f" (known under {head}: {', '.join(near)})" if near else (
            " (use a summary field such as injection.perigee_alt_m, or a channel in min/max)")

    def binary(self, node: Binary) -> _Q:
        a, b = self.value(node.left), self.value(node.right)
        if node.op in "+-":
            dim = _same(a, b, "add" if node.op == "+" else "subtract")
            return _Q(a.value + b.value if node.op == "+" else a.value - b.value, dim)
        plain = {None, "1"}
        if a.dim not in plain and b.dim not in plain:
            raise RequirementError(f"cannot multiply or divide {_dim_text(a.dim)} by "
                                   f"{_dim_text(b.dim)}; scale by plain numbers only")
        if node.op == "/" and b.dim not in plain:
            raise RequirementError(f"cannot divide by {_dim_text(b.dim)}")
        dim = a.dim if a.dim not in plain else b.dim
        if a.dim is None and b.dim is None:
            dim = None
        value = a.value * b.value if node.op == "*" else (
            a.value / b.value if b.value != 0 else math.nan)
        return _Q(value, dim)

    def call(self, node: Call) -> _Q:
        if node.func == "abs":
            q = self.value(node.args[0])
            return _Q(abs(q.value), q.dim)
        if len(node.args) == 1:
            return self.aggregate(node.func, node.args[0].name)
        qs = [self.value(a) for a in node.args]
        dim = qs[0].dim
        for q in qs[1:]:
            dim = _same(_Q(0, dim), q, f"take {node.func} of")
        pick = min if node.func == "min" else max
        return _Q(pick(q.value for q in qs), dim)

    def aggregate(self, func: str, name: str) -> _Q:
        found = self.ns.channel(name)
        if found is None:
            known = ", ".join(sorted(self.ns.series)[:12])
            raise RequirementError(f"unknown channel {name!r} in {func}() (channels: {known}, ...)")
        values, unit = found
        v = np.asarray(values, dtype=float)
        v = v[np.isfinite(v)]
        if v.size == 0:
            return _Q(math.nan, CHANNEL_DIMENSIONS.get(unit, "1"))
        return _Q(float(v.max() if func == "max" else v.min()), CHANNEL_DIMENSIONS.get(unit, "1"))


def _display(tree: Comparison, dim: str | None) -> tuple[str, float]:
    for unit in tree.units:
        factor, udim = UNITS[unit]
        if udim == dim:
            return unit, factor
    return BASE_UNIT.get(dim or "1", ""), 1.0


def _literal(node: object) -> bool:
    """A constant of the expression (``45 kPa``, ``-3 km``, ``2 * 45 kPa``): a limit."""
    if isinstance(node, Number):
        return True
    if isinstance(node, Unary):
        return _literal(node.operand)
    if isinstance(node, Binary):
        return _literal(node.left) and _literal(node.right)
    return False


def evaluate_expression(expression: str, ns: Namespace, name: str = "") -> Verdict:
    """Evaluate one expression; RequirementError if it names unknown things or mixes units."""
    tree = parse(expression)
    ev = _Evaluator(ns)
    qs = [ev.value(o) for o in tree.operands]
    dim: str | None = None
    for q in qs:
        dim = _same(_Q(0, dim), q, "compare")
    unit, factor = _display(tree, dim)
    margins, passed = [], True
    for op, a, b in zip(tree.ops, qs, qs[1:], strict=False):
        m = (b.value - a.value) if op in ("<", "<=") else (a.value - b.value)
        ok = (m > 0 or (op in ("<=", ">=") and m == 0)) if math.isfinite(m) else False
        margins.append(m / factor)
        passed = passed and ok
    margin = min(margins) if all(math.isfinite(m) for m in margins) else math.nan
    return Verdict(name or expression, expression, bool(passed), margin, unit,
                   tuple(q.value / factor for q in qs),
                   tuple(_literal(o) for o in tree.operands))


def evaluate(requirement: Any, source: Any) -> Verdict:
    """Evaluate a Requirement (or expression text) on a SimulationResult or a Namespace."""
    ns = source if isinstance(source, Namespace) else namespace_from_result(source)
    if isinstance(requirement, str):
        return evaluate_expression(requirement, ns)
    return evaluate_expression(requirement.expression, ns, requirement.name)


def evaluate_all(requirements: list, source: Any) -> list[Verdict]:
    """Evaluate every requirement of a scenario on one run."""
    ns = source if isinstance(source, Namespace) else namespace_from_result(source)
    return [evaluate_expression(r.expression, ns, r.name) for r in requirements]


def check_all(requirements: list, source: Any) -> list[dict[str, Any]]:
    """Every requirement's verdict as a dict (``Verdict.as_dict``), for a result's summary; a
    requirement that cannot be evaluated on this run (it names what the run lacks) is
    ``verdict: "error"`` with the reason, instead of failing the others."""
    ns = source if isinstance(source, Namespace) else namespace_from_result(source)
    out = []
    for r in requirements:
        try:
            out.append(evaluate_expression(r.expression, ns, r.name).as_dict())
        except RequirementError as err:
            out.append({"name": r.name, "expression": r.expression, "passed": False,
                        "verdict": "error", "message": str(err), "value": None,
                        "limit": None, "margin": None, "unit": ""})
    return out
