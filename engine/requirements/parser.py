"""A small, safe expression language for requirements: tokenizer and recursive-descent parser.

Nothing here calls ``eval``, ``compile`` or the ``ast`` module; the parser builds its own tree
of the node classes below, which ``engine.requirements.evaluate`` walks. Grammar::

    requirement := sum CMP sum [CMP sum]            CMP: <= < >= >  (a chained range a <= x <= b)
    sum         := product (('+' | '-') product)*
    product     := unary (('*' | '/') unary)*
    unary       := ('-' | '+') unary | primary
    primary     := NUMBER [UNIT] | FUNC '(' sum (',' sum)* ')' | NAME | '(' sum ')'

NAME is a dotted summary name (``injection.inclination_deg``) or a channel (``q`` or ``q_Pa``,
only inside min/max). FUNC is one of abs, min, max. UNIT is one of ``units.UNITS``
(``45 kPa``, ``7.8 km/s``); a bare number takes the unit of what it is compared or added to.
Names may not start with '_', a '.' may only join name segments, and the input is bounded in
length, tokens and nesting depth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .units import UNITS

MAX_CHARS = 500
MAX_TOKENS = 200
MAX_DEPTH = 20
FUNCTIONS = ("abs", "min", "max")
COMPARISONS = ("<=", "<", ">=", ">")


class RequirementSyntaxError(ValueError):
    """A requirement expression that does not parse; the message says where and why."""


@dataclass(frozen=True)
class Number:
    value: float            # in the base unit of dim
    dim: str | None         # None: a bare number (takes the unit of its partner)
    unit: str | None        # unit as written, e.g. "kPa"


@dataclass(frozen=True)
class Name:
    name: str


@dataclass(frozen=True)
class Call:
    func: str
    args: tuple


@dataclass(frozen=True)
class Unary:
    op: str
    operand: object


@dataclass(frozen=True)
class Binary:
    op: str
    left: object
    right: object


@dataclass(frozen=True)
class Comparison:
    ops: tuple[str, ...]
    operands: tuple

    @property
    def units(self) -> list[str]:
        """Units written in the expression, in order."""
        out: list[str] = []
        _collect_units(self, out)
        return out


def _collect_units(node: object, out: list[str]) -> None:
    if isinstance(node, Number) and node.unit:
        out.append(node.unit)
    for child in getattr(node, "operands", ()) + getattr(node, "args", ()):
        _collect_units(child, out)
    for attr in ("operand", "left", "right"):
        if hasattr(node, attr):
            _collect_units(getattr(node, attr), out)


@dataclass(frozen=True)
class Token:
    kind: str   # NUM, NAME, OP, END
    text: str
    pos: int


_OPS2 = ("<=", ">=", "==", "!=")
_OPS1 = "<>+-*/(),"


def tokenize(text: str) -> list[Token]:
    """Split an expression into tokens, rejecting anything outside the language."""
    if not isinstance(text, str):
        raise RequirementSyntaxError("an expression must be text")
    if len(text) > MAX_CHARS:
        raise RequirementSyntaxError(f"expression too long ({len(text)} > {MAX_CHARS} characters)")
    out: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
        elif c.isdigit() or (c == "." and i + 1 < n and text[i + 1].isdigit()):
            j = _scan_number(text, i)
            out.append(Token("NUM", text[i:j], i))
            i = j
        elif c.isalpha() or c == "_":
            j = _scan_name(text, i)
            out.append(Token("NAME", text[i:j], i))
            i = j
        elif text[i:i + 2] in _OPS2:
            out.append(Token("OP", text[i:i + 2], i))
            i += 2
        elif c in _OPS1:
            out.append(Token("OP", c, i))
            i += 1
        elif c == ".":
            raise RequirementSyntaxError(
                f"attribute access is not allowed ('.' after a non-name at character {i + 1})")
        else:
            raise RequirementSyntaxError(f"unexpected character {c!r} at character {i + 1}")
        if len(out) > MAX_TOKENS:
            raise RequirementSyntaxError(f"expression too long (more than {MAX_TOKENS} tokens)")
    out.append(Token("END", "", n))
    return out


def _scan_number(text: str, i: int) -> int:
    n = len(text)
    j = i
    while j < n and text[j].isdigit():
        j += 1
    if j < n and text[j] == ".":
        j += 1
        while j < n and text[j].isdigit():
            j += 1
    if j < n and text[j] in "eE":
        k = j + 1
        if k < n and text[k] in "+-":
            k += 1
        if k < n and text[k].isdigit():
            j = k
            while j < n and text[j].isdigit():
                j += 1
    return j


def _scan_name(text: str, i: int) -> int:
    """A dotted name; every segment must start with a letter."""
    n = len(text)
    j = i
    while True:
        start = j
        while j < n and (text[j].isalnum() or text[j] == "_"):
            j += 1
        segment = text[start:j]
        if segment.startswith("_"):
            raise RequirementSyntaxError(
                f"{segment!r}: names starting with '_' are not allowed (character {start + 1})")
        if not segment or not segment[0].isalpha() or not segment.isascii():
            raise RequirementSyntaxError(f"malformed name at character {start + 1}")
        if j < n and text[j] == "." and j + 1 < n and (text[j + 1].isalpha() or text[j + 1] == "_"):
            j += 1
            continue
        return j


class _Parser:
    def __init__(self, tokens: list[Token]):
        self.toks, self.i, self.depth = tokens, 0, 0

    @property
    def tok(self) -> Token:
        return self.toks[self.i]

    def take(self) -> Token:
        t = self.toks[self.i]
        self.i += 1
        return t

    def expect(self, text: str) -> None:
        if self.tok.text != text or self.tok.kind != "OP":
            raise self.error(f"expected {text!r}")

    def error(self, what: str) -> RequirementSyntaxError:
        t = self.tok
        found = "end of expression" if t.kind == "END" else repr(t.text)
        return RequirementSyntaxError(f"{what}, found {found} at character {t.pos + 1}")

    def requirement(self) -> Comparison:
        operands, ops = [self.sum()], []
        while self.tok.kind == "OP" and self.tok.text in COMPARISONS + ("==", "!="):
            if self.tok.text in ("==", "!="):
                raise self.error("use <=, <, >= or > (equality of real numbers is not checkable)")
            ops.append(self.take().text)
            operands.append(self.sum())
        if not ops:
            raise self.error("a requirement must compare, as in 'max(q) <= 45 kPa'; expected a "
                             "comparison")
        if len(ops) > 2:
            raise RequirementSyntaxError("at most a range 'a <= x <= b' (two comparisons)")
        if len(ops) == 2 and (ops[0][0] != ops[1][0]):
            raise RequirementSyntaxError("a range must be 'a <= x <= b' or 'a >= x >= b'")
        if self.tok.kind != "END":
            raise self.error("unexpected text after the requirement")
        return Comparison(tuple(ops), tuple(operands))

    def sum(self) -> object:
        node = self.product()
        while self.tok.kind == "OP" and self.tok.text in "+-":
            op = self.take().text
            node = Binary(op, node, self.product())
        return node

    def product(self) -> object:
        node = self.unary()
        while self.tok.kind == "OP" and self.tok.text in "*/":
            op = self.take().text
            node = Binary(op, node, self.unary())
        return node

    def unary(self) -> object:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise RequirementSyntaxError(f"expression nested too deeply (more than {MAX_DEPTH})")
        try:
            if self.tok.kind == "OP" and self.tok.text in "+-":
                op = self.take().text
                return Unary(op, self.unary())
            return self.primary()
        finally:
            self.depth -= 1

    def primary(self) -> object:
        t = self.tok
        if t.kind == "NUM":
            self.take()
            return self.number(t)
        if t.kind == "NAME":
            self.take()
            if self.tok.kind == "OP" and self.tok.text == "(":
                return self.call(t)
            return Name(t.text)
        if t.kind == "OP" and t.text == "(":
            self.take()
            node = self.sum()
            self.expect(")")
            self.take()
            return node
        raise self.error("expected a number, a name, a function or '('")

    def number(self, t: Token) -> Number:
        """A literal and its unit, in SI. A literal beyond the float range (``1e999``, or
        ``1e306 kPa`` once in pascals) is an error: it would be compared as infinity."""
        try:
            value = float(t.text)
        except ValueError:
            raise RequirementSyntaxError(f"malformed number {t.text!r}") from None
        if not math.isfinite(value):
            raise RequirementSyntaxError(f"number {t.text!r} at character {t.pos + 1} is out "
                                         "of range (not a finite number)")
        if self.tok.kind != "NAME":
            return Number(value, None, None)
        unit = self.tok.text
        if unit not in UNITS:
            raise self.error(f"unknown unit (known: {', '.join(UNITS)})")
        self.take()
        nxt, after = self.tok, self.toks[min(self.i + 1, len(self.toks) - 1)]
        if nxt.kind == "OP" and nxt.text in "/*" and after.kind == "NAME" \
                and f"{unit}{nxt.text}{after.text}" in UNITS:
            unit = f"{unit}{nxt.text}{after.text}"
            self.i += 2
        factor, dim = UNITS[unit]
        if not math.isfinite(value * factor):
            raise RequirementSyntaxError(
                f"number {t.text} {unit} is out of range (not a finite number in SI units)")
        return Number(value * factor, dim, unit)

    def call(self, t: Token) -> Call:
        if t.text not in FUNCTIONS:
            raise RequirementSyntaxError(
                f"unknown function {t.text!r} (allowed: {', '.join(FUNCTIONS)})")
        self.take()  # "("
        args = [self.sum()]
        while self.tok.kind == "OP" and self.tok.text == ",":
            self.take()
            args.append(self.sum())
        self.expect(")")
        self.take()
        if t.text == "abs" and len(args) != 1:
            raise RequirementSyntaxError("abs takes one argument")
        if t.text in ("min", "max") and len(args) == 1 and not isinstance(args[0], Name):
            raise RequirementSyntaxError(
                f"{t.text} of one argument takes a channel name, as in {t.text}(q)")
        return Call(t.text, tuple(args))


def parse(text: str) -> Comparison:
    """Parse a requirement expression into its tree, or raise RequirementSyntaxError."""
    return _Parser(tokenize(text)).requirement()
